// The `placewise` commands. Each returns the process exit code of ../DESIGN.md's CLI contract:
// 0 done, 1 usage, 2 bad input, 3 infeasible or refused, 4 model-server failure.
#pragma once

#include <optional>
#include <string>

namespace placewise::cli {

enum ExitCode { kDone = 0, kUsage = 1, kBadInput = 2, kInfeasible = 3, kModelServer = 4 };

// Real model meshes for the catalog classes (BOP layout), instead of fitted primitives; empty
// means $PLACEWISE_MODELS, or none.
struct ModelArgs {
  std::string dir;
  std::string set;
};

struct PlaceArgs {
  std::string scene;
  ModelArgs models;
  std::string object;
  std::string where;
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
};

struct SceneCheckArgs {
  std::string scene;
  ModelArgs models;
  bool json = false;
};

struct CatalogArgs {
  bool json = false;
};

int RunPlace(const PlaceArgs& args);
int RunCatalog(const CatalogArgs& args);
int RunRender(const RenderArgs& args);
int RunSceneCheck(const SceneCheckArgs& args);

}  // namespace placewise::cli
