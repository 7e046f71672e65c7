#include "agent/tools.h"

#include <cstdio>

#include "agent/react_parser.h"
#include "constraints/placement_problem.h"
#include "scene/names.h"
#include "language/reference.h"

namespace placewise::agent {
namespace {

std::string Position(const Eigen::Vector3d& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buffer;
}

std::string Named(const scene::Object& o) {
  return o.is_custom() || o.name == o.id ? o.id : o.id + " (" + o.name + ")";
}

ToolResult Fail(std::string observation) { return {std::move(observation), false, {}}; }

// Resolves what the planner called an object to one id of the scene.
std::string ResolveOne(const scene::Scene& scene, std::string_view input) {
  const std::string text(input);
  if (scene.Find(text)) return text;
  const language::ReferenceMatch match = language::ResolveReference(scene, text);
  if (match.ids.size() != 1) {
    throw language::ReferenceError(language::ReferenceError::Kind::kAmbiguous, text, match.ids,
                                "'" + text + "' names " + std::to_string(match.ids.size()) +
                                    " objects: " + scene::JoinList(match.ids) +
                                    "; name one by its id");
  }
  return match.ids.front();
}

std::string Where(const scene::Scene& scene, const scene::Object& object) {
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

ToolResult GetObjectList(World& world) {
  const scene::Scene& scene = world.scene();
  std::vector<std::string> names;
  for (const scene::Object& o : scene.objects) names.push_back(Named(o));
  std::string text = scene.objects.empty()
                         ? "The table is empty."
                         : "Objects on the table: " + scene::JoinList(names) + ".";
  text += scene.held ? " You are holding " + Named(*scene.held) + "." : " You are holding nothing.";
  return {text, true, {}};
}

ToolResult GetObjectPose(World& world, std::string_view input) {
  const scene::Scene& scene = world.scene();
  if (input.empty())
    return Fail("get_object_pose needs an object, e.g. " +
                (scene.objects.empty() ? std::string("011_banana") : scene.objects.front().id) +
                ".");
  if (scene.held &&
      (scene.held->id == input || scene::Lowercase(scene.held->name) == scene::Lowercase(input))) {
    return {"You are holding " + Named(*scene.held) + ".", true, {}};
  }
  const scene::Object& o = *scene.Find(ResolveOne(scene, input));
  char yaw[32];
  std::snprintf(yaw, sizeof yaw, "%.2f", o.yaw);
  return {Named(o) + " is at " + Position(o.position) + " m, yaw " + yaw + " rad, " +
              Where(scene, o) + ".",
          true,
          {}};
}

ToolResult PickObject(World& world, std::string_view input) {
  scene::Scene& scene = world.scene();
  if (scene.held)
    return Fail("You are already holding " + scene.held->id + "; place or release it first.");
  if (input.empty())
    return Fail("pick_object needs an object, e.g. " +
                (scene.objects.empty() ? std::string("011_banana") : scene.objects.front().id) +
                ".");
  const std::string id = ResolveOne(scene, input);
  const scene::Object& object = *scene.Find(id);
  if (!object.graspable) return Fail(id + " cannot be grasped.");
  const std::vector<std::string> above = scene.ObjectsOn(id);
  if (!above.empty()) {
    return Fail("Cannot pick up " + id + ": " + scene::JoinList(above) +
                (above.size() == 1 ? " is" : " are") + " on it; move " +
                (above.size() == 1 ? "it" : "them") + " first.");
  }
  const ExecutionResult done = world.executor().Pick(scene, id);
  if (!done.ok()) return Fail("Cannot pick up " + id + ": " + done.reason + ".");
  return {"You have picked up " + id + ".", true, {}};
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
  Executor& executor = world.executor();
  options.accept = [&](const Eigen::Vector3d& position, double yaw) {
    for (const Eigen::Vector3d& f : failed) {
      if ((f - position).head<2>().norm() < kApart) return false;
    }
    return executor.CanPlace(scene, position, yaw);
  };
  const solver::PlacementSolver solver(options);
  std::string reason;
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
      return {"Cannot place " + id + ": " + why + ".", false, std::move(calls)};
    }
    const ExecutionResult done = executor.Place(scene, result.position(), result.pose.yaw);
    if (!done.ok()) {
      reason = done.reason;
      failed.push_back(result.position());
      continue;
    }
    std::vector<std::string> holds;
    for (const constraints::ConstraintCheck& c : result.verification.constraints)
      holds.push_back(c.description);
    const std::string what = holds.empty() ? "" : " " + scene::JoinList(holds);
    return {"You have " + verb + " " + id + what + " at " + Position(result.position()) + ".", true,
            std::move(calls)};
  }
  return {"Cannot place " + id + ": " + reason + ".", false, std::move(calls)};
}

ToolResult PlaceObject(World& world, std::string_view input) {
  scene::Scene& scene = world.scene();
  if (!scene.held) return Fail("You are not holding anything; pick up an object first.");
  if (input.empty())
    return Fail("place_object needs a location, e.g. \"to the left of the plate\".");
  ReasonerResult reasoned = world.reasoner().Reason(scene, scene.held->id, std::string(input));
  if (!reasoned.constraints)
    return {"Cannot place " + scene.held->id + ": " + reasoned.error, false,
            std::move(reasoned.calls)};
  return PlaceHeld(world, *reasoned.constraints, "placed", std::move(reasoned.calls));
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

}  // namespace

World::World(scene::Scene scene, Executor& executor, PlacementReasoner& reasoner,
             solver::PlacementSolver::Options solver_options)
    : scene_(std::move(scene)),
      executor_(executor),
      reasoner_(reasoner),
      solver_(std::move(solver_options)) {}

ToolBox::ToolBox()
    : specs_({{"get_object_list",
               "lists the objects on the table by id (and everyday name), and what you hold. "
               "Input: nothing."},
              {"get_object_pose",
               "the position (x, y, z in metres; left is +y, nearer the robot is -x), yaw and "
               "support of one object. Input: an object id or name."},
              {"pick_object",
               "picks up one object; your hand must be empty and nothing may stand on the object. "
               "Input: an object id or name."},
              {"place_object",
               "places the object you hold where the input says, as a person would say it, e.g. "
               "\"to the left of 029_plate\", \"in the bowl\", \"between the apple and the "
               "orange\". Input: the location."},
              {"release_object",
               "puts the object you hold down anywhere free on the table. Input: nothing."}}) {}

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
  try {
    if (name == "get_object_list") return GetObjectList(world);
    if (name == "get_object_pose") return GetObjectPose(world, input);
    if (name == "pick_object") return PickObject(world, input);
    if (name == "place_object") return PlaceObject(world, input);
    if (name == "release_object") return ReleaseObject(world);
  } catch (const scene::InputError& e) {
    // A reference that names nothing or several things, a bad phrase: the planner may retry.
    return Fail(e.message() + ".");
  }
  return Fail(UnknownToolObservation(name, names()));
}

}  // namespace placewise::agent
