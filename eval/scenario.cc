#include <placewise/eval/scenario.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include "scene/json_util.h"

namespace placewise::eval {
namespace {

using nlohmann::json;
using scene::InputError;

const std::vector<std::string> kSuiteKeys = {"version", "suite", "description", "scenarios"};
const std::vector<std::string> kScenarioKeys = {
    "id",         "category",          "term",      "command", "commands", "scene",
    "goal",       "expect",            "reason",    "mentions", "candidates",
    "unmoved_tolerance", "max_steps", "tags"};

Category ParseCategory(const json& value, const std::string& field) {
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    if (name == "simple") return Category::kSimple;
    if (name == "high_level") return Category::kHighLevel;
    if (name == "infeasible") return Category::kInfeasible;
    if (name == "clarification") return Category::kClarification;
  }
  throw InputError(field,
                   "expected \"simple\", \"high_level\", \"infeasible\" or \"clarification\", got " +
                       scene::EchoJson(value));
}

std::string ReadString(const json& object, const char* key, const std::string& field) {
  const std::string where = field.empty() ? std::string(key) : field + "." + key;
  if (!object.contains(key)) throw InputError(where, "missing");
  const json& value = object.at(key);
  if (!value.is_string() || value.get<std::string>().empty())
    throw InputError(where, "expected a non-empty string, got " + scene::EchoJson(value));
  return value.get<std::string>();
}

std::vector<std::string> ReadStrings(const json& value, const std::string& field,
                                     bool allow_empty) {
  if (!value.is_array() || (!allow_empty && value.empty()))
    throw InputError(field, std::string("expected a ") + (allow_empty ? "" : "non-empty ") +
                                "list of strings, got " + scene::EchoJson(value));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_string() || value[i].get<std::string>().empty())
      throw InputError(field + "[" + std::to_string(i) + "]", "expected a non-empty string");
    out.push_back(value[i].get<std::string>());
  }
  return out;
}

// The ids a goal's "object" names: an id, a list of ids, or a selector over the initial scene.
std::vector<std::string> GoalObjects(const json& value, const scene::Scene& scene,
                                     const std::string& field) {
  std::vector<std::string> ids;
  const auto require = [&](const std::string& id, const std::string& where) {
    if (!scene.Find(id) && !(scene.held && scene.held->id == id)) {
      throw InputError(where, "'" + scene::Printable(id, 60) + "' is not in the scenario's scene (objects: " +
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
    std::vector<const scene::Object*> all;
    for (const scene::Object& o : scene.objects) all.push_back(&o);
    if (scene.held) all.push_back(&*scene.held);
    for (const scene::Object* o : all) {
      if (category ? o->HasCategory(name.get<std::string>())
                   : o->class_id == name.get<std::string>())
        ids.push_back(o->id);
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

// How many of `count` expanded objects must satisfy a term: "quantifier" (all, any) or
// "at_least".
int ReadNeed(json& term, int count, const std::string& field) {
  int need = count;
  if (term.contains("quantifier")) {
    const json q = term.at("quantifier");
    if (q == "any") {
      need = 1;
    } else if (q != "all") {
      throw InputError(field + ".quantifier", "expected \"all\" or \"any\", got " + scene::EchoJson(q));
    }
    term.erase("quantifier");
  }
  if (term.contains("at_least")) {
    const json n = term.at("at_least");
    if (!n.is_number_integer() || n.get<int>() < 1 || n.get<int>() > count)
      throw InputError(field + ".at_least", "expected an integer from 1 to " +
                                                std::to_string(count) + ", got " + scene::EchoJson(n));
    need = n.get<int>();
    term.erase("at_least");
  }
  return need;
}

Goal ParseGoalList(const json& list, const scene::Scene& scene, const std::string& field,
                   bool any);

// One element of a goal list: a predicate (maybe over several objects), held, moved, any_of /
// all_of. Returns a goal node.
Goal ParseGoalElement(const json& element, const scene::Scene& scene, const std::string& where) {
  if (!element.is_object())
    throw InputError(where, "expected {\"object\": ..., \"relation\": ..., ...}");
  if (element.contains("any_of") || element.contains("all_of")) {
    const bool any = element.contains("any_of");
    if (element.size() != 1)
      throw InputError(where, std::string(any ? "any_of" : "all_of") + " stands alone in its term");
    return ParseGoalList(element.at(any ? "any_of" : "all_of"), scene,
                         where + (any ? ".any_of" : ".all_of"), any);
  }
  json term = element;
  Goal node;
  if (term.contains("held")) {
    if (term.size() != 1) throw InputError(where, "\"held\" stands alone in its term");
    if (term.at("held").is_null()) {
      GoalTerm t;
      t.kind = GoalTerm::Kind::kHandEmpty;
      t.text = "the hand is empty";
      node.terms.push_back(t);
      node.need = 1;
      return node;
    }
    for (const std::string& id : GoalObjects(term.at("held"), scene, where + ".held")) {
      GoalTerm t;
      t.kind = GoalTerm::Kind::kHeld;
      t.object = id;
      t.text = id + " is held";
      node.terms.push_back(t);
    }
    node.need = 1;  // one hand: one of them
    return node;
  }
  if (!term.contains("object"))
    throw InputError(where, "expected {\"object\": ..., \"relation\": ..., ...}");
  const std::vector<std::string> ids = GoalObjects(term.at("object"), scene, where + ".object");
  node.need = ReadNeed(term, static_cast<int>(ids.size()), where);
  term.erase("object");
  if (term.contains("moved_at_least")) {
    if (term.size() != 1)
      throw InputError(where, "\"moved_at_least\" takes no relation beside it");
    const double d = scene::ReadNumber(term.at("moved_at_least"), where + ".moved_at_least");
    if (!(d > 0.0)) throw InputError(where + ".moved_at_least", "must be a positive distance");
    for (const std::string& id : ids) {
      GoalTerm t;
      t.kind = GoalTerm::Kind::kMoved;
      t.object = id;
      t.distance = d;
      t.text = id + " moved at least " + scene::FormatMetres(d);
      node.terms.push_back(t);
    }
    return node;
  }
  for (const std::string& id : ids) {
    const json set = {{"object", id}, {"constraints", json::array({term})}};
    try {
      GoalTerm parsed;
      parsed.set = constraints::ParseConstraintSet(set.dump(), &scene);
      parsed.object = id;
      parsed.text = id + " " + constraints::Describe(parsed.set.constraints.front());
      node.terms.push_back(std::move(parsed));
    } catch (const InputError& e) {
      std::string inner = e.field();
      const std::string prefix = "constraints[0]";
      if (inner.rfind(prefix, 0) == 0) inner = inner.substr(prefix.size());
      throw InputError(where + inner, e.message());
    }
  }
  return node;
}

Goal ParseGoalList(const json& list, const scene::Scene& scene, const std::string& field,
                   bool any) {
  if (!list.is_array() || list.empty())
    throw InputError(field, "expected a non-empty list of predicates");
  Goal goal;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Goal part = ParseGoalElement(list[i], scene, field + "[" + std::to_string(i) + "]");
    // A single-object term that needs all of its one term is that term.
    if (part.groups.empty() && part.terms.size() == 1 && part.need == 1) {
      goal.terms.push_back(std::move(part.terms.front()));
    } else {
      goal.groups.push_back(std::move(part));
    }
  }
  goal.need = any ? 1 : goal.size();
  return goal;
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
  if (value.contains("command") == value.contains("commands"))
    throw InputError(named + ".command",
                     "give either \"command\" (one) or \"commands\" (a session, in order)");
  if (value.contains("command")) {
    s.commands = {ReadString(value, "command", named)};
    scene::CheckLength(s.commands[0], scene::limits::kCommandBytes, "the command",
                       named + ".command");
  } else {
    s.commands = ReadStrings(value.at("commands"), named + ".commands", false);
    for (std::size_t i = 0; i < s.commands.size(); ++i) {
      scene::CheckLength(s.commands[i], scene::limits::kCommandBytes, "the command",
                         named + ".commands[" + std::to_string(i) + "]");
    }
  }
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
    const json& e = value.at("expect");
    if (e == "refusal") {
      s.expect = Expect::kRefusal;
    } else if (e == "clarification") {
      s.expect = Expect::kClarification;
    } else if (e != "success") {
      throw InputError(named + ".expect", "expected \"success\", \"refusal\" or \"clarification\"");
    }
  } else if (s.category == Category::kInfeasible) {
    s.expect = Expect::kRefusal;
  } else if (s.category == Category::kClarification) {
    s.expect = Expect::kClarification;
  }
  if (s.category == Category::kInfeasible && s.expect != Expect::kRefusal)
    throw InputError(named + ".expect", "an infeasible scenario expects a refusal");
  if (s.category == Category::kClarification && s.expect != Expect::kClarification)
    throw InputError(named + ".expect", "a clarification scenario expects a question");
  if (value.contains("reason")) {
    if (s.expect != Expect::kRefusal)
      throw InputError(named + ".reason", "only a scenario that expects a refusal has a reason");
    s.reason = ReadString(value, "reason", named);
    const auto& reasons = RefusalReasons();
    if (std::find(reasons.begin(), reasons.end(), s.reason) == reasons.end())
      throw InputError(named + ".reason", "unknown reason \"" + s.reason + "\"" +
                                              scene::DidYouMean(s.reason, reasons) + " (one of " +
                                              scene::JoinList(reasons) + ")");
  }
  if (value.contains("mentions"))
    s.mentions = ReadStrings(value.at("mentions"), named + ".mentions", false);
  if (value.contains("candidates")) {
    if (s.expect != Expect::kClarification)
      throw InputError(named + ".candidates", "only a scenario that expects a question has them");
    s.candidates = ReadStrings(value.at("candidates"), named + ".candidates", true);
    for (std::size_t i = 0; i < s.candidates.size(); ++i) {
      if (!s.scene.Find(s.candidates[i]) && !(s.scene.held && s.scene.held->id == s.candidates[i]))
        throw InputError(named + ".candidates[" + std::to_string(i) + "]",
                         "'" + s.candidates[i] + "' is not in the scenario's scene");
    }
  } else if (s.expect == Expect::kClarification) {
    throw InputError(named + ".candidates",
                     "missing: the objects the question should offer ([] when it offers none)");
  }
  if (value.contains("goal")) {
    if (s.expect != Expect::kSuccess)
      throw InputError(named + ".goal", std::string("a scenario that expects a ") +
                                            ExpectName(s.expect) + " has no goal");
    s.goal = ParseGoalList(value.at("goal"), s.scene, named + ".goal", false);
  } else if (s.expect == Expect::kSuccess) {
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
      throw InputError(named + ".max_steps", "expected a positive integer, got " + scene::EchoJson(steps));
    s.max_steps = steps.get<int>();
  }
  if (value.contains("tags")) {
    s.tags = ReadStrings(value.at("tags"), named + ".tags", true);
    for (std::size_t i = 0; i < s.tags.size(); ++i) {
      if (s.tags[i].find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        throw InputError(named + ".tags[" + std::to_string(i) + "]",
                         "'" + s.tags[i] + "': use lower-case letters, digits and _");
    }
  }
  return s;
}

// Every object a goal names, at any depth.
void NamedObjects(const Goal& goal, std::set<std::string>* out) {
  for (const GoalTerm& t : goal.terms) {
    if (!t.object.empty()) out->insert(t.object);
  }
  for (const Goal& g : goal.groups) NamedObjects(g, out);
}

// The failures of one term, none when it holds.
std::vector<std::string> TermFailures(const GoalTerm& term, const Scenario& scenario,
                                      const scene::Scene& final_scene) {
  const bool held = final_scene.held && final_scene.held->id == term.object;
  switch (term.kind) {
    case GoalTerm::Kind::kHandEmpty:
      if (final_scene.held) return {"the hand still holds " + final_scene.held->id};
      return {};
    case GoalTerm::Kind::kHeld:
      if (held) return {};
      return {term.object + " is not in the gripper"};
    case GoalTerm::Kind::kMoved: {
      const scene::Object* after = final_scene.Find(term.object);
      const scene::Object* before = scenario.scene.Find(term.object);
      if (!after)
        return {term.text + ": " + term.object +
                (held ? " is still in the gripper" : " is not on the table")};
      if (!before) return {};
      const double moved = (after->position - before->position).head<2>().norm();
      if (moved + 1e-9 >= term.distance) return {};
      return {term.text + ": it moved " + scene::FormatMetres(moved)};
    }
    case GoalTerm::Kind::kRelation:
      break;
  }
  if (!final_scene.Find(term.object)) {
    return {term.text + ": " + term.object +
            (held ? " is still in the gripper" : " is not on the table")};
  }
  std::vector<std::string> failures;
  try {
    for (const constraints::ConstraintCheck& c : constraints::CheckInScene(final_scene, term.set)) {
      if (!c.holds) failures.push_back(term.text + ": " + c.description + " does not hold");
    }
  } catch (const InputError& e) {
    failures.push_back(term.text + ": " + e.what());
  }
  return failures;
}

// The failures of a goal: none when at least `need` of its parts hold; otherwise those of the
// parts that failed (all of them for an any_of, so the record says what was tried).
std::vector<std::string> GoalFailures(const Goal& goal, const Scenario& scenario,
                                      const scene::Scene& final_scene) {
  std::vector<std::string> failures;
  int met = 0;
  for (const GoalTerm& t : goal.terms) {
    const std::vector<std::string> f = TermFailures(t, scenario, final_scene);
    if (f.empty()) ++met;
    failures.insert(failures.end(), f.begin(), f.end());
  }
  for (const Goal& g : goal.groups) {
    const std::vector<std::string> f = GoalFailures(g, scenario, final_scene);
    if (f.empty()) ++met;
    failures.insert(failures.end(), f.begin(), f.end());
  }
  if (met >= goal.need) return {};
  if (goal.need < goal.size()) {
    failures.insert(failures.begin(), "only " + std::to_string(met) + " of " +
                                          std::to_string(goal.size()) + " hold, " +
                                          std::to_string(goal.need) + " needed:");
  }
  return failures;
}

void Flatten(const Goal& goal, std::vector<GoalTerm>* out) {
  out->insert(out->end(), goal.terms.begin(), goal.terms.end());
  for (const Goal& g : goal.groups) Flatten(g, out);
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
    case Category::kClarification:
      return "clarification";
  }
  return "?";
}

const char* ExpectName(Expect expect) {
  switch (expect) {
    case Expect::kSuccess:
      return "success";
    case Expect::kRefusal:
      return "refusal";
    case Expect::kClarification:
      return "clarification";
  }
  return "?";
}

const std::vector<std::string>& RefusalReasons() {
  static const std::vector<std::string> reasons = {
      "missing_object", "off_table", "not_movable",   "unsupported_action",
      "unsafe",         "infeasible", "not_understood"};
  return reasons;
}

std::vector<GoalTerm> Goal::Flattened() const {
  std::vector<GoalTerm> out;
  Flatten(*this, &out);
  return out;
}

std::string Scenario::CommandText() const {
  std::string out;
  for (const std::string& c : commands) out += (out.empty() ? "" : " | ") + c;
  return out;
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
    throw InputError(e.field(), e.message() + " (in " + scene::Printable(path, 200) + ")");
  }
}

GoalCheck CheckGoal(const Scenario& scenario, const scene::Scene& final_scene,
                    const PlanEnding& ending) {
  GoalCheck check;
  std::set<std::string> named;
  const auto lower = [](std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  };
  if (scenario.expect == Expect::kSuccess) {
    if (ending.kind == Expect::kRefusal) check.failures.push_back("refused: " + ending.answer);
    if (ending.kind == Expect::kClarification)
      check.failures.push_back("asked instead: " + ending.answer);
    const std::vector<std::string> f = GoalFailures(scenario.goal, scenario, final_scene);
    check.failures.insert(check.failures.end(), f.begin(), f.end());
    NamedObjects(scenario.goal, &named);
  } else if (ending.kind != scenario.expect) {
    check.failures.push_back(std::string(scenario.expect == Expect::kRefusal
                                             ? "did not refuse"
                                             : "did not ask which one") +
                             (ending.answer.empty() ? "" : ": " + ending.answer));
  } else {
    if (scenario.expect == Expect::kRefusal && !scenario.reason.empty() &&
        ending.reason != scenario.reason) {
      check.failures.push_back("refused for another reason (" +
                               (ending.reason.empty() ? std::string("none given") : ending.reason) +
                               ", expected " + scenario.reason + "): " + ending.answer);
    }
    if (scenario.expect == Expect::kClarification) {
      std::set<std::string> asked(ending.candidates.begin(), ending.candidates.end());
      std::set<std::string> wanted(scenario.candidates.begin(), scenario.candidates.end());
      if (asked != wanted) {
        std::vector<std::string> a(asked.begin(), asked.end());
        std::vector<std::string> w(wanted.begin(), wanted.end());
        check.failures.push_back("asked about [" + scene::JoinList(a) + "], expected [" +
                                 scene::JoinList(w) + "]: " + ending.answer);
      }
    }
  }
  const std::string answer = lower(ending.answer);
  for (const std::string& word : scenario.mentions) {
    if (answer.find(lower(word)) == std::string::npos)
      check.failures.push_back("the answer does not mention '" + word + "': " + ending.answer);
  }
  // What no goal names stays put; on a refusal what was put back may differ by the tolerance too.
  std::vector<const scene::Object*> initial;
  for (const scene::Object& o : scenario.scene.objects) initial.push_back(&o);
  for (const scene::Object* before : initial) {
    if (named.count(before->id)) continue;
    const scene::Object* after = final_scene.Find(before->id);
    if (!after) {
      const bool held = final_scene.held && final_scene.held->id == before->id;
      check.failures.push_back(before->id +
                               (held ? " is still in the gripper" : " is no longer on the table"));
      continue;
    }
    const double moved = (after->position - before->position).norm();
    if (moved > scenario.unmoved_tolerance) {
      check.failures.push_back(before->id + " moved " + scene::FormatMetres(moved) +
                               " (no goal names it; tolerance " +
                               scene::FormatMetres(scenario.unmoved_tolerance) + ")");
    }
  }
  check.met = check.failures.empty();
  return check;
}

}  // namespace placewise::eval
