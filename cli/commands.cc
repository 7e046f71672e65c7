#include "cli/commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include <placewise/arm/trajectory_io.h>
#include <placewise/constraints/constraint.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/language/command.h>
#include <placewise/language/text.h>
#include <placewise/language/lexicon.h>
#include <placewise/language/location.h>
#include <placewise/language/reference.h>
#include <placewise/render/render.h>
#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>
#include "cli/common.h"
#include "scene/json_util.h"

namespace placewise::cli {
namespace {

using nlohmann::ordered_json;

ordered_json ReferenceJson(const constraints::Constraint& c) {
  if (c.relation == constraints::Relation::kInRegion) return constraints::RegionName(c.region);
  if (c.relation == constraints::Relation::kAt) return ordered_json::array({c.point.x(), c.point.y()});
  if (c.reference.size() == 1 && c.relation != constraints::Relation::kBetween)
    return c.reference.front();
  return c.reference;
}

// The id to place: an object of the scene, the held object, a catalog class, or a name that
// names exactly one of those.
std::string ResolveObject(const scene::Scene& scene, const std::string& given) {
  if (scene.Find(given) || (scene.held && scene.held->id == given) ||
      scene::Catalog::Builtin().Find(given)) {
    return given;
  }
  if (scene.held && scene::Lowercase(scene.held->name) == scene::Lowercase(given))
    return scene.held->id;
  try {
    const language::ReferenceMatch match = language::ResolveReference(scene, given);
    if (match.ids.size() == 1) return match.ids.front();
  } catch (const language::ReferenceError& e) {
    if (e.kind() == language::ReferenceError::Kind::kAmbiguous) throw;
  }
  const std::vector<std::string> classes = language::Lexicon::Builtin().ClassesNamed(given);
  if (classes.size() == 1) return classes.front();
  std::vector<std::string> names = scene.ids();
  const auto catalog = scene::Catalog::Builtin().class_ids();
  names.insert(names.end(), catalog.begin(), catalog.end());
  throw scene::InputError("object", "unknown object '" + given +
                                        "': not in the scene and not a catalog class" +
                                        scene::DidYouMean(given, names));
}

render::Placement PlacementFor(const solver::PlacementResult& result,
                               const constraints::ConstraintSet& set) {
  render::Placement placement;
  placement.object = result.object;
  placement.position = result.position();
  placement.yaw = result.pose.yaw;
  placement.placed = result.placed();
  for (const constraints::Constraint& c : set.constraints) {
    placement.references.insert(placement.references.end(), c.reference.begin(), c.reference.end());
  }
  if (result.placed()) {
    std::vector<std::string> parts;
    for (const auto& check : result.verification.constraints) parts.push_back(check.description);
    placement.caption = result.object + " " +
                        (parts.empty() ? std::string("anywhere free") : scene::JoinList(parts));
  } else {
    placement.caption = "infeasible: " + result.message;
  }
  return placement;
}

ordered_json ChecksJson(const constraints::Verification& v) {
  ordered_json out = ordered_json::array();
  for (const constraints::ConstraintCheck& check : v.constraints) {
    ordered_json c;
    c["relation"] = constraints::RelationName(check.constraint.relation);
    c["reference"] = ReferenceJson(check.constraint);
    if (check.constraint.frame != constraints::Frame::kRobot)
      c["frame"] = constraints::FrameName(check.constraint.frame);
    c["holds"] = check.holds;
    c["margin"] = check.margin;
    if (check.gap) c["gap"] = *check.gap;
    if (check.constraint.negated) c["not"] = true;
    c["required"] = check.constraint.required;
    c["description"] = check.description;
    out.push_back(c);
  }
  return out;
}

void PrintPlacement(const solver::PlacementResult& r) {
  const constraints::Verification& v = r.verification;
  std::cout << r.object << " placed at (" << Fixed(r.pose.x) << ", " << Fixed(r.pose.y) << ", "
            << Fixed(v.z) << ") m, yaw " << Fixed(r.pose.yaw) << " rad\n";
  for (const constraints::ConstraintCheck& check : v.constraints) {
    std::cout << "  " << (check.holds ? "holds " : "FAILS ") << check.description << "  ("
              << (check.gap ? "gap " + Fixed(*check.gap) + " m, " : std::string()) << "margin "
              << Fixed(check.margin) << " m" << (check.constraint.required ? "" : ", preferred")
              << ")\n";
  }
  std::cout << "  on " << v.support << ", clearance ";
  if (std::isfinite(v.clearance)) {
    std::cout << Fixed(v.clearance) << " m to " << v.nearest;
  } else {
    std::cout << "unlimited (nothing else at its height)";
  }
  std::cout << ", table edge " << Fixed(v.table_margin) << " m; solved in " << Fixed(r.solve_ms, 2)
            << " ms\n";
}

}  // namespace

int RunPlace(const PlaceArgs& args) {
  return Guard(args.json, [&]() -> int {
    if (args.where.has_value() == !args.constraints.empty()) {
      return Fail(args.json, kUsage, "usage",
                  "give exactly one of --where TEXT or --constraints FILE");
    }
    const scene::Scene scene = Perceive(ReadScene(args.scene, args.models), args.perception);
    const std::string object = ResolveObject(scene, args.object);
    constraints::ConstraintSet set;
    if (args.where) {
      set = language::ParsePlacementPhrase(*args.where, scene, object);
    } else {
      const std::string text = scene::ReadTextFile(args.constraints, "constraints");
      set = constraints::ParseConstraintSet(text, &scene);
      if (set.object != object) {
        throw scene::InputError("object", "the constraint file places '" + set.object +
                                              "' but --object is '" + object + "'");
      }
    }
    if (args.yaw) set.yaw = *args.yaw;
    const solver::PlacementSolver solver;
    const auto start = std::chrono::steady_clock::now();
    const constraints::PlacementProblem problem(scene, set);
    solver::PlacementResult result = solver.Solve(scene, set);
    result.solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    if (!args.render.empty()) {
      render::RenderOptions options;
      options.title =
          !args.where ? "placewise place " + object : "place " + object + " " + *args.where;
      render::WritePng(render::RenderScene(scene, PlacementFor(result, set), options), args.render);
    }
    if (!result.placed()) {
      ordered_json details;
      details["object"] = result.object;
      details["blocking"] = result.blocking;
      details["constraints"] = ChecksJson(result.verification);
      // A request that fails before any pose is tried (too big for the container) has no attempt.
      if (result.stats.seeds > 0) {
        details["closest"] = {{"position", {result.pose.x, result.pose.y, result.verification.z}},
                              {"yaw", result.pose.yaw}};
      }
      details["solve_ms"] = result.solve_ms;
      return Fail(args.json, kInfeasible, "infeasible", result.message, "", details);
    }
    if (!args.out_scene.empty())
      WriteSceneFor(solver::ApplyPlacement(scene, problem, result), args.out_scene, "out-scene");
    if (args.json) {
      const constraints::Verification& v = result.verification;
      ordered_json out;
      out["object"] = result.object;
      out["status"] = solver::PlacementStatusName(result.status);
      out["position"] = {result.pose.x, result.pose.y, v.z};
      out["yaw"] = result.pose.yaw;
      out["constraints"] = ChecksJson(v);
      out["clearance"] = Number(v.clearance);
      out["nearest"] = v.nearest.empty() ? ordered_json(nullptr) : ordered_json(v.nearest);
      out["support"] = v.support;
      out["table_margin"] = v.table_margin;
      out["objective"] = v.objective;
      out["solve_ms"] = result.solve_ms;
      std::cout << JsonText(out) << "\n";
    } else {
      PrintPlacement(result);
      if (!args.render.empty()) std::cout << "  picture: " << args.render << "\n";
      if (!args.out_scene.empty()) std::cout << "  scene: " << args.out_scene << "\n";
    }
    return kDone;
  });
}

int RunRender(const RenderArgs& args) {
  return Guard(false, [&]() -> int {
    const scene::Scene scene = ReadScene(args.scene, args.models);
    std::optional<render::Placement> placement;
    if (!args.result.empty()) {
      const nlohmann::json result =
          scene::ParseJsonDocument(scene::ReadTextFile(args.result, "result"), "result");
      render::Placement p;
      if (result.contains("error")) {
        p.placed = false;
        p.caption = "infeasible: " + result.at("error").value("message", std::string());
      }
      if (!result.contains("object") || !result.at("object").is_string()) {
        throw scene::InputError("result.object", "expected the output of `placewise place --json`");
      }
      p.object = result.at("object").get<std::string>();
      const nlohmann::json& pose =
          !p.placed && result.contains("closest") ? result.at("closest") : result;
      if (pose.contains("position")) {
        p.position = scene::ReadVector<3>(pose.at("position"), "result.position", "[x, y, z]");
        p.yaw = pose.contains("yaw") ? scene::ReadNumber(pose.at("yaw"), "result.yaw") : 0.0;
      } else if (const scene::Object* current = scene.Find(p.object)) {
        p.position = current->position;
        p.yaw = current->yaw;
      }
      std::vector<std::string> descriptions;
      for (const nlohmann::json& c : result.value("constraints", nlohmann::json::array())) {
        const nlohmann::json reference = c.value("reference", nlohmann::json());
        if (reference.is_string() && scene.Find(reference.get<std::string>())) {
          p.references.push_back(reference.get<std::string>());
        } else if (reference.is_array()) {
          for (const auto& id : reference) {
            if (id.is_string()) p.references.push_back(id.get<std::string>());
          }
        }
        if (c.contains("description") && c.at("description").is_string()) {
          descriptions.push_back(c.at("description").get<std::string>());
        }
      }
      if (p.placed) p.caption = p.object + " " + scene::JoinList(descriptions);
      placement = p;
    }
    render::RenderOptions options;
    options.title = args.title;
    if (!args.trajectory.empty()) {
      const std::string text = scene::ReadTextFile(args.trajectory, "trajectory");
      // A trajectory with a mount was the mobile robot's; one without, a fixed arm's.
      const bool mobile = text.find("\"mount_joint_names\"") != std::string::npos;
      const arm::RobotModel robot = LoadRobot(args.robot, scene, args.base, !mobile);
      const std::vector<arm::Motion> motions =
          arm::ParseTrajectoryJson(text, robot, args.trajectory);
      options.tool_path = TopDownToolPath(robot, motions);
    }
    render::WritePng(render::RenderScene(scene, placement, options), args.output);
    std::cout << "wrote " << args.output << "\n";
    return kDone;
  });
}

int RunParse(const ParseArgs& args) {
  return Guard(args.json, [&]() -> int {
    if (const std::string problem = language::CommandTextProblem(args.command); !problem.empty())
      throw scene::InputError("command", problem);
    const scene::Scene scene = ReadScene(args.scene, args.models);
    const language::CommandParse parse = language::ParseCommand(args.command, scene);
    auto constraints_json = [](const std::vector<constraints::Constraint>& list) {
      ordered_json out = ordered_json::array();
      for (const constraints::Constraint& c : list)
        out.push_back(ordered_json::parse(constraints::WriteConstraint(c)));
      return out;
    };
    if (args.json) {
      ordered_json out;
      out["command"] = args.command;
      out["frames"] = ordered_json::array();
      for (const language::Frame& f : parse.frames) {
        ordered_json frame;
        frame["action"] = language::ActionName(f.action);
        frame["objects"] = f.objects;
        frame["destination"] = constraints_json(f.destination);
        frame["to_user"] = f.to_user;
        if (!f.task.empty()) frame["task"] = f.task;
        if (!f.side.empty()) frame["side"] = f.side;
        if (!f.container.empty()) frame["container"] = f.container;
        frame["keep_others"] = f.keep_others;
        frame["goals"] = ordered_json::array();
        for (const language::GoalItem& g : f.goals) {
          frame["goals"].push_back({{"object", g.object},
                                    {"constraints", constraints_json(g.constraints)},
                                    {"transient", g.transient}});
        }
        out["frames"].push_back(frame);
      }
      out["notes"] = parse.notes;
      out["keep"] = parse.keep;
      if (parse.question) {
        out["question"] = parse.question->text;
        out["candidates"] = parse.question->candidates;
      }
      if (parse.refusal != language::Refusal::kNone) {
        out["refusal"] = {{"reason", language::RefusalCode(parse.refusal)},
                          {"message", parse.reason}};
      }
      std::cout << JsonText(out) << "\n";
      return parse.question ? kNeedsClarification
                            : (parse.refusal != language::Refusal::kNone ? kInfeasible : kDone);
    }
    for (const std::string& note : parse.notes) std::cout << "note: " << note << "\n";
    if (!parse.keep.empty()) std::cout << "keep: " << scene::JoinList(parse.keep) << " (never moved)\n";
    if (parse.question) {
      std::cout << "question: " << parse.question->text << "\n";
      return kNeedsClarification;
    }
    if (parse.refusal != language::Refusal::kNone) {
      std::cout << "refusal (" << language::RefusalCode(parse.refusal) << "): " << parse.reason
                << "\n";
      return kInfeasible;
    }
    for (const language::Frame& f : parse.frames) {
      std::cout << language::ActionName(f.action);
      if (!f.objects.empty()) std::cout << " " << scene::JoinList(f.objects);
      if (f.to_user) std::cout << " to the user";
      if (!f.task.empty()) std::cout << " (task: " << f.task << (f.side.empty() ? "" : ", " + f.side) << ")";
      for (const constraints::Constraint& c : f.destination) std::cout << "; " << constraints::Describe(c);
      if (f.keep_others) std::cout << " (nothing else moves)";
      std::cout << "\n";
      for (const language::GoalItem& g : f.goals) {
        std::vector<std::string> parts;
        for (const constraints::Constraint& c : g.constraints) parts.push_back(constraints::Describe(c));
        std::cout << "  goal: " << g.object << " " << scene::JoinList(parts)
                  << (g.transient ? " (on the way)" : "") << "\n";
      }
    }
    return kDone;
  });
}

int RunCatalog(const CatalogArgs& args) {
  return Guard(args.json, [&]() -> int {
    const scene::Catalog& catalog = scene::Catalog::Builtin();
    if (args.json) {
      ordered_json out = ordered_json::array();
      for (const scene::CatalogEntry& e : catalog.entries()) {
        ordered_json c;
        c["class"] = e.class_id;
        c["name"] = e.name;
        c["synonyms"] = language::Lexicon::Builtin().SynonymsOf(e.class_id);
        c["categories"] = e.categories;
        c["tags"] = e.tags;
        c["color"] = e.color;
        c["primitive"] = scene::ShapeKindName(e.shape.kind);
        c["size"] = {e.shape.size.x(), e.shape.size.y(), e.shape.size.z()};
        c["support"] = e.is_support();
        c["container"] = e.container.has_value();
        c["graspable"] = e.graspable;
        ordered_json sets = ordered_json::array();
        for (const auto& [set, frame] : e.model_frames) sets.push_back(set);
        c["model_sets"] = sets;
        out.push_back(c);
      }
      std::cout << JsonText(out) << "\n";
      return kDone;
    }
    std::printf("%-22s %-18s %-22s %-7s %-9s %s\n", "class", "name", "categories", "colour",
                "size (cm)", "flags");
    for (const scene::CatalogEntry& e : catalog.entries()) {
      const std::string categories = e.categories.empty() ? "-" : scene::JoinList(e.categories);
      std::string flags = e.is_support() ? "support" : "";
      if (e.container) flags += std::string(flags.empty() ? "" : ", ") + "container";
      char size[32];
      std::snprintf(size, sizeof size, "%.0fx%.0fx%.0f", 100 * e.shape.size.x(),
                    100 * e.shape.size.y(), 100 * e.shape.size.z());
      std::printf("%-22s %-18s %-22s %-7s %-9s %s\n", e.class_id.c_str(), e.name.c_str(),
                  categories.c_str(), e.color.c_str(), size, flags.c_str());
    }
    return kDone;
  });
}

int RunSceneCheck(const SceneCheckArgs& args) {
  return Guard(args.json, [&]() -> int {
    const scene::Scene scene = ReadScene(args.scene, args.models);
    // An imported scene's imperfections (overlaps kept from real detections) are warnings.
    const std::vector<std::string> warnings = scene::ValidateScene(scene);
    for (const std::string& w : warnings) std::cerr << "placewise: warning: " << w << "\n";
    ordered_json resting = ordered_json::array();
    std::vector<std::string> stacked;
    for (const scene::Object& object : scene.objects) {
      const scene::Resting r = scene.RestingOn(object);
      if (r.kind == scene::Resting::Kind::kTable) continue;
      const std::string how = r.kind == scene::Resting::Kind::kInside ? "inside" : "on";
      resting.push_back({{"object", object.id},
                         {"relation", how == "on" ? "on_top_of" : "inside"},
                         {"reference", r.id}});
      stacked.push_back(object.id + " " + how + " " + r.id);
    }
    if (args.json) {
      ordered_json out;
      out["ok"] = true;
      out["scene"] = args.scene;
      out["table"] = {scene.table.size.x(), scene.table.size.y()};
      out["objects"] = scene.ids();
      out["resting"] = resting;
      out["held"] = scene.held ? ordered_json(scene.held->id) : ordered_json(nullptr);
      out["warnings"] = warnings;
      if (scene.imported_from) out["imported_from"] = *scene.imported_from;
      std::cout << JsonText(out) << "\n";
    } else {
      std::cout << args.scene << ": ok — " << scene.objects.size() << " object"
                << (scene.objects.size() == 1 ? "" : "s") << " on a "
                << Fixed(scene.table.size.x(), 2) << " x " << Fixed(scene.table.size.y(), 2)
                << " m table";
      if (!stacked.empty()) std::cout << "; " << scene::JoinList(stacked);
      if (scene.held) std::cout << "; holding " << scene.held->id;
      std::cout << "\n";
    }
    return kDone;
  });
}

}  // namespace placewise::cli
