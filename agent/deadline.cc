#include <placewise/agent/deadline.h>

#include <algorithm>
#include <atomic>

namespace placewise::agent {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "RequestStop must be signal-safe");

thread_local std::optional<Clock::time_point> t_deadline;

}  // namespace

void RequestStop() noexcept { g_stop.store(true, std::memory_order_relaxed); }
bool StopRequested() noexcept { return g_stop.load(std::memory_order_relaxed); }
void ClearStop() noexcept { g_stop.store(false, std::memory_order_relaxed); }

DeadlineScope::DeadlineScope(Clock::time_point deadline) : previous_(t_deadline) {
  t_deadline = previous_ ? std::min(*previous_, deadline) : deadline;
}

DeadlineScope::~DeadlineScope() { t_deadline = previous_; }

std::optional<Clock::time_point> CurrentDeadline() { return t_deadline; }

}  // namespace placewise::agent
