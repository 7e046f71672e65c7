// The `placewise` commands. Each returns the process exit code of the CLI contract (README):
// 0 done, 1 usage, 2 bad input, 3 infeasible, refused or not done, 4 model-server failure or
// deadline, 5 a question was asked; 128 + the signal when SIGINT or SIGTERM stopped a plan.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace placewise::cli {

enum ExitCode {
  kDone = 0,
  kUsage = 1,
  kBadInput = 2,
  kInfeasible = 3,  // infeasible or refused
  kModelServer = 4,
  kNeedsClarification = 5,  // a question was asked; nothing moved after it
};

// Real model meshes for the catalog classes (BOP layout), instead of fitted primitives; empty
// means $PLACEWISE_MODELS, or none.
struct ModelArgs {
  std::string dir;
  std::string set;
};

// --perception sim: the scene passes through the simulated detector (perception/) before the
// command uses it; the scene file is the ground truth.
struct PerceptionArgs {
  std::string mode = "none";  // none | sim
  double noise = 0.01;        // σ of x and y, metres
  double yaw_noise = 0.0;     // σ, radians
  double miss_rate = 0.0;
  double false_positive_rate = 0.0;
  unsigned seed = 1;
};

// `placewise scene import`: one source chosen by its flags (ImportSource in cli/perception.cc).
struct SceneImportArgs {
  std::vector<std::string> detections;  // one file per camera frame, merged
  double min_confidence = 0.5;
  std::string output;
  bool json = false;
};

struct PlaceArgs {
  std::string scene;
  PerceptionArgs perception;
  ModelArgs models;
  std::string object;
  std::optional<std::string> where;  // given, even empty ("" is an empty location, exit 2)
  std::string constraints;
  std::optional<double> yaw;
  std::string out_scene;
  std::string render;
  bool json = false;
};

struct RenderArgs {
  std::string scene;
  ModelArgs models;
  std::string result;
  std::string output;
  std::string title;
  std::string trajectory;    // draw the tool-centre path of a `plan --trajectory` file
  std::string robot;         // URDF the trajectory is for (default: the built-in Panda)
  std::vector<double> base;  // where that robot stood (x, y, yaw); empty: the default
};

struct SceneCheckArgs {
  std::string scene;
  ModelArgs models;
  bool json = false;
};

struct CatalogArgs {
  bool json = false;
};

// `placewise parse`: what the command grammar reads in a command, without acting on it.
struct ParseArgs {
  std::string scene;
  std::string command;
  ModelArgs models;
  bool json = false;
};

// Which models plan and place, and how to reach them.
struct ModelChoice {
  std::string llm;  // offline | openai:MODEL | ollama:MODEL; empty: $PLACEWISE_LLM or offline
  std::string placer_llm;  // for the placing reasoner; empty: the same as llm
  std::string llm_url;
  double timeout_s = 20.0;     // per model call, retries included (--llm-timeout)
  double deadline_s = 300.0;   // per command (episode); 0: none (--deadline)
  std::string record;          // record every exchange to this JSONL file
  std::string replay;          // replay only from it
  std::string record_missing;  // replay what is there, record the rest
  std::string prompt_dir;
};

// What carries out picks and places.
struct ArmChoice {
  std::string arm = "panda";  // panda: the built-in arm (or --robot); none: immediate moves
  std::string robot;          // a URDF file instead of the built-in Panda
  // Where the robot stands, x, y, yaw in the table frame (empty: the default): the mobile base's
  // centre on the floor, or with fixed_base the arm's base on the table top.
  std::vector<double> base;
  bool fixed_base = false;  // the Panda mounted on the table top, never moving (no driving)
  std::string planner = "rrtconnect";
  double planning_time_s = 1.0;  // per motion
  double grasp_slip = 0.0;       // fault injection: chance a lifted object slips out
  unsigned seed = 1;             // of the motion planner and the fault injection
  std::string trajectory;        // write every motion (joint names, times, positions)
};

struct PlanArgs {
  std::string scene;
  PerceptionArgs perception;
  ModelArgs models;
  std::string command;
  ModelChoice choice;
  ArmChoice arm;
  std::string out_scene;
  std::string transcript;
  std::string render;  // PREFIX: PREFIX_before.png and PREFIX_after.png
  int max_steps = 0;  // 0: agent::DefaultStepBudget
  bool json = false;
};

struct SessionArgs {
  std::string scene;
  ModelArgs models;
  ModelChoice choice;
  ArmChoice arm;
  std::string transcript;
  int max_steps = 0;  // 0: agent::DefaultStepBudget
};

// `placewise eval run`: a suite through the planner, each run judged by its goal.
struct EvalRunArgs {
  std::string suite;
  ModelChoice choice;
  ArmChoice arm;
  PerceptionArgs perception;
  int repeat = 1;
  int jobs = 0;  // 0: one per core
  std::string shard;  // "i/n"
  std::uint64_t seed = 1;
  std::string out;
  bool no_renders = false;
  bool json = false;
};
// `placewise eval check`: validate a suite file and say what it holds.
struct EvalCheckArgs {
  std::string suite;
  bool json = false;
};
struct EvalMergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool json = false;
};
// `placewise eval spatial`: placement accuracy per spatial term over repeats under pose noise.
struct EvalSpatialArgs {
  std::string suite;
  ModelChoice choice;
  ArmChoice arm;  // default none: where things go, not how the arm gets there
  int repeat = 10;
  double noise = 0.0;
  double yaw_noise = 0.0;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
};

int RunPlace(const PlaceArgs& args);
int RunPlan(const PlanArgs& args);
int RunSession(const SessionArgs& args);
int RunCatalog(const CatalogArgs& args);
int RunParse(const ParseArgs& args);
int RunRender(const RenderArgs& args);
int RunSceneCheck(const SceneCheckArgs& args);
int RunSceneImport(const SceneImportArgs& args);
int RunEvalRun(const EvalRunArgs& args);
int RunEvalMerge(const EvalMergeArgs& args);
int RunEvalCheck(const EvalCheckArgs& args);
int RunEvalSpatial(const EvalSpatialArgs& args);

}  // namespace placewise::cli
