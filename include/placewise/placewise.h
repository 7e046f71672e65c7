// placewise's common path in one header, in the spirit of OMPL's SimpleSetup: load a scene, place
// an object, plan a command, check what holds, evaluate a suite. Every call returns a value with
// a status and a message; bad input is a status (kInvalidInput, with the field), not an
// exception. The modules' own headers (<placewise/solver/placement_solver.h>, …) give the rest.
//
//   #include <placewise/placewise.h>
//   placewise::SceneResult loaded = placewise::LoadScene("scenes/breakfast.json");
//   placewise::PlaceResult r = placewise::Place(loaded.scene, "025_mug", "to the left of the plate");
//   if (r.ok()) { /* r.position, r.yaw, r.checks[i].margin, r.scene (the mug there) */ }
//   placewise::PlanResult p = placewise::Plan(loaded.scene, "make a bowl of fruits");
//   // p.status, p.message (the final answer), p.outcome.steps, p.outcome.scene
//   placewise::HoldsResult h = placewise::Holds(p.outcome.scene, "013_apple", "in the bowl");
//
// Link placewise::facade (find_package(placewise COMPONENTS facade)).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <placewise/agent/agent.h>
#include <placewise/agent/language_model.h>
#include <placewise/constraints/constraint.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/eval/runner.h>
#include <placewise/scene/scene.h>
#include <placewise/solver/placement_solver.h>

namespace placewise {

enum class Status {
  kOk,                  // done: placed, planned to the end, loaded, holds checked
  kInfeasible,          // no pose meets the request (message: why; blocking constraints)
  kRefused,             // the planner refused (message: why; outcome.reason: the code), or
                        // Place was asked for a place off the table ("on the floor")
  kNeedsClarification,  // the planner asked (outcome.question, outcome.candidates)
  kStepLimit,           // the step budget ran out
  kModelFailed,         // a model server failed (message: the server's error)
  kInvalidInput,        // a malformed file, an unknown object, a bad option (field: where)
  kNotDone,             // the planner said done, the world does not show it (outcome.claimed)
  kDeadline,            // PlanOptions::deadline_s ran out (the steps so far are kept)
  kInterrupted,         // agent::RequestStop() was called (a signal handler's)
};

// "ok", "infeasible", "refused", "needs_clarification", "step_limit", "model_failed",
// "invalid_input", "not_done", "deadline", "interrupted".
const char* StatusName(Status status);

struct SceneResult {
  Status status = Status::kOk;
  std::string message;
  std::string field;  // kInvalidInput: the path into the input ("objects[2].position")
  scene::Scene scene;
  bool ok() const { return status == Status::kOk; }
};

// A scene file (docs/scene-format.md) or its JSON text.
SceneResult LoadScene(const std::string& path);
SceneResult SceneFromJson(const std::string& json_text);

struct PlaceOptions {
  solver::PlacementSolver::Options solver;
};

struct PlaceResult {
  Status status = Status::kOk;
  std::string message;  // why not, when not placed
  std::string field;
  std::string object;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // table frame, metres
  double yaw = 0.0;                                     // radians
  // Every constraint checked at the answer (or at the closest attempt), with its margin.
  std::vector<constraints::ConstraintCheck> checks;
  constraints::ConstraintSet request;  // what was solved (the phrase read, or as given)
  scene::Scene scene;                  // the scene with the object placed (placed only)
  solver::PlacementResult detail;      // the solver's whole answer (stats, blocking, …)
  bool ok() const { return status == Status::kOk; }
};

// Where to put `object`: in words ("to the left of the plate") or as constraints.
PlaceResult Place(const scene::Scene& scene, const std::string& object, const std::string& where,
                  const PlaceOptions& options = {});
PlaceResult Place(const scene::Scene& scene, const constraints::ConstraintSet& request,
                  const PlaceOptions& options = {});

struct PlanOptions {
  std::string llm = "offline";  // "offline", "ollama:MODEL", "openai:MODEL" (agent::MakeLanguageModel)
  std::string placer_llm;       // the placing reasoner's model; "" the planner's
  agent::ModelOptions model;    // server URL, timeout, recording
  // "none": moves happen as planned; "panda": the mobile robot plans them (driving along the
  // table where it must); "fixed": the Panda on the table top, never driving.
  std::string arm = "none";
  int max_steps = 0;            // 0: the default budget (15, and 3 per object beyond 3)
  double deadline_s = 300.0;    // seconds per command; 0: none (agent::AgentOptions::deadline_s)
};

struct PlanResult {
  Status status = Status::kOk;
  std::string message;  // the final answer, the question, or the error
  std::string field;
  agent::PlanOutcome outcome;  // steps, final scene, refusal reason, question and candidates
  bool ok() const { return status == Status::kOk; }
};

// One command; or several said in turn, each on the scene the one before left (a session: "it",
// the same place, answers to questions), a result per command.
PlanResult Plan(const scene::Scene& scene, const std::string& command,
                const PlanOptions& options = {});
std::vector<PlanResult> PlanSession(const scene::Scene& scene,
                                    const std::vector<std::string>& commands,
                                    const PlanOptions& options = {});

struct HoldsResult {
  Status status = Status::kOk;
  std::string message;
  std::string field;
  bool holds = false;  // every constraint holds where the object stands
  std::vector<constraints::ConstraintCheck> checks;
  bool ok() const { return status == Status::kOk; }
};

// Whether constraints hold in a scene as it is (for scoring one's own simulator's output).
HoldsResult Holds(const scene::Scene& scene, const constraints::ConstraintSet& constraints);
HoldsResult Holds(const scene::Scene& scene, const std::string& object, const std::string& where);

struct EvaluateOptions {
  PlanOptions plan;
  int repeat = 1;
  int jobs = 1;
  std::string out_dir;  // "": no files; else records, transcripts, renders and summary.*
};

struct EvaluateResult {
  Status status = Status::kOk;
  std::string message;
  std::string field;
  std::vector<eval::RunRecord> records;
  eval::Summary summary;  // per category, term and tag (the paper's Table I)
  bool ok() const { return status == Status::kOk; }
};

// A suite file (docs/suites.md), planned scenario by scenario and judged by its goals.
EvaluateResult Evaluate(const std::string& suite_path, const EvaluateOptions& options = {});

}  // namespace placewise
