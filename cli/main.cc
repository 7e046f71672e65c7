// placewise — tabletop commands to checked robot placements. The CLI contract (README.md): human
// text by default, one JSON document with --json, messages on stderr; exit 0 done, 1 usage,
// 2 bad input, 3 infeasible or refused, 4 model-server failure, 5 a question was asked.
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>

#include <placewise/scene/limits.h>

#include "cli/commands.h"
#include "cli/perception_commands.h"
#include "cli/support.h"

#ifndef PLACEWISE_VERSION
#define PLACEWISE_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  using namespace placewise::cli;
  CLI::App app{"placewise — spoken-style tabletop commands to checked, collision-free placements"};
  app.set_version_flag("--version", PLACEWISE_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 done, 1 usage, 2 bad input, 3 infeasible, refused or not done (the planner "
      "claimed what the scene does not show), 4 a model server failed or the --deadline ran out, "
      "5 a question was asked, 128 + the signal when SIGINT or SIGTERM stopped a plan (its "
      "transcript and JSON are still written).\nInput limits: commands 2000 bytes and 100 words, "
      "UTF-8 everywhere; JSON files 16 MiB, 64 levels deep, keys once; 500 objects; tables 20 m; "
      "64 constraints of 16 references (docs/limits.md).");

  // Every command that reads a scene can use the real model meshes.
  auto add_models = [](CLI::App* command, ModelArgs* models) {
    command->add_option(
        "--models", models->dir,
        "Folder of BOP model meshes (obj_000001.ply, ...) to use instead of the fitted "
        "primitives (default: $PLACEWISE_MODELS)");
    command->add_option("--model-set", models->set,
                        "Which set's ids the folder uses: ycb_ichores (default) or ycbv "
                        "($PLACEWISE_MODEL_SET)");
  };

  // --perception sim on the commands that act on a scene; plan's --seed (of the arm) seeds the
  // detector too, place gets its own.
  auto add_perception = [](CLI::App* command, PerceptionArgs* perception, bool with_seed) {
    command
        ->add_option("--perception", perception->mode,
                     "none (default): the scene file as it is; sim: what a simulated noisy "
                     "detector makes of it (the file is the ground truth)")
        ->check(CLI::IsMember({"none", "sim"}));
    command->add_option("--noise", perception->noise,
                        "With --perception sim: position noise sigma, metres (default 0.01)");
    command->add_option("--yaw-noise", perception->yaw_noise,
                        "With --perception sim: yaw noise sigma, radians (default 0)");
    command->add_option("--miss-rate", perception->miss_rate,
                        "With --perception sim: chance an object is not detected (default 0)");
    command->add_option("--false-positive-rate", perception->false_positive_rate,
                        "With --perception sim: false detections per object (default 0)");
    if (with_seed) {
      command->add_option("--seed", perception->seed,
                          "With --perception sim: seed of the detector's noise (default 1)");
    }
  };

  PlaceArgs place;
  CLI::App* place_cmd = app.add_subcommand(
      "place",
      "Solve where to put an object: --where \"to the left of the plate\" or --constraints C.json");
  place_cmd->add_option("--scene", place.scene, "Scene file (JSON, version 1)")->required();
  place_cmd
      ->add_option(
          "--object", place.object,
          "Object to place: an id of the scene (it is moved), the held object, or a catalog "
          "class; a name works too (mug)")
      ->required();
  auto* where = place_cmd->add_option("--where", place.where, "Location in English");
  auto* constraints =
      place_cmd->add_option("--constraints", place.constraints, "Constraint file (JSON)");
  where->excludes(constraints);
  place_cmd->add_option("--yaw", place.yaw,
                        "Fix the yaw (radians) instead of letting the solver turn it");
  place_cmd->add_option("--out-scene", place.out_scene, "Write the scene with the object placed");
  place_cmd->add_option("--render", place.render, "Write a top-down PNG of the answer");
  place_cmd->add_flag("--json", place.json, "One JSON document on stdout");
  add_models(place_cmd, &place.models);
  add_perception(place_cmd, &place.perception, true);

  // Which models plan and place; shared by plan and session.
  auto add_choice = [](CLI::App* command, ModelChoice* choice) {
    command->add_option("--llm", choice->llm,
                        "Planner: offline (default), openai:MODEL or ollama:MODEL "
                        "(default: $PLACEWISE_LLM)");
    command->add_option(
        "--placer-llm", choice->placer_llm,
        "Placing reasoner: offline, openai:MODEL or ollama:MODEL (default: as --llm)");
    command->add_option("--llm-url", choice->llm_url,
                        "Model server base URL (default: $OPENAI_BASE_URL, OpenAI, or "
                        "http://localhost:11434 for ollama)");
    command->add_option("--llm-timeout", choice->timeout_s,
                        "Seconds a model call may take, retries included (default 20)")
        ->check(CLI::PositiveNumber);
    command->add_option("--deadline", choice->deadline_s,
                        "Seconds a command may take in all (default 300; 0: no limit); the "
                        "steps so far are kept and the exit code is 4")
        ->check(CLI::NonNegativeNumber);
    auto* record = command->add_option("--record", choice->record,
                                       "Record every model exchange to this JSONL file");
    auto* replay = command->add_option(
        "--replay", choice->replay, "Answer from a recording only; a missing exchange is an error");
    auto* missing = command->add_option("--record-missing", choice->record_missing,
                                        "Replay what is recorded, record the rest");
    record->excludes(replay)->excludes(missing);
    replay->excludes(missing);
    command->add_option("--prompt-dir", choice->prompt_dir,
                        "Folder with planner.txt, placer.txt, constraints.schema.json to use "
                        "instead of the built-in prompts");
  };

  // What carries out picks and places; shared by plan and session.
  // (`trajectory`: the command writes one trajectory; eval runs many and writes none.)
  auto add_arm = [](CLI::App* command, ArmChoice* arm, bool trajectory = true) {
    command
        ->add_option("--arm", arm->arm,
                     std::string("panda: the Panda on a mobile base beside the table, every motion "
                                 "planned with OMPL and FCL, driving to where it reaches; none: "
                                 "move objects without a robot (default: ") +
                         arm->arm + ")")
        ->check(CLI::IsMember({"panda", "none"}));
    command->add_option("--robot", arm->robot,
                        "URDF of another robot (with --arm panda): mobile with the mount joints "
                        "x, y, yaw and a lift, or fixed (with --fixed-base)");
    command
        ->add_option("--base", arm->base,
                     "Where the robot starts: X,Y,YAW in the table frame, the mobile base's centre "
                     "(default: 0.30 m off the middle of the -x edge, facing +x); with "
                     "--fixed-base the arm's base on the table top (default: 5 cm in from the "
                     "middle of the -x edge)")
        ->expected(3)
        ->delimiter(',');
    command->add_flag("--fixed-base", arm->fixed_base,
                      "The Panda mounted on the table top at --base, never driving (its base is "
                      "a keepout for placements)");
    command->add_option("--planner", arm->planner, "rrtconnect (default), prmstar or bitstar")
        ->check(CLI::IsMember({"rrtconnect", "prmstar", "bitstar"}));
    command->add_option("--planning-time", arm->planning_time_s,
                        "Seconds the motion planner may take per motion (default 1)");
    command
        ->add_option("--grasp-slip", arm->grasp_slip,
                     "Fault injection: the chance that a lifted object slips out (0-1)")
        ->check(CLI::Range(0.0, 1.0));
    command->add_option("--seed", arm->seed,
                        "Seed of the motion planner, the faults and the simulated detector "
                        "(eval run: with the scenario and the repeat, each run's seed; default 1)");
    if (trajectory) {
      command->add_option("--trajectory", arm->trajectory,
                          "Write every motion as JSON (joint names, times, positions)");
    }
  };

  PlanArgs plan;
  CLI::App* plan_cmd = app.add_subcommand(
      "plan", "Carry out a command with the ReAct agent: \"make a bowl of fruits\"");
  plan_cmd->add_option("--scene", plan.scene, "Scene file (JSON, version 1)")->required();
  plan_cmd->add_option("command", plan.command, "What to do, in English")->required();
  plan_cmd->add_flag("--json", plan.json, "One JSON document on stdout");
  plan_cmd->add_option("--out-scene", plan.out_scene, "Write the final scene");
  plan_cmd->add_option("--transcript", plan.transcript, "Append every step as JSON lines");
  plan_cmd->add_option("--render", plan.render,
                       "Write PREFIX_before.png and PREFIX_after.png (top-down)");
  plan_cmd->add_option("--max-steps", plan.max_steps,
                       "Step budget (default 15, and 3 more per object beyond 3)");
  add_choice(plan_cmd, &plan.choice);
  add_arm(plan_cmd, &plan.arm);
  add_models(plan_cmd, &plan.models);
  add_perception(plan_cmd, &plan.perception, false);

  SessionArgs session;
  CLI::App* session_cmd = app.add_subcommand(
      "session", "Interactive planning session: each command acts on the evolving scene");
  session_cmd->add_option("--scene", session.scene, "Scene file (JSON, version 1)")->required();
  session_cmd->add_option("--transcript", session.transcript, "Append every step as JSON lines");
  session_cmd->add_option("--max-steps", session.max_steps,
                          "Step budget per command (default 15, and 3 more per object beyond 3)");
  add_choice(session_cmd, &session.choice);
  add_arm(session_cmd, &session.arm);
  add_models(session_cmd, &session.models);

  RenderArgs render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Draw a scene top-down (PNG), optionally with a placement");
  render_cmd->add_option("scene", render.scene, "Scene file")->required();
  render_cmd->add_option("--result", render.result,
                         "Output of `placewise place --json` to highlight");
  render_cmd->add_option("-o,--output", render.output, "PNG to write")->required();
  render_cmd->add_option("--title", render.title, "Title drawn at the top");
  render_cmd->add_option("--trajectory", render.trajectory,
                         "Draw the tool-centre path of a `plan --trajectory` file");
  render_cmd->add_option("--robot", render.robot,
                         "URDF the trajectory is for (default: the built-in robot it names)");
  render_cmd->add_option("--base", render.base,
                         "Where a fixed arm stood: X,Y,YAW (as for plan --fixed-base; a mobile "
                         "robot's trajectory carries its stands)")
      ->expected(3)
      ->delimiter(',');
  add_models(render_cmd, &render.models);

  CLI::App* scene_cmd = app.add_subcommand("scene", "Scene files");
  scene_cmd->require_subcommand(1);
  SceneCheckArgs check;
  CLI::App* check_cmd = scene_cmd->add_subcommand("check", "Validate a scene file");
  check_cmd->add_option("scene", check.scene, "Scene file")->required();
  check_cmd->add_flag("--json", check.json, "One JSON document on stdout");
  add_models(check_cmd, &check.models);
  RenderRgbdArgs render_rgbd;
  CLI::App* render_rgbd_cmd = AddRenderRgbdCommand(*scene_cmd, render_rgbd);

  SceneImportArgs import;
  ImportCloudArgs import_cloud;
  CLI::App* import_cmd = scene_cmd->add_subcommand(
      "import",
      "Make a scene file from camera-frame detections (JSON, docs/detections.md) or a point cloud");
  import_cmd->add_option("--detections", import.detections,
                         "Detections file; repeat for several frames of one table (merged)");
  import_cmd->add_option("--min-confidence", import.min_confidence,
                         "Drop detections below this confidence (default 0.5)");
  import_cmd->add_option("-o,--output", import.output, "Scene file to write")->required();
  import_cmd->add_flag("--json", import.json, "One JSON document on stdout");
  AddImportCloudOptions(*import_cmd, import_cloud);

  CLI::App* eval_cmd = app.add_subcommand(
      "eval", "Scenario suites judged by the constraint predicates; accuracy per spatial term");
  eval_cmd->require_subcommand(1);
  EvalRunArgs eval_run;
  CLI::App* eval_run_cmd = eval_cmd->add_subcommand(
      "run", "Run a suite: per run a record and a transcript; a summary like the paper's Table I");
  eval_run_cmd->add_option("--suite", eval_run.suite, "Suite file (eval/suites/*.json)")
      ->required();
  eval_run_cmd->add_option("--repeat", eval_run.repeat, "Runs per scenario (default 1)");
  eval_run_cmd->add_option("--jobs", eval_run.jobs,
                           "Runs at once (default: one per core; 1 with --record)");
  eval_run_cmd->add_option("--shard", eval_run.shard,
                           "i/n: only every n-th scenario from the i-th (1-based), for a job "
                           "array; combine the outputs with `eval merge`");
  eval_run_cmd->add_option("-o,--output", eval_run.out,
                           "Folder for records/, transcripts/, renders/ and summary.*");
  eval_run_cmd->add_flag("--no-renders", eval_run.no_renders, "Skip the before/after pictures");
  eval_run_cmd->add_flag("--json", eval_run.json, "One JSON document on stdout");
  add_choice(eval_run_cmd, &eval_run.choice);
  add_arm(eval_run_cmd, &eval_run.arm, false);
  add_perception(eval_run_cmd, &eval_run.perception, false);

  EvalCheckArgs eval_check;
  CLI::App* eval_check_cmd = eval_cmd->add_subcommand(
      "check", "Validate a suite file (docs/suites.md) and count its scenarios by category and tag");
  eval_check_cmd->add_option("suite", eval_check.suite, "Suite file")->required();
  eval_check_cmd->add_flag("--json", eval_check.json, "One JSON document on stdout");

  EvalMergeArgs eval_merge;
  CLI::App* eval_merge_cmd =
      eval_cmd->add_subcommand("merge", "Combine the outputs of `eval run --shard` into one summary");
  eval_merge_cmd->add_option("dirs", eval_merge.dirs, "Output folders of eval run")->required();
  eval_merge_cmd->add_option("-o,--output", eval_merge.out, "Folder for the merged summary.*");
  eval_merge_cmd->add_flag("--json", eval_merge.json, "One JSON document on stdout");

  EvalSpatialArgs eval_spatial;
  eval_spatial.arm.arm = "none";
  CLI::App* eval_spatial_cmd = eval_cmd->add_subcommand(
      "spatial", "Placement accuracy per spatial term (the paper's Table III) beside a naive placer");
  eval_spatial_cmd->add_option("--suite", eval_spatial.suite, "Suite file (its simple scenarios)")
      ->required();
  eval_spatial_cmd->add_option("--repeat", eval_spatial.repeat, "Runs per scenario (default 10)");
  eval_spatial_cmd->add_option("--noise", eval_spatial.noise,
                               "Position noise sigma of the simulated detector, metres (default 0)");
  eval_spatial_cmd->add_option("--yaw-noise", eval_spatial.yaw_noise,
                               "Yaw noise sigma, radians (default 0)");
  eval_spatial_cmd->add_option("-o,--output", eval_spatial.out,
                               "Folder for spatial.{md,csv,json} and one scatter PNG per term");
  eval_spatial_cmd->add_flag("--json", eval_spatial.json, "One JSON document on stdout");
  add_choice(eval_spatial_cmd, &eval_spatial.choice);
  add_arm(eval_spatial_cmd, &eval_spatial.arm, false);

  CatalogArgs catalog;
  CLI::App* catalog_cmd = app.add_subcommand(
      "catalog", "List the object classes: names, categories, colours, sizes, flags");
  catalog_cmd->add_flag("--json", catalog.json, "One JSON document on stdout");

  ParseArgs parse;
  CLI::App* parse_cmd = app.add_subcommand(
      "parse", "Show what the command grammar reads in a command: frames, goals, notes, the "
               "question or refusal (nothing moves)");
  parse_cmd->add_option("--scene", parse.scene, "Scene file (JSON, version 1)")->required();
  parse_cmd->add_option("command", parse.command, "The command, in English")->required();
  parse_cmd->add_flag("--json", parse.json, "One JSON document on stdout");

  // --json anywhere asks for JSON errors too, even when the rest of the line does not parse.
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::strcmp(argv[i], "--json") == 0;
  // Every argument is text placewise may echo: it must be UTF-8.
  for (int i = 1; i < argc; ++i) {
    if (const std::size_t at = placewise::scene::InvalidUtf8At(argv[i]);
        at != std::string::npos) {
      return Fail(json, kBadInput, "bad_input",
                  "argument " + std::to_string(i) + " ('" +
                      placewise::scene::Printable(argv[i], 60) + "') is not UTF-8: invalid byte " +
                      std::to_string(at));
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" that succeed.
    if (e.get_exit_code() == 0 || !json) {
      const int code = app.exit(e);
      return code == 0 ? kDone : kUsage;
    }
    return Fail(true, kUsage, "usage", e.what() + std::string(" (run with --help for the usage)"));
  }
  InstallStopHandlers();
  if (place_cmd->parsed()) return RunPlace(place);
  if (plan_cmd->parsed()) {
    plan.perception.seed = plan.arm.seed;
    return RunPlan(plan);
  }
  if (session_cmd->parsed()) return RunSession(session);
  if (render_cmd->parsed()) return RunRender(render);
  if (check_cmd->parsed()) return RunSceneCheck(check);
  if (render_rgbd_cmd->parsed()) return RunRenderRgbd(render_rgbd);
  if (import_cmd->parsed()) {
    if (!import_cloud.cloud.empty() && !import.detections.empty()) {
      std::cerr << "placewise: scene import: give --detections or --cloud, not both\n";
      return kUsage;
    }
    if (import_cloud.cloud.empty()) return RunSceneImport(import);
    import_cloud.output = import.output;
    import_cloud.json = import.json;
    return RunSceneImportCloud(import_cloud);
  }
  if (catalog_cmd->parsed()) return RunCatalog(catalog);
  if (parse_cmd->parsed()) return RunParse(parse);
  if (eval_run_cmd->parsed()) {
    eval_run.seed = eval_run.arm.seed;  // --seed: of the runs (detector noise) and the arm
    return RunEvalRun(eval_run);
  }
  if (eval_merge_cmd->parsed()) return RunEvalMerge(eval_merge);
  if (eval_check_cmd->parsed()) return RunEvalCheck(eval_check);
  if (eval_spatial_cmd->parsed()) {
    eval_spatial.seed = eval_spatial.arm.seed;
    return RunEvalSpatial(eval_spatial);
  }
  std::cerr << app.help();
  return kUsage;
}
