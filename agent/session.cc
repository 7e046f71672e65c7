#include <placewise/agent/session.h>

#include <algorithm>

namespace placewise::agent {

Session::Session(World& world, PolicyFactory policies, AgentOptions options)
    : world_(world), policies_(std::move(policies)), options_(std::move(options)) {}

PlanOutcome Session::Run(const std::string& command) {
  const scene::Scene before = world_.scene();
  std::unique_ptr<ReActPolicy> policy = policies_();
  AgentOptions options = options_;
  options.discourse = &discourse_;
  PlanOutcome outcome = RunAgent(command, world_, *policy, options);
  // The question, if one was asked, waits for the next command; any other end answers it.
  if (outcome.status == PlanOutcome::Status::kNeedsClarification) {
    if (!discourse_.pending) {
      language::Question question;
      question.text = outcome.question;
      question.candidates = outcome.candidates;
      discourse_.pending = language::Discourse::Pending{command, question};
    }
  } else {
    discourse_.pending.reset();
  }
  // Where what moved stood before, and what was handled last.
  const scene::Scene& after = world_.scene();
  for (const scene::Object& o : before.objects) {
    const scene::Object* now = after.Find(o.id);
    const bool held = after.held && after.held->id == o.id;
    if (held || (now && (now->position - o.position).norm() > 1e-6)) {
      language::Discourse::Place place;
      place.centroid = o.FootprintCentroid();
      const scene::Resting resting = before.RestingOn(o);
      if (resting.kind != scene::Resting::Kind::kTable) {
        place.on = resting.id;
        place.inside = resting.kind == scene::Resting::Kind::kInside;
      }
      discourse_.previous[o.id] = place;
    }
  }
  for (const Step& step : outcome.steps) {
    if (step.ok && step.facts && step.facts->object &&
        (step.action == "pick_object" || step.action == "place_object")) {
      discourse_.last_moved = step.facts->object->id;
      discourse_.Mention(discourse_.last_moved);
    }
  }
  return outcome;
}

}  // namespace placewise::agent
