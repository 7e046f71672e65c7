// `placewise plan` and `placewise session`: the ReAct agent on a scene, offline or with a model.
#include <readline/history.h>
#include <readline/readline.h>
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/agent/deadline.h>
#include <placewise/agent/language_model.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/prompts.h>
#include <placewise/agent/session.h>
#include <placewise/agent/transcript.h>
#include <placewise/language/text.h>
#include <placewise/arm/stands.h>
#include <placewise/arm/trajectory_io.h>
#include <placewise/execution/executor.h>
#include <placewise/render/render.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include "cli/commands.h"
#include "cli/common.h"

namespace placewise::cli {
namespace {

using nlohmann::ordered_json;

// The planner and the placing reasoner a ModelChoice asks for, and the models behind them.
struct Planner {
  std::unique_ptr<agent::LanguageModel> planner_model;
  std::unique_ptr<agent::LanguageModel> placer_model;  // null when the planner's is shared
  std::unique_ptr<agent::PlacementReasoner> reasoner;
  // The arm (default) or immediate moves; `executor` is the one in use.
  arm::MotionExecutor* motion = nullptr;  // the arm, when `executor` is one: for its trajectory
  std::unique_ptr<execution::Executor> executor;
  std::string planner_name;
  std::string placer_name;

  // A fresh policy for each command (the offline policy keeps per-command state).
  agent::Session::PolicyFactory Policies(const agent::Prompts& prompts) const {
    agent::LanguageModel* model = planner_model.get();
    const std::string prompt = prompts.planner;
    return [model, prompt]() -> std::unique_ptr<agent::ReActPolicy> {
      if (model) return std::make_unique<agent::ModelPolicy>(*model, prompt);
      return std::make_unique<agent::OfflinePolicy>();
    };
  }
};

std::string SpecOrDefault(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("PLACEWISE_LLM"); env && *env) return env;
  return "offline";
}

agent::ModelOptions OptionsOf(const ModelChoice& choice) {
  agent::ModelOptions options;
  options.base_url = choice.llm_url;
  // --llm-timeout bounds the whole call: a server that does not answer in time has failed.
  options.timeout_s = choice.timeout_s;
  options.call_timeout_s = choice.timeout_s;
  int modes = 0;
  if (!choice.record.empty()) {
    options.recording = agent::ModelOptions::Recording::kRecord;
    options.recording_path = choice.record;
    ++modes;
  }
  if (!choice.replay.empty()) {
    options.recording = agent::ModelOptions::Recording::kReplay;
    options.recording_path = choice.replay;
    ++modes;
  }
  if (!choice.record_missing.empty()) {
    options.recording = agent::ModelOptions::Recording::kRecordMissing;
    options.recording_path = choice.record_missing;
    ++modes;
  }
  if (modes > 1) {
    throw scene::InputError("record", "--record, --replay and --record-missing exclude each other");
  }
  return options;
}

std::unique_ptr<agent::LanguageModel> MakeModel(const std::string& spec,
                                                const agent::ModelOptions& options,
                                                const char* flag) {
  try {
    return agent::MakeLanguageModel(spec, options);
  } catch (const std::invalid_argument& e) {
    throw scene::InputError(flag, e.what());
  }
}

// With an arm, the scene gains the robot base as a keepout (an object standing there is bad
// input, named).
std::unique_ptr<Planner> MakePlanner(const ModelChoice& choice, const ArmChoice& arm_choice,
                                     scene::Scene& scene, const agent::Prompts& prompts) {
  auto planner = std::make_unique<Planner>();
  if (arm_choice.arm == "none") {
    if (!arm_choice.robot.empty()) {
      throw scene::InputError("robot", "--robot needs --arm panda (a robot to plan for)");
    }
    planner->executor = std::make_unique<execution::ImmediateExecutor>();
  } else {
    if (!(arm_choice.planning_time_s > 0.0)) {
      throw scene::InputError("planning-time", "must be a positive number of seconds");
    }
    arm::ExecutorOptions options;
    options.planner.planner = arm_choice.planner;
    options.planner.time_limit_s = arm_choice.planning_time_s;
    options.planner.seed = arm_choice.seed;
    options.fault_seed = arm_choice.seed;
    options.grasp_slip_probability = arm_choice.grasp_slip;
    auto motion = std::make_unique<arm::MotionExecutor>(
        LoadRobot(arm_choice.robot, scene, arm_choice.base, arm_choice.fixed_base), options);
    planner->motion = motion.get();
    planner->executor = std::move(motion);
    // An arm mounted on the table top takes the table there; the mobile robot stands beside it.
    if (planner->motion->robot().mount_joints().empty()) {
      try {
        scene::AddKeepout(scene, {"robot base", planner->motion->robot().BaseFootprint()});
      } catch (const scene::InputError& e) {
        throw scene::InputError(e.field(), e.message() +
                                               ", mount the arm elsewhere (--base X,Y,YAW)"
                                               ", use the mobile robot (no --fixed-base)"
                                               " or plan without it (--arm none)");
      }
    }
  }
  const std::string spec = SpecOrDefault(choice.llm);
  const std::string placer_spec = choice.placer_llm.empty() ? spec : choice.placer_llm;
  agent::ModelOptions options = OptionsOf(choice);
  if (spec == "offline" && placer_spec == "offline" &&
      options.recording != agent::ModelOptions::Recording::kOff) {
    std::cerr << "placewise: note: no model is used offline; nothing is recorded or replayed\n";
  }
  planner->planner_model = MakeModel(spec, options, "llm");
  agent::LanguageModel* placer = nullptr;
  if (placer_spec == spec) {
    placer = planner->planner_model.get();
  } else {
    planner->placer_model = MakeModel(placer_spec, options, "placer-llm");
    placer = planner->placer_model.get();
  }
  if (placer) {
    planner->reasoner =
        std::make_unique<agent::ModelReasoner>(*placer, prompts.placer, prompts.schema);
  } else {
    planner->reasoner = std::make_unique<agent::PhraseReasoner>();
  }
  planner->planner_name = planner->planner_model ? planner->planner_model->name() : "offline";
  planner->placer_name = planner->reasoner->name();
  return planner;
}

// The transcript of a planner: the agent's writer, told which models plan and place.
class Transcript {
 public:
  explicit Transcript(const std::string& path) : writer_(path) {}
  void Start(const std::string& command, const Planner& planner) {
    writer_.Start(command, planner.planner_name, planner.placer_name);
  }
  void Step(const agent::Step& step) { writer_.Step(step); }
  void End(const agent::PlanOutcome& outcome) { writer_.End(outcome); }

 private:
  agent::TranscriptWriter writer_;
};

// One step as the paper's plan box shows it.
void PrintStep(std::ostream& out, const agent::Step& step) {
  if (!step.thought.empty()) out << "Thought: " << step.thought << "\n";
  if (!step.action.empty()) {
    out << "Action: " << step.action << "\n";
    out << "Action Input: " << step.action_input << "\n";
  }
  if (!step.observation.empty()) out << "Observation: " << step.observation << "\n";
  if (step.model_ms > 0.0) {
    out << "  (model " << Fixed(step.model_ms, 0) << " ms, " << step.prompt_tokens << " + "
        << step.completion_tokens << " tokens)\n";
  }
  for (const agent::ModelCall& call : step.tool_calls) {
    out << "  (" << call.purpose << ": model " << Fixed(call.latency_ms, 0) << " ms, "
        << call.prompt_tokens << " + " << call.completion_tokens << " tokens)\n";
  }
  out.flush();
}

int ExitCodeOf(const agent::PlanOutcome& outcome) {
  switch (outcome.status) {
    case agent::PlanOutcome::Status::kDone:
      return kDone;
    case agent::PlanOutcome::Status::kModelFailed:
    case agent::PlanOutcome::Status::kDeadline:
      return kModelServer;
    case agent::PlanOutcome::Status::kInterrupted:
      return 128 + (StopSignal() != 0 ? StopSignal() : SIGINT);
    case agent::PlanOutcome::Status::kNeedsClarification:
      return kNeedsClarification;
    default:
      return kInfeasible;
  }
}

void Render(const scene::Scene& scene, const std::string& title, const std::string& path,
            std::vector<Eigen::Vector2d> tool_path = {}) {
  render::RenderOptions options;
  options.title = title;
  options.tool_path = std::move(tool_path);
  render::WritePng(render::RenderScene(scene, std::nullopt, options), path);
}

// What the robot did, for --json: its name, where its base stands at the end, how often and how
// far it drove.
ordered_json RobotJson(const arm::MotionExecutor& motion) {
  ordered_json robot;
  robot["name"] = motion.robot().name();
  robot["mobile"] = motion.mobile();
  if (motion.mobile()) {
    const arm::Stand stand = motion.stand();
    robot["stand"] = {{"x", stand.x},
                      {"y", stand.y},
                      {"yaw", std::remainder(stand.yaw, 2.0 * std::numbers::pi)},
                      {"torso", stand.torso}};
  }
  robot["base_moves"] = motion.base_moves();
  robot["driven"] = motion.driven();
  robot["regrasps"] = motion.regrasps();
  robot["motions"] = motion.trajectory().size();
  return robot;
}

void WriteTrajectory(const ArmChoice& choice, const arm::MotionExecutor* motion) {
  if (choice.trajectory.empty()) return;
  if (!motion) throw scene::InputError("trajectory", "--trajectory needs --arm panda");
  std::ofstream out(choice.trajectory);
  if (!out) throw scene::InputError("trajectory", "cannot write '" + choice.trajectory + "'");
  out << arm::TrajectoryJson(motion->robot(), motion->trajectory()) << "\n";
}

// Runs one command of a session (its options print the steps live).
agent::PlanOutcome RunCommand(const std::string& command, agent::Session& session,
                              const Planner& planner, Transcript& transcript) {
  transcript.Start(command, planner);
  agent::PlanOutcome outcome = session.Run(command);
  transcript.End(outcome);
  return outcome;
}

// The agent's options for a command line: the budget, live steps into the transcript.
agent::AgentOptions LiveOptions(int max_steps, double deadline_s, Transcript& transcript,
                                std::ostream* live) {
  agent::AgentOptions options;
  options.max_steps = max_steps;
  options.deadline_s = deadline_s;
  options.on_step = [&transcript, live](const agent::Step& step) {
    transcript.Step(step);
    if (live) PrintStep(*live, step);
  };
  return options;
}

void PrintScene(std::ostream& out, const scene::Scene& scene) {
  for (const scene::Object& o : scene.objects) {
    out << "  " << o.id << "  (" << Fixed(o.position.x()) << ", " << Fixed(o.position.y()) << ", "
        << Fixed(o.position.z()) << ")  yaw " << Fixed(o.yaw, 2) << "\n";
  }
  out << (scene.held ? "  holding " + scene.held->id : std::string("  holding nothing")) << "\n";
}

}  // namespace

std::vector<agent::PlanOutcome> PlanCommands(const ModelChoice& choice, const ArmChoice& arm,
                                             const agent::Prompts& prompts,
                                             const std::vector<std::string>& commands,
                                             scene::Scene scene,
                                             const agent::AgentOptions& options) {
  std::unique_ptr<Planner> planner = MakePlanner(choice, arm, scene, prompts);
  agent::World world(scene, *planner->executor, *planner->reasoner);
  agent::Session session(world, planner->Policies(prompts), options);
  std::vector<agent::PlanOutcome> outcomes;
  for (const std::string& command : commands) {
    outcomes.push_back(session.Run(command));
    const agent::PlanOutcome::Status status = outcomes.back().status;
    if (status == agent::PlanOutcome::Status::kModelFailed ||
        status == agent::PlanOutcome::Status::kDeadline ||
        status == agent::PlanOutcome::Status::kInterrupted)
      break;
  }
  return outcomes;
}

std::string PlannerName(const ModelChoice& choice) { return SpecOrDefault(choice.llm); }

std::string PlacerName(const ModelChoice& choice) {
  const std::string spec = choice.placer_llm.empty() ? SpecOrDefault(choice.llm) : choice.placer_llm;
  return spec == "offline" ? "phrase grammar" : "model " + spec;
}

int RunPlan(const PlanArgs& args) {
  return Guard(args.json, [&]() -> int {
    if (args.command.find_first_not_of(" \t\n") == std::string::npos) {
      throw scene::InputError(
          "command", "the command is empty; say what to do, e.g. \"make a bowl of fruits\"");
    }
    if (const std::string problem = language::CommandTextProblem(args.command); !problem.empty())
      throw scene::InputError("command", problem);
    if (args.max_steps < 0) throw scene::InputError("max-steps", "must be at least 1 (0: the default)");
    scene::Scene scene = Perceive(ReadScene(args.scene, args.models), args.perception);
    const agent::Prompts prompts = agent::LoadPrompts(args.choice.prompt_dir);
    std::unique_ptr<Planner> planner = MakePlanner(args.choice, args.arm, scene, prompts);
    Transcript transcript(args.transcript);
    if (!args.render.empty()) Render(scene, "before: " + args.command, args.render + "_before.png");

    if (!args.json) std::cout << "> " << args.command << "\n";
    agent::World world(scene, *planner->executor, *planner->reasoner);
    agent::Session session(
        world, planner->Policies(prompts),
        LiveOptions(args.max_steps, args.choice.deadline_s, transcript,
                    args.json ? nullptr : &std::cout));
    const agent::PlanOutcome outcome = RunCommand(args.command, session, *planner, transcript);
    if (!args.out_scene.empty()) WriteSceneFor(outcome.scene, args.out_scene, "out-scene");
    if (!args.render.empty()) {
      Render(outcome.scene, "after: " + args.command, args.render + "_after.png",
             planner->motion
                 ? TopDownToolPath(planner->motion->robot(), planner->motion->trajectory())
                 : std::vector<Eigen::Vector2d>{});
    }
    WriteTrajectory(args.arm, planner->motion);

    if (args.json) {
      ordered_json out;
      out["command"] = outcome.command;
      out["final_answer"] = outcome.final_answer;
      out["refused"] = outcome.refused();
      out["status"] = agent::PlanStatusName(outcome.status);
      if (!outcome.reason.empty()) out["reason"] = outcome.reason;
      if (!outcome.claimed.empty()) out["claimed"] = outcome.claimed;
      if (outcome.status == agent::PlanOutcome::Status::kNeedsClarification) {
        out["question"] = outcome.question;
        out["candidates"] = outcome.candidates;
      }
      out["planner"] = planner->planner_name;
      out["placer"] = planner->placer_name;
      out["steps"] = ordered_json::array();
      for (const agent::Step& step : outcome.steps) out["steps"].push_back(ordered_json::parse(agent::StepJson(step, false)));
      out["scene"] = ordered_json::parse(scene::WriteScene(outcome.scene));
      if (planner->motion) out["robot"] = RobotJson(*planner->motion);
      if (!outcome.error.empty()) {
        out["error"] = {{"code", "model_failed"}, {"message", outcome.error}};
      }
      std::cout << JsonText(out) << "\n";
    } else {
      if (outcome.status == agent::PlanOutcome::Status::kNeedsClarification) {
        std::cout << "Question: " << outcome.question << "\n";
      } else {
        std::cout << "Final Answer: " << outcome.final_answer << "\n";
      }
      if (!args.render.empty()) {
        std::cout << "Wrote " << args.render << "_before.png and " << args.render << "_after.png\n";
      }
      if (planner->motion && planner->motion->base_moves() > 0) {
        std::cout << "The base drove " << planner->motion->base_moves() << " time"
                  << (planner->motion->base_moves() == 1 ? "" : "s") << ", "
                  << Fixed(planner->motion->driven(), 2) << " m along the table.\n";
      }
    }
    if (outcome.status == agent::PlanOutcome::Status::kModelFailed) {
      std::cerr << "placewise: model server failed: " << outcome.error << "\n";
    } else if (outcome.status == agent::PlanOutcome::Status::kDeadline) {
      std::cerr << "placewise: the deadline of " << args.choice.deadline_s
                << " s (--deadline) ran out\n";
    } else if (outcome.status == agent::PlanOutcome::Status::kInterrupted) {
      std::cerr << "placewise: interrupted; the steps so far are above and in the transcript\n";
    } else if (outcome.status == agent::PlanOutcome::Status::kNotDone) {
      std::cerr << "placewise: not done: " << outcome.final_answer << "\n";
    }
    return ExitCodeOf(outcome);
  });
}

namespace {

constexpr const char* kSessionHelp =
    "Say a command (\"put the banana on the plate\"), or\n"
    "  :scene         list the objects and what is held\n"
    "  :render FILE   draw the scene (PNG)\n"
    "  :undo          go back to the scene before the last command\n"
    "  :save FILE     write the scene (JSON, version 1)\n"
    "  :help          this text\n"
    "  :quit          leave (also Ctrl-D)\n";

// A line of input: readline with history on a terminal, plain lines otherwise.
std::optional<std::string> ReadLine(bool interactive) {
  if (interactive) {
    char* raw = readline("placewise> ");
    if (!raw) return std::nullopt;
    std::string line(raw);
    std::free(raw);
    if (line.find_first_not_of(" \t") != std::string::npos) add_history(line.c_str());
    return line;
  }
  std::string line;
  if (!std::getline(std::cin, line)) return std::nullopt;
  return line;
}

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

}  // namespace

int RunSession(const SessionArgs& args) {
  return Guard(false, [&]() -> int {
    scene::Scene scene = ReadScene(args.scene, args.models);
    const agent::Prompts prompts = agent::LoadPrompts(args.choice.prompt_dir);
    std::unique_ptr<Planner> planner = MakePlanner(args.choice, args.arm, scene, prompts);
    Transcript transcript(args.transcript);
    agent::World world(scene, *planner->executor, *planner->reasoner);
    agent::Session session(world, planner->Policies(prompts),
                           LiveOptions(args.max_steps, args.choice.deadline_s, transcript, &std::cout));
    std::vector<scene::Scene> history;  // scenes before each command, for :undo
    const bool interactive = isatty(STDIN_FILENO) != 0;
    std::cout << "placewise session on " << args.scene << " (planner " << planner->planner_name
              << ", placer " << planner->placer_name << "). :help lists the commands.\n";
    while (!agent::StopRequested()) {
      const std::optional<std::string> raw = ReadLine(interactive);
      if (!raw) break;
      const std::string line = Trim(*raw);
      if (line.empty()) continue;
      if (!interactive) std::cout << "placewise> " << scene::Printable(line, 2000) << "\n";
      // A line that is not UTF-8 or is too long is not a command; the session goes on.
      if (const std::string problem = language::CommandTextProblem(line); !problem.empty()) {
        std::cout << "error: " << problem << "; nothing was done\n";
        continue;
      }
      if (line[0] != ':') {
        history.push_back(world.scene());
        try {
          const agent::PlanOutcome outcome =
              RunCommand(line, session, *planner, transcript);
          if (outcome.status == agent::PlanOutcome::Status::kNeedsClarification) {
            // The next line answers it.
            std::cout << "Question: " << outcome.question << "\n";
          } else {
            std::cout << "Final Answer: " << outcome.final_answer << "\n";
          }
        } catch (const std::exception& e) {
          // The scene and the transcript so far survive a failure of one command.
          world.scene() = history.back();
          history.pop_back();
          std::cout << "error: " << e.what() << "\n";
        }
        continue;
      }
      std::istringstream words(line.substr(1));
      std::string verb, argument;
      words >> verb;
      std::getline(words >> std::ws, argument);
      try {
        if (verb == "quit" || verb == "q" || verb == "exit") break;
        if (verb == "help" || verb == "h") {
          std::cout << kSessionHelp;
        } else if (verb == "scene") {
          PrintScene(std::cout, world.scene());
        } else if (verb == "undo") {
          if (history.empty()) {
            std::cout << "nothing to undo\n";
          } else {
            world.scene() = history.back();
            history.pop_back();
            std::cout << "back to the scene before the last command\n";
          }
        } else if (verb == "render" || verb == "save") {
          if (argument.empty()) throw scene::InputError(verb, ":" + verb + " needs a file name");
          if (verb == "render") {
            Render(world.scene(), "", argument);
          } else {
            scene::WriteSceneFile(world.scene(), argument);
          }
          std::cout << "wrote " << argument << "\n";
        } else {
          std::cout << "unknown command ':" << verb << "'; " << kSessionHelp;
        }
      } catch (const std::exception& e) {
        std::cout << "error: " << e.what() << "\n";
      }
    }
    WriteTrajectory(args.arm, planner->motion);
    return kDone;
  });
}

}  // namespace placewise::cli
