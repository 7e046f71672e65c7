// Scenario suites: a scene, a spoken command, and a goal checked by the constraint predicates on
// the final scene — so anyone can rerun an evaluation and get the same table.
//
//   Suite suite = ReadSuiteFile("eval/suites/paper.json");      // throws scene::InputError
//   const Scenario& s = suite.scenarios[0];
//   GoalCheck check = CheckGoal(s, final_scene, refused);        // check.met, check.failures
//
// Suite file (JSON, version 1):
//   {"version": 1, "suite": "paper", "description": "...", "scenarios": [
//     {"id": "simple_left_of_1", "category": "simple", "term": "left_of",
//      "command": "Place the banana to the left of the plate",
//      "scene": {<scene file, version 1>},
//      "goal": [{"object": "011_banana", "relation": "left_of", "reference": "029_plate"}],
//      "unmoved_tolerance": 0.01, "max_steps": 16},
//     {"id": "infeasible_1", "category": "infeasible", "command": "...", "scene": {...},
//      "expect": "refusal"}]}
// A goal's `object` is an id, a list of ids, or {"category": C} / {"class": K} (every object of
// the initial scene that matches); the rest of a goal is one constraint of the constraint
// language. Objects no goal names must stay within `unmoved_tolerance` of where they started.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "constraints/constraint.h"
#include "scene/scene.h"

namespace placewise::eval {

enum class Category { kSimple, kHighLevel, kInfeasible };
const char* CategoryName(Category category);  // "simple", "high_level", "infeasible"

// One predicate of a goal: the constraint set of one object.
struct GoalTerm {
  constraints::ConstraintSet set;  // set.object: one id; set.constraints: one constraint
  std::string text;                // "011_banana left_of 029_plate"
};

struct Scenario {
  std::string id;
  Category category = Category::kSimple;
  std::string term;  // simple scenarios: the spatial term ("left_of"); else ""
  std::string command;
  scene::Scene scene;
  bool expect_refusal = false;
  std::vector<GoalTerm> goal;  // selectors expanded: one term per object
  double unmoved_tolerance = 0.01;
  int max_steps = 16;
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

// Judges a final scene: the goal predicates hold (CheckInScene) and nothing else moved farther
// than the tolerance; for an expected refusal, the planner refused and nothing moved (what it
// picked up and put back may differ by the tolerance). A goal object missing from the final
// scene (still held) is a failure.
GoalCheck CheckGoal(const Scenario& scenario, const scene::Scene& final_scene, bool refused);

}  // namespace placewise::eval
