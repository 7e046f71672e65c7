// Deadlines and interruption of planning: an episode ends by its deadline, a model call by its
// own or the episode's (the sooner), and a stop request (SIGINT, SIGTERM) ends both at once.
//
//   agent::DeadlineScope scope(agent::Clock::now() + std::chrono::seconds(300));
//   ...  // every model call made on this thread ends by then (ModelError kTimeout)
//
//   std::signal(SIGINT, [](int) { agent::RequestStop(); });  // episodes end at their next step
#pragma once

#include <chrono>
#include <optional>

namespace placewise::agent {

using Clock = std::chrono::steady_clock;

// Asks every episode to stop before its next step and every model request to end now. Safe in a
// signal handler (it sets a lock-free atomic flag).
void RequestStop() noexcept;
bool StopRequested() noexcept;
// Clears a stop request (tests; a session that goes on after one).
void ClearStop() noexcept;

// While it lives, model calls on this thread end by `deadline` (or by an enclosing scope's, when
// that is sooner). Scopes nest; each restores the one before.
class DeadlineScope {
 public:
  explicit DeadlineScope(Clock::time_point deadline);
  ~DeadlineScope();
  DeadlineScope(const DeadlineScope&) = delete;
  DeadlineScope& operator=(const DeadlineScope&) = delete;

 private:
  std::optional<Clock::time_point> previous_;
};

// The deadline of this thread's innermost scope (none outside every scope).
std::optional<Clock::time_point> CurrentDeadline();

}  // namespace placewise::agent
