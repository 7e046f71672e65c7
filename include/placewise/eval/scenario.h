// Scenario suites: a scene, a spoken command, and a goal checked by the constraint predicates on
// the final scene — so anyone can rerun an evaluation and get the same table.
//
//   Suite suite = ReadSuiteFile("eval/suites/paper.json");      // throws scene::InputError
//   const Scenario& s = suite.scenarios[0];
//   GoalCheck check = CheckGoal(s, final_scene, refused);        // check.met, check.failures
//
// Suite file (JSON, version 1), in full in docs/suites.md:
//   {"version": 1, "suite": "paper", "description": "...", "scenarios": [
//     {"id": "simple_left_of_1", "category": "simple", "term": "left_of",
//      "command": "Place the banana to the left of the plate",
//      "scene": {<scene file, version 1>},
//      "goal": [{"object": "011_banana", "relation": "left_of", "reference": "029_plate"}],
//      "unmoved_tolerance": 0.01, "max_steps": 16, "tags": ["plain"]},
//     {"id": "no_knife", "category": "infeasible", "command": "hand me the knife", "scene": {...},
//      "expect": "refusal", "reason": "missing_object", "mentions": ["knife"]},
//     {"id": "which_yellow", "category": "clarification", "command": "take the yellow one",
//      "scene": {...}, "expect": "clarification", "candidates": ["011_banana", "014_lemon"]},
//     {"id": "then_it", "category": "simple", "term": "next_to", "scene": {...},
//      "commands": ["put the pear on the plate", "now put the plum next to it"], "goal": [...]}]}
// A goal is a list of terms that must all hold. A term is a predicate of the constraint language
// over an `object` (an id, a list of ids, or {"category": C} / {"class": K}: every object of the
// initial scene that matches; with "quantifier": "any" one of them is enough, with "at_least": N
// that many), {"held": O} (O is in the gripper; null: the hand is empty), {"object": O,
// "moved_at_least": D}, or {"any_of": [terms]} / {"all_of": [terms]}. Objects no goal names must
// stay within `unmoved_tolerance` of where they started.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene.h>

namespace placewise::eval {

enum class Category { kSimple, kHighLevel, kInfeasible, kClarification };
// "simple", "high_level", "infeasible", "clarification"
const char* CategoryName(Category category);

enum class Expect { kSuccess, kRefusal, kClarification };
const char* ExpectName(Expect expect);  // "success", "refusal", "clarification"

// The reasons a refusal gives (PlanOutcome::reason), from the most specific: a named object is
// not on the table; the place is off the table; the object is the table or a fixture; the action
// is not one the robot does (throwing, pouring, cutting); the action would damage something or
// someone; no pose can satisfy the request (too small, no room, not a support); the command was
// not understood.
const std::vector<std::string>& RefusalReasons();

// One predicate of a goal.
struct GoalTerm {
  enum class Kind {
    kRelation,   // set: one object, one constraint, judged where the object stands
    kHeld,       // `object` is in the gripper
    kHandEmpty,  // nothing is in the gripper
    kMoved,      // `object` stands at least `distance` from where it started
  };
  Kind kind = Kind::kRelation;
  constraints::ConstraintSet set;
  std::string object;
  double distance = 0.0;
  std::string text;  // "011_banana left_of 029_plate"
};

// Terms and sub-goals of which at least `need` must hold (all of them unless a quantifier or
// any_of says otherwise).
struct Goal {
  std::vector<GoalTerm> terms;
  std::vector<Goal> groups;
  int need = 0;

  bool empty() const { return terms.empty() && groups.empty(); }
  int size() const { return static_cast<int>(terms.size() + groups.size()); }
  // Every term, depth first.
  std::vector<GoalTerm> Flattened() const;
};

struct Scenario {
  std::string id;
  Category category = Category::kSimple;
  std::string term;  // simple scenarios: the spatial term ("left_of"); else ""
  std::vector<std::string> commands;  // one, or a session's commands in order
  scene::Scene scene;
  Expect expect = Expect::kSuccess;
  std::string reason;                   // kRefusal: the reason expected ("" = any)
  std::vector<std::string> mentions;    // words the final answer (or question) must contain
  std::vector<std::string> candidates;  // kClarification: the objects the question offers
  Goal goal;
  double unmoved_tolerance = 0.01;
  int max_steps = 0;  // 0: the agent's default budget
  std::vector<std::string> tags;

  bool expect_refusal() const { return expect == Expect::kRefusal; }
  // The commands as one line: "a | b".
  std::string CommandText() const;
};

struct Suite {
  std::string name;
  std::string description;
  std::string path;  // the file it was read from ("" when parsed from text)
  std::vector<Scenario> scenarios;
};

// Every problem — malformed JSON, an unknown field, a duplicate id, a bad scene, a goal naming an
// object that is not in the scene, a simple scenario without a term — is an InputError whose
// field names the scenario ("scenarios[3] (simple_near_1).goal[0].reference").
Suite ParseSuite(std::string_view json_text, const std::string& what = "suite");
Suite ReadSuiteFile(const std::string& path);

struct [[nodiscard]] GoalCheck {
  bool met = false;
  std::vector<std::string> failures;  // what does not hold, one line each
};

// How the plan ended, as the judge sees it.
struct PlanEnding {
  Expect kind = Expect::kSuccess;  // done; refused (or the budget ran out); asked a question
  std::string answer;              // the final answer or the question
  std::string reason;              // a refusal's reason code, "" when none was given
  std::vector<std::string> candidates;  // a question's candidates
};

// Judges a final scene: the goal holds (CheckInScene for relations) and nothing else moved
// farther than the tolerance; for an expected refusal, the planner refused for the reason
// expected (when one is) and nothing moved (what it picked up and put back may differ by the
// tolerance); for an expected question, it asked about exactly the candidates and nothing
// moved. A goal object missing from the final scene (still held) fails a relation.
GoalCheck CheckGoal(const Scenario& scenario, const scene::Scene& final_scene,
                    const PlanEnding& ending);

}  // namespace placewise::eval
