// The agent's world and its tools: get_object_list, get_object_pose, check_placement,
// pick_object, place_object, release_object, ask_user. A tool checks its preconditions, calls the
// placing reasoner, the solver and the executor, and answers with an Observation: a short
// sentence that says what happened or why not ("You have picked up 011_banana", "no free space to
// the left of 029_plate on the table"). Names resolve as the language module reads them
// ("banana" → 011_banana, "the bananna" with a note). Beside the sentence, a tool result carries
// the same facts typed (ToolFacts) for policies that read them rather than the words: the
// offline policy plans from these and from nothing else.
//
//   World world(scene, executor, reasoner);
//   ToolBox tools;
//   ToolResult r = tools.Run(world, "pick_object", "banana");
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/agent/placing_reasoner.h>
#include <placewise/execution/executor.h>
#include <placewise/scene/scene.h>
#include <placewise/solver/placement_solver.h>

namespace placewise::agent {

// What the agent acts on: the evolving scene (with the held object), and the parts that act.
class World {
 public:
  World(scene::Scene scene, execution::Executor& executor, PlacementReasoner& reasoner,
        solver::PlacementSolver::Options solver_options = {});

  const scene::Scene& scene() const { return scene_; }
  scene::Scene& scene() { return scene_; }
  execution::Executor& executor() { return executor_; }
  PlacementReasoner& reasoner() { return reasoner_; }
  const solver::PlacementSolver& solver() const { return solver_; }

 private:
  scene::Scene scene_;
  execution::Executor& executor_;
  PlacementReasoner& reasoner_;
  solver::PlacementSolver solver_;
};

// check_placement's verdict on an object and a place.
struct PlacementCheck {
  enum class Verdict {
    kFits,    // a free pose holds (the arm may still fail to get there)
    kNoRoom,  // the place holds no free pose now
    kNever,   // no pose can ever hold (not a support, too small, off the table)
  };
  Verdict verdict = Verdict::kFits;
  std::string reason;   // why not
  std::string code;     // kNever / kNoRoom: "off_table" or "infeasible"
  std::string blocker;  // kNoRoom: an object whose moving away would make room ("" none)
  std::string anchor;   // the reference the place is about (where the blocker should go away from)
};

// The facts of a tool's Observation, typed.
struct ToolFacts {
  std::optional<scene::Scene> table;     // get_object_list: the table as listed
  std::optional<scene::Object> object;   // pick / place / release: the object now (held or set)
  bool held = false;                     // ... in the hand
  std::optional<PlacementCheck> check;   // check_placement
  std::optional<std::string> question;   // ask_user: what was asked
  std::vector<std::string> candidates;   // ask_user: the ids the question offers
  std::string code;                      // a failure's reason code ("infeasible", "off_table")
  std::vector<std::string> notes;        // "taking 'bananna' as banana (011_banana)"
};

struct [[nodiscard]] ToolResult {
  std::string observation;
  bool ok = true;                // false: the tool refused or failed (the observation says why)
  std::vector<ModelCall> calls;  // model calls the tool made (the placing reasoner's)
  std::shared_ptr<const ToolFacts> facts;
};

struct ToolSpec {
  std::string name;
  std::string description;  // for the prompt
};

// The name of the tool that asks the user a question: RunAgent ends the episode there.
inline constexpr const char* kAskUser = "ask_user";

class ToolBox {
 public:
  // `points`: whether place_object and check_placement take raw points (the `at` relation);
  // only a planner that computes them from the world (the offline planner) may give them.
  explicit ToolBox(bool points = true);

  const std::vector<ToolSpec>& specs() const { return specs_; }
  std::vector<std::string> names() const;
  // "name: description", one per line, for the planner prompt.
  std::string Describe() const;

  // Runs a tool. An unknown name gives UnknownToolObservation and ok = false. Throws only
  // ModelError (a model server failed during the placing reasoner's call).
  ToolResult Run(World& world, std::string_view name, std::string_view input) const;

 private:
  std::vector<ToolSpec> specs_;
  bool points_ = true;
};

// The constraint set a place_object or check_placement input gives as JSON: a whole set
// ({"object", "constraints"}), {"constraints": [...]}, a list of constraints or one constraint;
// `object` fills a missing "object". Nothing when the input is not JSON; throws scene::InputError
// for JSON that is not the constraint language, and, unless `points`, for the `at` relation (a
// raw point: language models choose symbols, the solver computes geometry).
std::optional<constraints::ConstraintSet> ConstraintsFromJson(std::string_view input,
                                                              const std::string& object,
                                                              const scene::Scene& scene,
                                                              bool points = true);

// Where an object rests, as the tools say it: "on top of 029_plate", "inside 024_bowl", "on the
// table".
std::string WhereItRests(const scene::Scene& scene, const scene::Object& object);

// The number of steps an episode on `scene` gets by default: 15, and 3 more for every object
// beyond 3 (a check, a pick and a place each), so that clearing a full table fits.
int DefaultStepBudget(const scene::Scene& scene);

}  // namespace placewise::agent
