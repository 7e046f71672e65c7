#include "eval/scenario.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "constraints/placement_problem.h"
#include "scene/error.h"
#include "scene/json_util.h"
#include "scene/names.h"
#include "scene/scene_io.h"

namespace placewise::eval {
namespace {

using nlohmann::json;
using scene::InputError;

const std::vector<std::string> kSuiteKeys = {"version", "suite", "description", "scenarios"};
const std::vector<std::string> kScenarioKeys = {
    "id",     "category",          "term",     "command", "scene", "goal",
    "expect", "unmoved_tolerance", "max_steps"};

Category ParseCategory(const json& value, const std::string& field) {
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    if (name == "simple") return Category::kSimple;
    if (name == "high_level") return Category::kHighLevel;
    if (name == "infeasible") return Category::kInfeasible;
  }
  throw InputError(field,
                   "expected \"simple\", \"high_level\" or \"infeasible\", got " + value.dump());
}

std::string ReadString(const json& object, const char* key, const std::string& field) {
  const std::string where = field.empty() ? std::string(key) : field + "." + key;
  if (!object.contains(key)) throw InputError(where, "missing");
  const json& value = object.at(key);
  if (!value.is_string() || value.get<std::string>().empty())
    throw InputError(where, "expected a non-empty string, got " + value.dump());
  return value.get<std::string>();
}

// The ids a goal's "object" names: an id, a list of ids, or a selector over the initial scene.
std::vector<std::string> GoalObjects(const json& value, const scene::Scene& scene,
                                     const std::string& field) {
  std::vector<std::string> ids;
  const auto require = [&](const std::string& id, const std::string& where) {
    if (!scene.Find(id)) {
      throw InputError(where, "'" + id + "' is not in the scenario's scene (objects: " +
                                  scene::JoinList(scene.ids()) + ")");
    }
    ids.push_back(id);
  };
  if (value.is_string()) {
    require(value.get<std::string>(), field);
  } else if (value.is_array() && !value.empty()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string where = field + "[" + std::to_string(i) + "]";
      if (!value[i].is_string()) throw InputError(where, "expected an object id");
      require(value[i].get<std::string>(), where);
    }
  } else if (value.is_object() && value.size() == 1 &&
             (value.contains("category") || value.contains("class"))) {
    const bool category = value.contains("category");
    const json& name = category ? value.at("category") : value.at("class");
    if (!name.is_string()) throw InputError(field, "expected a category or class name");
    for (const scene::Object& o : scene.objects) {
      if (category ? o.HasCategory(name.get<std::string>()) : o.class_id == name.get<std::string>())
        ids.push_back(o.id);
    }
    if (ids.empty()) {
      throw InputError(field, std::string("no object of ") + (category ? "category '" : "class '") +
                                  name.get<std::string>() + "' in the scenario's scene");
    }
  } else {
    throw InputError(field, "expected an id, a list of ids, {\"category\": C} or {\"class\": K}");
  }
  return ids;
}

std::vector<GoalTerm> ParseGoal(const json& goal, const scene::Scene& scene,
                                const std::string& field) {
  if (!goal.is_array() || goal.empty())
    throw InputError(field, "expected a non-empty list of predicates");
  std::vector<GoalTerm> terms;
  for (std::size_t i = 0; i < goal.size(); ++i) {
    const std::string where = field + "[" + std::to_string(i) + "]";
    const json& term = goal[i];
    if (!term.is_object() || !term.contains("object"))
      throw InputError(where, "expected {\"object\": ..., \"relation\": ..., ...}");
    json constraint = term;
    constraint.erase("object");
    for (const std::string& id : GoalObjects(term.at("object"), scene, where + ".object")) {
      const json set = {{"object", id}, {"constraints", json::array({constraint})}};
      try {
        GoalTerm parsed{constraints::ParseConstraintSet(set.dump(), &scene), ""};
        parsed.text = id + " " + constraints::Describe(parsed.set.constraints.front());
        terms.push_back(std::move(parsed));
      } catch (const InputError& e) {
        std::string inner = e.field();
        const std::string prefix = "constraints[0]";
        if (inner.rfind(prefix, 0) == 0) inner = inner.substr(prefix.size());
        throw InputError(where + inner, e.message());
      }
    }
  }
  return terms;
}

Scenario ParseScenario(const json& value, const std::string& field) {
  if (!value.is_object()) throw InputError(field, "expected a scenario object");
  scene::CheckKeys(value, field, kScenarioKeys);
  Scenario s;
  s.id = ReadString(value, "id", field);
  if (s.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
    throw InputError(field + ".id", "'" + s.id + "': use lower-case letters, digits, _ and -");
  const std::string named = field + " (" + s.id + ")";
  if (!value.contains("category")) throw InputError(named + ".category", "missing");
  s.category = ParseCategory(value.at("category"), named + ".category");
  s.command = ReadString(value, "command", named);
  if (!value.contains("scene")) throw InputError(named + ".scene", "missing (an inline scene)");
  try {
    s.scene = scene::ParseScene(value.at("scene").dump());
  } catch (const InputError& e) {
    throw InputError(named + ".scene" + (e.field().empty() ? "" : "." + e.field()), e.message());
  }
  if (value.contains("term")) s.term = ReadString(value, "term", named);
  if (s.category == Category::kSimple && s.term.empty())
    throw InputError(named + ".term", "a simple scenario names its spatial term (\"left_of\")");
  if (value.contains("expect")) {
    if (value.at("expect") != "refusal" && value.at("expect") != "success")
      throw InputError(named + ".expect", "expected \"refusal\" or \"success\"");
    s.expect_refusal = value.at("expect") == "refusal";
  } else {
    s.expect_refusal = s.category == Category::kInfeasible;
  }
  if (s.category == Category::kInfeasible && !s.expect_refusal)
    throw InputError(named + ".expect", "an infeasible scenario expects a refusal");
  if (value.contains("goal")) {
    if (s.expect_refusal)
      throw InputError(named + ".goal", "a scenario that expects a refusal has no goal");
    s.goal = ParseGoal(value.at("goal"), s.scene, named + ".goal");
  } else if (!s.expect_refusal) {
    throw InputError(named + ".goal", "missing (the predicates that must hold at the end)");
  }
  if (value.contains("unmoved_tolerance")) {
    s.unmoved_tolerance =
        scene::ReadNumber(value.at("unmoved_tolerance"), named + ".unmoved_tolerance");
    if (!(s.unmoved_tolerance > 0.0))
      throw InputError(named + ".unmoved_tolerance", "must be a positive distance in metres");
  }
  if (value.contains("max_steps")) {
    const json& steps = value.at("max_steps");
    if (!steps.is_number_integer() || steps.get<int>() < 1)
      throw InputError(named + ".max_steps", "expected a positive integer, got " + steps.dump());
    s.max_steps = steps.get<int>();
  }
  return s;
}

}  // namespace

const char* CategoryName(Category category) {
  switch (category) {
    case Category::kSimple:
      return "simple";
    case Category::kHighLevel:
      return "high_level";
    case Category::kInfeasible:
      return "infeasible";
  }
  return "?";
}

Suite ParseSuite(std::string_view json_text, const std::string& what) {
  const json document = scene::ParseJsonDocument(json_text, what);
  if (!document.is_object())
    throw InputError("", "a suite is a JSON object with \"version\", \"suite\" and \"scenarios\"");
  scene::CheckKeys(document, "", kSuiteKeys);
  if (!document.contains("version") || document.at("version") != 1)
    throw InputError("version", "expected 1");
  Suite suite;
  suite.name = ReadString(document, "suite", "");
  if (document.contains("description") && document.at("description").is_string())
    suite.description = document.at("description").get<std::string>();
  if (!document.contains("scenarios") || !document.at("scenarios").is_array() ||
      document.at("scenarios").empty()) {
    throw InputError("scenarios", "expected a non-empty list of scenarios");
  }
  std::set<std::string> ids;
  const json& scenarios = document.at("scenarios");
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string field = "scenarios[" + std::to_string(i) + "]";
    Scenario s = ParseScenario(scenarios[i], field);
    if (!ids.insert(s.id).second) throw InputError(field + ".id", "duplicate id '" + s.id + "'");
    suite.scenarios.push_back(std::move(s));
  }
  return suite;
}

Suite ReadSuiteFile(const std::string& path) {
  const std::string text = scene::ReadTextFile(path, "suite");
  try {
    Suite suite = ParseSuite(text);
    suite.path = path;
    return suite;
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message() + " (in " + path + ")");
  }
}

GoalCheck CheckGoal(const Scenario& scenario, const scene::Scene& final_scene, bool refused) {
  GoalCheck check;
  std::set<std::string> named;
  if (scenario.expect_refusal) {
    if (!refused) check.failures.push_back("did not refuse");
  } else {
    if (refused) check.failures.push_back("refused");
    for (const GoalTerm& term : scenario.goal) {
      named.insert(term.set.object);
      if (!final_scene.Find(term.set.object)) {
        const bool held = final_scene.held && final_scene.held->id == term.set.object;
        check.failures.push_back(term.text + ": " + term.set.object +
                                 (held ? " is still in the gripper" : " is not on the table"));
        continue;
      }
      try {
        for (const constraints::ConstraintCheck& c :
             constraints::CheckInScene(final_scene, term.set)) {
          if (!c.holds) check.failures.push_back(term.text + ": " + c.description);
        }
      } catch (const InputError& e) {
        check.failures.push_back(term.text + ": " + e.what());
      }
    }
  }
  // What no goal names stays put; on a refusal what was put back may differ by the tolerance too.
  for (const scene::Object& before : scenario.scene.objects) {
    if (named.count(before.id)) continue;
    const scene::Object* after = final_scene.Find(before.id);
    if (!after) {
      check.failures.push_back(before.id + " is no longer on the table");
      continue;
    }
    const double moved = (after->position - before.position).norm();
    if (moved > scenario.unmoved_tolerance) {
      check.failures.push_back(before.id + " moved " + scene::FormatMetres(moved) +
                               " (no goal names it; tolerance " +
                               scene::FormatMetres(scenario.unmoved_tolerance) + ")");
    }
  }
  check.met = check.failures.empty();
  return check;
}

}  // namespace placewise::eval
