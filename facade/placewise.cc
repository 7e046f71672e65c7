#include <placewise/placewise.h>

#include <exception>
#include <memory>
#include <stdexcept>
#include <utility>

#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/prompts.h>
#include <placewise/agent/session.h>
#include <placewise/arm/executor.h>
#include <placewise/arm/robot_model.h>
#include <placewise/arm/stands.h>
#include <placewise/eval/scenario.h>
#include <placewise/execution/executor.h>
#include <placewise/language/location.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise {
namespace {

// Runs `body`; bad input becomes kInvalidInput with its field and message on `result`.
template <typename Result, typename Body>
Result Guarded(Body body) {
  try {
    return body();
  } catch (const scene::InputError& e) {
    Result r;
    r.status = Status::kInvalidInput;
    r.field = e.field();
    r.message = e.what();
    return r;
  } catch (const std::invalid_argument& e) {
    Result r;
    r.status = Status::kInvalidInput;
    r.message = e.what();
    return r;
  }
}

Status StatusOf(agent::PlanOutcome::Status status) {
  switch (status) {
    case agent::PlanOutcome::Status::kDone:
      return Status::kOk;
    case agent::PlanOutcome::Status::kRefused:
      return Status::kRefused;
    case agent::PlanOutcome::Status::kStepLimit:
      return Status::kStepLimit;
    case agent::PlanOutcome::Status::kModelFailed:
      return Status::kModelFailed;
    case agent::PlanOutcome::Status::kNeedsClarification:
      return Status::kNeedsClarification;
    case agent::PlanOutcome::Status::kNotDone:
      return Status::kNotDone;
    case agent::PlanOutcome::Status::kDeadline:
      return Status::kDeadline;
    case agent::PlanOutcome::Status::kInterrupted:
      return Status::kInterrupted;
  }
  return Status::kRefused;
}

// The models, reasoner and executor a PlanOptions asks for; the scene gains the robot base as
// a keepout when an arm plans.
struct Planner {
  std::unique_ptr<agent::LanguageModel> planner_model;
  std::unique_ptr<agent::LanguageModel> placer_model;
  std::unique_ptr<agent::PlacementReasoner> reasoner;
  arm::MotionExecutor* motion = nullptr;  // the arm, when `executor` is one: for its trajectory
  std::unique_ptr<execution::Executor> executor;
  agent::Prompts prompts;

  Planner(const PlanOptions& options, scene::Scene& scene) : prompts(agent::LoadPrompts("")) {
    if (options.max_steps < 0) throw scene::InputError("max_steps", "must be at least 0");
    if (options.arm == "none") {
      executor = std::make_unique<execution::ImmediateExecutor>();
    } else if (options.arm == "panda") {
      // The mobile robot beside the table, starting off the middle of its -x edge.
      arm::RobotModel robot = arm::RobotModel::MobilePanda();
      const arm::StandOptions stands;
      robot.set_mount(arm::DefaultStand(scene.table.size, stands).Mount(), arm::FloorPose(stands));
      auto mover = std::make_unique<arm::MotionExecutor>(std::move(robot), arm::ExecutorOptions{});
      motion = mover.get();
      executor = std::move(mover);
    } else if (options.arm == "fixed") {
      arm::RobotModel robot = arm::RobotModel::Panda();
      robot.set_base_pose(arm::RobotModel::DefaultBasePose(scene.table.size.x()));
      auto mover = std::make_unique<arm::MotionExecutor>(std::move(robot), arm::ExecutorOptions{});
      motion = mover.get();
      scene::AddKeepout(scene, {"robot base", motion->robot().BaseFootprint()});
      executor = std::move(mover);
    } else {
      throw scene::InputError(
          "arm", "'" + options.arm + "' is no arm: use \"none\", \"panda\" or \"fixed\"");
    }
    planner_model = Model(options.llm, options.model, "llm");
    agent::LanguageModel* placer = planner_model.get();
    if (!options.placer_llm.empty() && options.placer_llm != options.llm) {
      placer_model = Model(options.placer_llm, options.model, "placer_llm");
      placer = placer_model.get();
    }
    if (placer) {
      reasoner = std::make_unique<agent::ModelReasoner>(*placer, prompts.placer, prompts.schema);
    } else {
      reasoner = std::make_unique<agent::PhraseReasoner>();
    }
  }

  // A model spec that names no backend is bad input of that option.
  static std::unique_ptr<agent::LanguageModel> Model(const std::string& spec,
                                                     const agent::ModelOptions& options,
                                                     const char* field) {
    try {
      return agent::MakeLanguageModel(spec, options);
    } catch (const std::invalid_argument& e) {
      throw scene::InputError(field, e.what());
    }
  }

  agent::Session::PolicyFactory Policies() const {
    agent::LanguageModel* model = planner_model.get();
    const std::string prompt = prompts.planner;
    return [model, prompt]() -> std::unique_ptr<agent::ReActPolicy> {
      if (model) return std::make_unique<agent::ModelPolicy>(*model, prompt);
      return std::make_unique<agent::OfflinePolicy>();
    };
  }
};

std::vector<agent::PlanOutcome> RunCommands(scene::Scene scene,
                                            const std::vector<std::string>& commands,
                                            const PlanOptions& options,
                                            const agent::AgentOptions& agent_options) {
  Planner planner(options, scene);
  agent::World world(scene, *planner.executor, *planner.reasoner);
  agent::Session session(world, planner.Policies(), agent_options);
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

PlanResult ResultOf(agent::PlanOutcome outcome) {
  PlanResult r;
  r.status = StatusOf(outcome.status);
  r.message = outcome.status == agent::PlanOutcome::Status::kModelFailed ? outcome.error
              : outcome.status == agent::PlanOutcome::Status::kNeedsClarification
                  ? outcome.question
                  : outcome.final_answer;
  r.outcome = std::move(outcome);
  return r;
}

}  // namespace

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kRefused:
      return "refused";
    case Status::kNeedsClarification:
      return "needs_clarification";
    case Status::kStepLimit:
      return "step_limit";
    case Status::kModelFailed:
      return "model_failed";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kNotDone:
      return "not_done";
    case Status::kDeadline:
      return "deadline";
    case Status::kInterrupted:
      return "interrupted";
  }
  return "invalid_input";
}

SceneResult LoadScene(const std::string& path) {
  return Guarded<SceneResult>([&] {
    SceneResult r;
    r.scene = scene::ReadSceneFile(path);
    return r;
  });
}

SceneResult SceneFromJson(const std::string& json_text) {
  return Guarded<SceneResult>([&] {
    SceneResult r;
    r.scene = scene::ParseScene(json_text);
    return r;
  });
}

PlaceResult Place(const scene::Scene& scene, const constraints::ConstraintSet& request,
                  const PlaceOptions& options) {
  return Guarded<PlaceResult>([&] {
    PlaceResult r;
    r.request = request;
    r.object = request.object;
    std::string invalid;
    if (!options.solver.IsValid(&invalid)) throw scene::InputError("solver", invalid);
    const constraints::PlacementProblem problem(scene, request);
    r.detail = solver::PlacementSolver(options.solver).Solve(problem);
    r.checks = r.detail.verification.constraints;
    r.position = r.detail.position();
    r.yaw = r.detail.pose.yaw;
    if (r.detail.placed()) {
      r.scene = solver::ApplyPlacement(scene, problem, r.detail);
    } else {
      r.status = Status::kInfeasible;
      r.message = r.detail.message;
    }
    return r;
  });
}

PlaceResult Place(const scene::Scene& scene, const std::string& object, const std::string& where,
                  const PlaceOptions& options) {
  return Guarded<PlaceResult>([&] {
    try {
      return Place(scene, language::ParsePlacementPhrase(where, scene, object), options);
    } catch (const language::OffTableError& e) {
      // Understood, but not a place on the table ("on the floor"): refused, as the CLI does.
      PlaceResult r;
      r.status = Status::kRefused;
      r.object = object;
      r.field = e.field();
      r.message = e.message();
      return r;
    }
  });
}

PlanResult Plan(const scene::Scene& scene, const std::string& command,
                const PlanOptions& options) {
  return PlanSession(scene, {command}, options).front();
}

std::vector<PlanResult> PlanSession(const scene::Scene& scene,
                                    const std::vector<std::string>& commands,
                                    const PlanOptions& options) {
  std::vector<PlanResult> out;
  const PlanResult failed = Guarded<PlanResult>([&] {
    if (commands.empty()) throw scene::InputError("command", "no command given");
    for (const std::string& c : commands) {
      if (c.find_first_not_of(" \t\n") == std::string::npos)
        throw scene::InputError("command", "the command is empty; say what to do");
    }
    agent::AgentOptions agent_options;
    agent_options.max_steps = options.max_steps;
    agent_options.deadline_s = options.deadline_s;
    for (agent::PlanOutcome& o : RunCommands(scene, commands, options, agent_options))
      out.push_back(ResultOf(std::move(o)));
    return PlanResult{};
  });
  if (failed.status == Status::kInvalidInput) return {failed};
  return out;
}

HoldsResult Holds(const scene::Scene& scene, const constraints::ConstraintSet& constraints) {
  return Guarded<HoldsResult>([&] {
    HoldsResult r;
    r.checks = constraints::CheckInScene(scene, constraints);
    r.holds = !r.checks.empty();
    for (const constraints::ConstraintCheck& c : r.checks) r.holds = r.holds && c.holds;
    r.message = r.holds ? "holds" : "does not hold";
    for (const constraints::ConstraintCheck& c : r.checks) {
      if (!c.holds) r.message += (r.message == "does not hold" ? ": " : "; ") + c.description;
    }
    return r;
  });
}

HoldsResult Holds(const scene::Scene& scene, const std::string& object, const std::string& where) {
  return Guarded<HoldsResult>([&] {
    return Holds(scene, language::ParsePlacementPhrase(where, scene, object));
  });
}

EvaluateResult Evaluate(const std::string& suite_path, const EvaluateOptions& options) {
  return Guarded<EvaluateResult>([&] {
    if (options.repeat < 1) throw scene::InputError("repeat", "must be at least 1");
    if (options.jobs < 1) throw scene::InputError("jobs", "must be at least 1");
    const eval::Suite suite = eval::ReadSuiteFile(suite_path);
    // A model or arm that cannot be made is bad input before any run.
    {
      scene::Scene probe;
      probe.table.size = {1.0, 1.0};
      Planner check(options.plan, probe);
    }
    eval::RunOptions run;
    run.repeat = options.repeat;
    run.jobs = options.jobs;
    run.out_dir = options.out_dir;
    const PlanOptions plan = options.plan;
    const eval::Planner planner = [plan](const eval::Scenario& scenario, const scene::Scene& scene,
                                         const agent::AgentOptions& agent_options) {
      return RunCommands(scene, scenario.commands, plan, agent_options);
    };
    EvaluateResult r;
    r.records = eval::RunSuite(suite, planner, run);
    r.summary = eval::Summarize(r.records);
    if (!options.out_dir.empty()) eval::WriteRunReport(options.out_dir, r.summary, r.records);
    return r;
  });
}

}  // namespace placewise
