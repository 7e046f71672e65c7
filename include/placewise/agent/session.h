// A planning session: commands one after another on one world, with what was said and done
// carried over — the held object, pronouns and "the same place" (the discourse), where things
// stood before they moved ("put it back"), and a question waiting for its answer (the next
// command answers it).
//
//   Session session(world, [] { return std::make_unique<OfflinePolicy>(); });
//   PlanOutcome first = session.Run("pick up the yellow one");   // kNeedsClarification
//   PlanOutcome then = session.Run("the banana");                // answers: picks the banana
//   session.Run("now put it on the plate");                      // "it" is the banana
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <placewise/agent/agent.h>
#include <placewise/language/discourse.h>

namespace placewise::agent {

class Session {
 public:
  // A fresh policy for every command (the offline one keeps per-command state).
  using PolicyFactory = std::function<std::unique_ptr<ReActPolicy>()>;

  Session(World& world, PolicyFactory policies, AgentOptions options = {});

  PlanOutcome Run(const std::string& command);

  const language::Discourse& discourse() const { return discourse_; }
  // Whether the last command ended with a question that the next one answers.
  bool awaiting_answer() const { return discourse_.pending.has_value(); }
  World& world() { return world_; }

 private:
  World& world_;
  PolicyFactory policies_;
  AgentOptions options_;
  language::Discourse discourse_;
};

}  // namespace placewise::agent
