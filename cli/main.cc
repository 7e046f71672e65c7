// placewise — tabletop commands to checked robot placements. See README.md and ../DESIGN.md's
// CLI contract: human text by default, one JSON document with --json, messages on stderr;
// exit 0 done, 1 usage, 2 bad input, 3 infeasible or refused, 4 model-server failure.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.h"

#ifndef PLACEWISE_VERSION
#define PLACEWISE_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  using namespace placewise::cli;
  CLI::App app{"placewise — spoken-style tabletop commands to checked, collision-free placements"};
  app.set_version_flag("--version", PLACEWISE_VERSION);
  app.require_subcommand(1);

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

  PlaceArgs place;
  CLI::App* place_cmd = app.add_subcommand(
      "place",
      "Solve where to put an object: --where \"to the left of the plate\" or --constraints C.json");
  place_cmd->add_option("--scene", place.scene, "Scene file (JSON, version 1)")->required();
  place_cmd
      ->add_option(
          "--object", place.object,
          "Object to place: an id of the scene (it is moved), the held object, or a catalog class")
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

  RenderArgs render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Draw a scene top-down (PNG), optionally with a placement");
  render_cmd->add_option("scene", render.scene, "Scene file")->required();
  render_cmd->add_option("--result", render.result,
                         "Output of `placewise place --json` to highlight");
  render_cmd->add_option("-o,--output", render.output, "PNG to write")->required();
  render_cmd->add_option("--title", render.title, "Title drawn at the top");
  add_models(render_cmd, &render.models);

  CLI::App* scene_cmd = app.add_subcommand("scene", "Scene files");
  scene_cmd->require_subcommand(1);
  SceneCheckArgs check;
  CLI::App* check_cmd = scene_cmd->add_subcommand("check", "Validate a scene file");
  check_cmd->add_option("scene", check.scene, "Scene file")->required();
  check_cmd->add_flag("--json", check.json, "One JSON document on stdout");
  add_models(check_cmd, &check.models);

  CatalogArgs catalog;
  CLI::App* catalog_cmd = app.add_subcommand(
      "catalog", "List the object classes: names, categories, colours, sizes, flags");
  catalog_cmd->add_flag("--json", catalog.json, "One JSON document on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kDone : kUsage;
  }
  if (place_cmd->parsed()) return RunPlace(place);
  if (render_cmd->parsed()) return RunRender(render);
  if (check_cmd->parsed()) return RunSceneCheck(check);
  if (catalog_cmd->parsed()) return RunCatalog(catalog);
  std::cerr << app.help();
  return kUsage;
}
