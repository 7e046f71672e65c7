// What the commands share: perception, the robot, planning (and, through cli/support.h, error
// reporting and reading scenes).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/agent/prompts.h>
#include <placewise/arm/executor.h>
#include <placewise/arm/robot_model.h>
#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/scene.h>
#include "cli/commands.h"
#include "cli/support.h"

namespace placewise::cli {

// The scene as the chosen perception sees it (--perception sim: through the simulated detector),
// its warnings on stderr; `truth` itself with --perception none. In cli/perception.cc.
scene::Scene Perceive(scene::Scene truth, const PerceptionArgs& perception);
// The simulated detector --perception sim asks for; throws InputError for another mode.
perception::SimulatedDetectorOptions DetectorOptionsOf(const PerceptionArgs& perception);

// The tool centre's path along `motions`, seen from above (table frame x, y), for render.
std::vector<Eigen::Vector2d> TopDownToolPath(const arm::RobotModel& robot,
                                             const std::vector<arm::Motion>& motions);

// The robot at the scene's table. By default the mobile robot (the Panda on a mobile base and
// torso, or a URDF `urdf` with the mount joints x, y, yaw and a lift) standing at `base` (x, y,
// yaw of the base's centre on the floor; default: off the middle of the -x edge, facing the
// table), which must be beside the table, not over it. With `fixed_base`: the Panda (or a URDF
// without a mount) with its base at `base` on the table top (default: DefaultBasePose).
arm::RobotModel LoadRobot(const std::string& urdf, const scene::Scene& scene,
                          const std::vector<double>& base = {}, bool fixed_base = false);

// Commands in order on `scene` with one fresh planner of the command line's choices, as a
// session runs them (what `plan` runs, for the evaluation; callable from several threads): one
// outcome per command. In cli/plan.cc.
std::vector<agent::PlanOutcome> PlanCommands(const ModelChoice& choice, const ArmChoice& arm,
                                             const agent::Prompts& prompts,
                                             const std::vector<std::string>& commands,
                                             scene::Scene scene,
                                             const agent::AgentOptions& options);
// "offline", or the model spec `--llm` (or $PLACEWISE_LLM) names.
std::string PlannerName(const ModelChoice& choice);
// What places for a choice, as a transcript names it ("phrase grammar", "model ollama:llama3").
std::string PlacerName(const ModelChoice& choice);

}  // namespace placewise::cli
