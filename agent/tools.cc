#include <placewise/agent/tools.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include <placewise/agent/react_parser.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/language/reference.h>
#include <placewise/language/text.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include "scene/json_util.h"

namespace placewise::agent {
namespace {

using nlohmann::json;

std::string Position(const Eigen::Vector3d& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buffer;
}

std::string Position2(const Eigen::Vector3d& p) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f)", p.x(), p.y());
  return buffer;
}

std::string Named(const scene::Object& o) {
  return o.is_custom() || o.name == o.id ? o.id : o.id + " (" + o.name + ")";
}

ToolResult Fail(std::string observation, std::string code = "") {
  auto facts = std::make_shared<ToolFacts>();
  facts->code = std::move(code);
  return {std::move(observation), false, {}, std::move(facts)};
}

std::string Notes(const std::vector<std::string>& notes) {
  std::string out;
  for (const std::string& n : notes) {
    std::string sentence = n;
    if (!sentence.empty()) sentence[0] = static_cast<char>(std::toupper(sentence[0]));
    out += sentence + ". ";
  }
  return out;
}

// Resolves what the planner called an object to one id of the scene (or the held object).
std::string ResolveOne(const scene::Scene& scene, std::string_view input,
                       std::vector<std::string>* notes) {
  const std::string text(input);
  if (scene.Find(text) || (scene.held && scene.held->id == text)) return text;
  const language::Referents referents(scene, nullptr);
  const language::Resolved r = referents.Resolve(text);
  if (r.ids.size() != 1) {
    throw language::ReferenceError(language::ReferenceError::Kind::kAmbiguous, text, r.ids,
                                   "'" + text + "' names " + std::to_string(r.ids.size()) +
                                       " objects: " + scene::JoinList(r.ids) +
                                       "; name one by its id");
  }
  if (notes) notes->insert(notes->end(), r.notes.begin(), r.notes.end());
  return r.ids.front();
}

ToolResult GetObjectList(World& world) {
  const scene::Scene& scene = world.scene();
  std::vector<std::string> entries;
  for (const scene::Object& o : scene.objects) {
    const std::string where = WhereItRests(scene, o);
    entries.push_back(Named(o) + " at " + Position2(o.position) +
                      (where == "on the table" ? "" : " " + where));
  }
  std::string text = scene.objects.empty()
                         ? "The table is empty."
                         : "Objects on the table: " + scene::JoinList(entries) + ".";
  text += scene.held ? " You are holding " + Named(*scene.held) + "." : " You are holding nothing.";
  auto facts = std::make_shared<ToolFacts>();
  facts->table = scene;
  return {text, true, {}, std::move(facts)};
}

ToolResult GetObjectPose(World& world, std::string_view input) {
  const scene::Scene& scene = world.scene();
  if (input.empty())
    return Fail("get_object_pose needs an object, e.g. " +
                (scene.objects.empty() ? std::string("011_banana") : scene.objects.front().id) +
                ".");
  std::vector<std::string> notes;
  const std::string id = ResolveOne(scene, input, &notes);
  auto facts = std::make_shared<ToolFacts>();
  facts->notes = notes;
  if (scene.held && scene.held->id == id) {
    facts->object = *scene.held;
    facts->held = true;
    return {Notes(notes) + "You are holding " + Named(*scene.held) + ".", true, {}, facts};
  }
  const scene::Object& o = *scene.Find(id);
  char yaw[32];
  std::snprintf(yaw, sizeof yaw, "%.2f", o.yaw);
  facts->object = o;
  return {Notes(notes) + Named(o) + " is at " + Position(o.position) + " m, yaw " + yaw + " rad, " +
              WhereItRests(scene, o) + ".",
          true,
          {},
          facts};
}

ToolResult PickObject(World& world, std::string_view input) {
  scene::Scene& scene = world.scene();
  if (scene.held)
    return Fail("You are already holding " + scene.held->id + "; place or release it first.");
  if (input.empty())
    return Fail("pick_object needs an object, e.g. " +
                (scene.objects.empty() ? std::string("011_banana") : scene.objects.front().id) +
                ".");
  std::vector<std::string> notes;
  const std::string id = ResolveOne(scene, input, &notes);
  const scene::Object& object = *scene.Find(id);
  if (!object.graspable) return Fail(id + " cannot be grasped.", "infeasible");
  const std::vector<std::string> above = scene.ObjectsOn(id);
  if (!above.empty()) {
    return Fail("Cannot pick up " + id + ": " + scene::JoinList(above) +
                    (above.size() == 1 ? " is" : " are") + " on it; move " +
                    (above.size() == 1 ? "it" : "them") + " first.",
                "infeasible");
  }
  const execution::Outcome done = world.executor().Pick(scene, id);
  if (!done.ok()) return Fail("Cannot pick up " + id + ": " + done.reason + ".", "infeasible");
  auto facts = std::make_shared<ToolFacts>();
  facts->object = *scene.held;
  facts->held = true;
  facts->notes = notes;
  return {Notes(notes) + "You have picked up " + id + ".", true, {}, std::move(facts)};
}

// "left of 029_plate and near 013_apple"; "anywhere free" for no constraints.
std::string Described(const constraints::ConstraintSet& set) {
  std::vector<std::string> parts;
  for (const constraints::Constraint& c : set.constraints)
    parts.push_back(constraints::Describe(c));
  return parts.empty() ? "anywhere free" : scene::JoinList(parts);
}

// Solves and executes a placement of the held object.
ToolResult PlaceHeld(World& world, const constraints::ConstraintSet& set, const std::string& verb,
                     std::vector<ModelCall> calls) {
  scene::Scene& scene = world.scene();
  const std::string id = scene.held->id;
  // The solver offers its poses best first to the executor (can the arm reach it?); when a
  // motion to the chosen pose still fails, the next-best pose away from it is tried.
  constexpr int kAttempts = 3;
  constexpr double kApart = 0.03;  // m: a retry goes at least this far from a failed pose
  std::vector<Eigen::Vector3d> failed;
  solver::PlacementSolver::Options options = world.solver().options();
  execution::Executor& executor = world.executor();
  options.accept = [&](const Eigen::Vector3d& position, double yaw) {
    for (const Eigen::Vector3d& f : failed) {
      if ((f - position).head<2>().norm() < kApart) return false;
    }
    return executor.CanPlace(scene, position, yaw);
  };
  const solver::PlacementSolver solver(options);
  std::string reason;
  auto failure = [&](std::string text, std::string code) {
    ToolResult r = Fail(std::move(text), std::move(code));
    r.calls = std::move(calls);
    return r;
  };
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const solver::PlacementResult result = solver.Solve(scene, set);
    if (!result.placed()) {
      if (!reason.empty()) break;  // no other pose: report why the last one failed
      const std::string why =
          result.rejected > 0
              ? "there is room " + Described(set) + ", but the arm cannot reach or let go of " +
                    id + " at any of its " + std::to_string(result.rejected) +
                    " free places (out of reach, or the hand would touch a neighbour)"
              : result.message;
      const constraints::PlacementProblem problem(scene, set);
      const bool off = problem.infeasibility() && problem.infeasibility()->off_table;
      return failure("Cannot place " + id + ": " + why + ".", off ? "off_table" : "infeasible");
    }
    const execution::Outcome done = executor.Place(scene, result.position(), result.pose.yaw);
    if (!done.ok()) {
      reason = done.reason;
      failed.push_back(result.position());
      continue;
    }
    std::vector<std::string> holds;
    for (const constraints::ConstraintCheck& c : result.verification.constraints) {
      std::string part = c.description;
      // A distance asked for: the one reached.
      if (c.gap && c.constraint.thresholds.min_gap && c.constraint.thresholds.max_gap) {
        char gap[48];
        std::snprintf(gap, sizeof gap, " (gap %.3f m)", *c.gap);
        part += gap;
      }
      holds.push_back(part);
    }
    const std::string what = holds.empty() ? "" : " " + scene::JoinList(holds);
    auto facts = std::make_shared<ToolFacts>();
    facts->object = *scene.Find(id);
    ToolResult r{"You have " + verb + " " + id + what + " at " + Position(result.position()) + ".",
                 true, std::move(calls), std::move(facts)};
    return r;
  }
  return failure("Cannot place " + id + ": " + reason + ".", "infeasible");
}

// An object whose removal lets `set` hold in `scene` (where it does not now): the nearest
// movable one to the place that is not a reference; nothing when none does.
std::string BlockerOf(const scene::Scene& scene, const constraints::ConstraintSet& set,
                      const solver::PlacementSolver& solver) {
  std::vector<std::string> references;
  for (const constraints::Constraint& c : set.constraints) {
    if (!c.negated) references.insert(references.end(), c.reference.begin(), c.reference.end());
  }
  const scene::Object* anchor = references.empty() ? nullptr : scene.Find(references.front());
  scene::Point2 target = anchor ? anchor->FootprintCentroid() : scene::Point2::Zero();
  for (const constraints::Constraint& c : set.constraints) {
    if (c.relation == constraints::Relation::kAt && !c.negated) target = c.point;
  }
  std::vector<std::pair<double, const scene::Object*>> candidates;
  for (const scene::Object& o : scene.objects) {
    // On the table, or inside the container it should go into (an orange in the way of a banana).
    const scene::Resting resting = scene.RestingOn(o);
    const bool inside_reference =
        resting.kind == scene::Resting::Kind::kInside &&
        std::find(references.begin(), references.end(), resting.id) != references.end();
    if (!o.graspable || o.id == set.object ||
        std::find(references.begin(), references.end(), o.id) != references.end() ||
        !scene.ObjectsOn(o.id).empty() ||
        (resting.kind != scene::Resting::Kind::kTable && !inside_reference)) {
      continue;
    }
    candidates.emplace_back((o.FootprintCentroid() - target).norm(), &o);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  constexpr std::size_t kTries = 4;
  for (std::size_t i = 0; i < candidates.size() && i < kTries; ++i) {
    scene::Scene without = scene;
    const std::string id = candidates[i].second->id;
    std::erase_if(without.objects, [&](const scene::Object& o) { return o.id == id; });
    if (solver.Solve(without, set).placed()) return id;
  }
  return "";
}

// The object and place of a check_placement or place_object input: JSON, "OBJECT: WHERE", or
// (with an object in the hand) a place for it.
struct Request {
  constraints::ConstraintSet set;
  std::vector<ModelCall> calls;
  std::string error;
};

Request ReadRequest(World& world, std::string_view input, const std::string& default_object,
                    std::vector<std::string>* notes, bool points) {
  Request request;
  const scene::Scene& scene = world.scene();
  std::string text(input);
  if (const auto set = ConstraintsFromJson(text, default_object, scene, points)) {
    request.set = *set;
    return request;
  }
  std::string object = default_object;
  std::string where = text;
  const std::size_t colon = text.find(':');
  if (colon != std::string::npos) {
    object = ResolveOne(scene, text.substr(0, colon), notes);
    where = text.substr(colon + 1);
  }
  if (object.empty()) {
    request.error = "say which object, e.g. \"013_apple: inside 024_bowl\"";
    return request;
  }
  ReasonerResult reasoned = world.reasoner().Reason(scene, object, where);
  request.calls = std::move(reasoned.calls);
  if (!reasoned.constraints) {
    request.error = reasoned.error;
    return request;
  }
  request.set = *reasoned.constraints;
  return request;
}

ToolResult CheckPlacement(World& world, std::string_view input, bool points) {
  const scene::Scene& scene = world.scene();
  if (input.empty())
    return Fail("check_placement needs an object and a place, e.g. \"013_apple: inside 024_bowl\".");
  std::vector<std::string> notes;
  const std::string held = scene.held ? scene.held->id : "";
  Request request = ReadRequest(world, input, held, &notes, points);
  if (!request.error.empty()) {
    ToolResult r = Fail("Cannot check it: " + request.error + ".");
    r.calls = std::move(request.calls);
    return r;
  }
  const std::string& object = request.set.object;
  // The object as lifted: where it stands does not count against its new place.
  scene::Scene lifted = scene;
  if (const scene::Object* o = scene.Find(object)) {
    lifted.held = *o;
    std::erase_if(lifted.objects, [&](const scene::Object& x) { return x.id == object; });
  }
  auto facts = std::make_shared<ToolFacts>();
  facts->notes = notes;
  PlacementCheck check;
  const std::string where = Described(request.set);
  const constraints::PlacementProblem problem(lifted, request.set,
                                              world.solver().options().problem);
  if (problem.infeasibility()) {
    check.verdict = PlacementCheck::Verdict::kNever;
    check.reason = problem.infeasibility()->reason;
    check.code = problem.infeasibility()->off_table ? "off_table" : "infeasible";
  } else {
    // As the placement will be solved: a container's upper layers included.
    const solver::PlacementResult result = world.solver().Solve(lifted, request.set);
    if (result.placed()) {
      check.verdict = PlacementCheck::Verdict::kFits;
    } else {
      check.verdict = PlacementCheck::Verdict::kNoRoom;
      check.reason = result.message;
      check.code = "infeasible";
      check.blocker = BlockerOf(lifted, request.set, world.solver());
    }
  }
  for (const constraints::Constraint& c : request.set.constraints) {
    if (!c.reference.empty() && !c.negated && check.anchor.empty()) check.anchor = c.reference.front();
  }
  std::string text;
  switch (check.verdict) {
    case PlacementCheck::Verdict::kFits:
      text = object + " fits " + where + ".";
      break;
    case PlacementCheck::Verdict::kNever:
      text = object + " can never be " + where + ": " + check.reason + ".";
      break;
    case PlacementCheck::Verdict::kNoRoom:
      text = "There is no room for " + object + " " + where + " now (" + check.reason + ")" +
             (check.blocker.empty() ? "; moving one object away would not help."
                                    : "; moving " + check.blocker + " out of the way would make room.");
      break;
  }
  facts->check = check;
  ToolResult r{Notes(notes) + text, check.verdict == PlacementCheck::Verdict::kFits,
               std::move(request.calls), std::move(facts)};
  return r;
}

ToolResult PlaceObject(World& world, std::string_view input, bool points) {
  scene::Scene& scene = world.scene();
  if (!scene.held) return Fail("You are not holding anything; pick up an object first.");
  if (input.empty())
    return Fail("place_object needs a location, e.g. \"to the left of the plate\".");
  std::vector<std::string> notes;
  Request request;
  const std::string text(input);
  if (const auto set = ConstraintsFromJson(text, scene.held->id, scene, points)) {
    request.set = *set;
  } else {
    ReasonerResult reasoned = world.reasoner().Reason(scene, scene.held->id, text);
    request.calls = std::move(reasoned.calls);
    if (!reasoned.constraints) {
      ToolResult r = Fail("Cannot place " + scene.held->id + ": " + reasoned.error);
      r.calls = std::move(request.calls);
      return r;
    }
    request.set = *reasoned.constraints;
  }
  if (request.set.object != scene.held->id) {
    return Fail("You are holding " + scene.held->id + ", not " + request.set.object + ".");
  }
  return PlaceHeld(world, request.set, "placed", std::move(request.calls));
}

ToolResult ReleaseObject(World& world) {
  scene::Scene& scene = world.scene();
  if (!scene.held) return Fail("You are not holding anything.");
  return PlaceHeld(
      world,
      constraints::ConstraintSet::For(
          scene.held->id, {constraints::Constraint::InRegion(constraints::Region::kAnywhere)}),
      "released", {});
}

ToolResult AskUser(World& world, std::string_view input) {
  if (input.empty()) return Fail("ask_user needs the question to ask.");
  auto facts = std::make_shared<ToolFacts>();
  facts->question = std::string(input);
  // The objects the question offers: the ids it names.
  const scene::Scene& scene = world.scene();
  for (const language::Token& t : language::Tokenize(input)) {
    if (t.separator) continue;
    for (const scene::Object& o : scene.objects) {
      if (scene::Lowercase(o.id) == t.text &&
          std::find(facts->candidates.begin(), facts->candidates.end(), o.id) ==
              facts->candidates.end()) {
        facts->candidates.push_back(o.id);
      }
    }
  }
  return {"The question goes to the user; their answer will come as the next command.", true, {},
          std::move(facts)};
}

}  // namespace

std::optional<constraints::ConstraintSet> ConstraintsFromJson(std::string_view input,
                                                              const std::string& object,
                                                              const scene::Scene& scene,
                                                              bool points) {
  const std::size_t first = input.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || (input[first] != '{' && input[first] != '[')) {
    return std::nullopt;
  }
  // (held to the input limits; a syntax error names its line and column, never the library)
  const json value = scene::ParseJsonDocument(input.substr(first), "Action Input");
  json set;
  if (value.is_array()) {
    set = {{"object", object}, {"constraints", value}};
  } else if (value.is_object() && value.contains("relation")) {
    set = {{"object", object}, {"constraints", json::array({value})}};
  } else if (value.is_object()) {
    set = value;
    if (!set.contains("object")) set["object"] = object;
  } else {
    throw scene::InputError("input", "expected a constraint set, a list of constraints or one");
  }
  // The object must be known for the references to be checked against it.
  if (!set.at("object").is_string() || set.at("object").get<std::string>().empty()) {
    throw scene::InputError("input.object", "say which object the constraints are for");
  }
  constraints::ConstraintSet parsed = constraints::ParseConstraintSet(set.dump(), &scene);
  if (!points) {
    for (const constraints::Constraint& c : parsed.constraints) {
      if (c.relation == constraints::Relation::kAt) {
        throw scene::InputError(
            "input", "a raw point (the at relation) is not for the planner to give: say where "
                     "with relations to objects or the table's regions, e.g. \"to the left of "
                     "029_plate\"");
      }
    }
  }
  return parsed;
}

std::string WhereItRests(const scene::Scene& scene, const scene::Object& object) {
  const scene::Resting r = scene.RestingOn(object);
  switch (r.kind) {
    case scene::Resting::Kind::kOnTop:
      return "on top of " + r.id;
    case scene::Resting::Kind::kInside:
      return "inside " + r.id;
    default:
      return "on the table";
  }
}

int DefaultStepBudget(const scene::Scene& scene) {
  const int objects = static_cast<int>(scene.objects.size()) + (scene.held ? 1 : 0);
  return 15 + 3 * std::max(0, objects - 3);
}

World::World(scene::Scene scene, execution::Executor& executor, PlacementReasoner& reasoner,
             solver::PlacementSolver::Options solver_options)
    : scene_(std::move(scene)),
      executor_(executor),
      reasoner_(reasoner),
      solver_(std::move(solver_options)) {}

ToolBox::ToolBox(bool points)
    : specs_({{"get_object_list",
               "lists the objects on the table by id (and everyday name) with their position "
               "(x, y in metres) and what they stand on, and what you hold. Input: nothing."},
              {"get_object_pose",
               "the position (x, y, z in metres; left is +y, nearer the robot is -x), yaw and "
               "support of one object. Input: an object id or name."},
              {"check_placement",
               "whether an object can go somewhere, without moving anything: it fits, there is "
               "no room now (and which object is in the way), or it can never be there (and "
               "why). Input: \"OBJECT: LOCATION\", e.g. \"013_apple: inside 024_bowl\"."},
              {"pick_object",
               "picks up one object; your hand must be empty and nothing may stand on the object. "
               "Input: an object id or name."},
              {"place_object",
               "places the object you hold where the input says, as a person would say it, e.g. "
               "\"to the left of 029_plate\", \"in the bowl\", \"between the apple and the "
               "orange\", or as constraints in JSON. Input: the location."},
              {"release_object",
               "puts the object you hold down anywhere free on the table. Input: nothing."},
              {kAskUser,
               "asks the user a question when the command is ambiguous or misses something "
               "(which object, where); name the candidate objects by id. The episode ends and "
               "the user's answer comes as the next command. Input: the question."}}),
      points_(points) {}

std::vector<std::string> ToolBox::names() const {
  std::vector<std::string> out;
  for (const ToolSpec& spec : specs_) out.push_back(spec.name);
  return out;
}

std::string ToolBox::Describe() const {
  std::string out;
  for (const ToolSpec& spec : specs_) out += spec.name + ": " + spec.description + "\n";
  return out;
}

ToolResult ToolBox::Run(World& world, std::string_view name, std::string_view input) const {
  // What a tool reads is a name or a short phrase; a longer input is a model gone astray.
  if (input.size() > scene::limits::kActionInputBytes) {
    return Fail("The Action Input is " + std::to_string(input.size()) +
                " bytes, more than the limit of " +
                std::to_string(scene::limits::kActionInputBytes) +
                "; give an object id or a short location.");
  }
  if (const std::size_t at = scene::InvalidUtf8At(input); at != std::string_view::npos) {
    return Fail("The Action Input is not UTF-8 text (byte " + std::to_string(at) + ").");
  }
  try {
    if (name == "get_object_list") return GetObjectList(world);
    if (name == "get_object_pose") return GetObjectPose(world, input);
    if (name == "check_placement") return CheckPlacement(world, input, points_);
    if (name == "pick_object") return PickObject(world, input);
    if (name == "place_object") return PlaceObject(world, input, points_);
    if (name == "release_object") return ReleaseObject(world);
    if (name == kAskUser) return AskUser(world, input);
  } catch (const scene::InputError& e) {
    // A reference that names nothing or several things, a bad phrase: the planner may retry.
    return Fail(e.message() + ".");
  }
  return Fail(UnknownToolObservation(name, names()));
}

}  // namespace placewise::agent
