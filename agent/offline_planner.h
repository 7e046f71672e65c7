// The offline planner: a deterministic, rule-based ReAct policy that writes the same
// Thought / Action / Action Input text a model would, so placewise plans with no model server.
//
//   OfflinePolicy policy;
//   PlanOutcome outcome = RunAgent("first put the banana on the plate, then give me the apple",
//                                  world, policy);
//
// It understands
// - pick / place / put / move / give / release with any location of the phrase grammar;
// - sequences: "first … then …", "and", "after that", "but first …";
// - references by name, synonym, colour, category ("a fruit", "the dishes", "all the fruits"),
//   similarity ("an object similar to the banana in colour") and spatial description ("the
//   object to the right of the banana", "the object left of the red object");
// - a task library of high-level goals, each a set of goal constraints it satisfies step by step
//   (see Tasks()): make a bowl of fruits, clear the table of fruits / of X, create a citrus
//   display, prepare breakfast, set the table, stack up the dishes, make a salty snack, put
//   everything away to one side;
// - refusal with the reason when the scene lacks what the command needs or a placement is
//   infeasible, and an honest "I do not understand" listing what it can do.
#pragma once

#include <string>
#include <vector>

#include "agent/agent.h"
#include "constraints/constraint.h"
#include "scene/scene.h"
#include "solver/placement_solver.h"

namespace placewise::agent {

// One goal of a task: an object and where it should be (a phrase of the grammar, with ids).
struct GoalItem {
  std::string object;
  std::string where;
};

// What a task asks of the current scene: the goal items not yet satisfied, in order, or why it
// cannot be done.
struct TaskGoals {
  std::vector<GoalItem> pending;
  std::string refusal;  // "there is no bowl on the table"
  std::string summary;  // "make a bowl of fruits in 024_bowl"
};

struct TaskSpec {
  std::string name;     // "make a bowl of fruits"
  std::string example;  // how a person says it
};

// The task library.
const std::vector<TaskSpec>& Tasks();

// One clause of a command, understood.
struct Intent {
  enum class Kind { kPick, kMove, kPlaceHeld, kRelease, kTask };
  Kind kind = Kind::kMove;
  std::string object;  // id (kPick, kMove)
  std::string where;   // location phrase (kMove, kPlaceHeld)
  std::string task;    // kTask: a TaskSpec name
  std::string option;  // kTask: what the task was told ("fruit" for "clear the table of fruits")
};

// The command as a list of intents, or why not.
struct Understanding {
  std::vector<Intent> intents;
  std::string refusal;          // the command needs what the scene lacks, or is impossible
  bool not_understood = false;  // the words are not a command it knows
};

Understanding UnderstandCommand(const std::string& command, const scene::Scene& scene);

// The goals of a task on the current scene.
TaskGoals GoalsOf(const Intent& task, const scene::Scene& scene);

class OfflinePolicy : public ReActPolicy {
 public:
  PolicyReply Next(const Episode& episode) override;
  std::string name() const override { return "offline"; }

 private:
  struct Pending {
    enum class What { kNone, kList, kPick, kPlace, kRelease } what = What::kNone;
    std::size_t intent = 0;
    std::string object;
    std::string where;
  };

  std::string Reply(const std::string& thought, const std::string& action,
                    const std::string& input);
  std::string Finish(const std::string& thought, const std::string& answer);
  std::string Summary() const;
  std::string DoneList() const;

  Understanding understanding_;
  std::size_t current_ = 0;
  Pending pending_;
  std::vector<std::string> done_;  // what succeeded, for the final answer
  int attempts_ = 0;               // actions emitted for the current intent
  std::string failure_;            // the refusal to give once the held object is down
  // Moves that make room for a placement that failed for lack of space, done first.
  std::vector<GoalItem> detour_;
  std::vector<std::string> placed_;  // objects this command has put where they belong
  int room_tries_ = 0;
  solver::PlacementSolver solver_;
};

}  // namespace placewise::agent
