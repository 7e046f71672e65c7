// `placewise scene render-rgbd` and `placewise scene import --cloud`, end to end through the
// binary: render a scene, import the cloud it wrote, compare with the scene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <placewise/scene/scene_io.h>
#include "tests/cli/cli_fixture.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using placewise::testing::RunResult;

class PerceptionCli : public placewise::testing::CliFixture {
 protected:
  PerceptionCli() : CliFixture("placewise_perception_cli_") {}
};

TEST_F(PerceptionCli, RenderRgbdThenImportCloudRecoversTheScene) {
  const std::string scene_path = PLACEWISE_SOURCE_DIR "/scenes/breakfast.json";
  const RunResult render = Exec({"scene", "render-rgbd", scene_path, "-o", Path("view"), "--json"});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const nlohmann::json rendered = nlohmann::json::parse(render.out);
  EXPECT_EQ(rendered["width"], 640);
  EXPECT_GT(rendered["points"].get<int>(), 50000);
  for (const char* file : {"rgb.png", "depth.png", "scene_camera.json", "cloud.pcd"}) {
    EXPECT_TRUE(fs::exists(Path(std::string("view/") + file))) << file;
  }

  const RunResult import = Exec({"scene", "import", "--cloud", Path("view/cloud.pcd"), "-o",
                                 Path("imported.json"), "--json"});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  const nlohmann::json imported = nlohmann::json::parse(import.out);
  EXPECT_TRUE(imported["warnings"].empty()) << imported["warnings"].dump();
  // The same document as `scene import --detections` prints (perception_cli_test.cc).
  std::vector<std::string> keys;
  for (const auto& [key, value] : imported.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"objects", "output", "source", "table", "warnings"}));
  EXPECT_EQ(imported["output"], Path("imported.json"));
  EXPECT_EQ(imported["objects"][0]["position"].size(), 3u);
  // The file is a strict scene file: it reads back with every geometric check.
  const placewise::scene::Scene truth = placewise::scene::ReadSceneFile(scene_path);
  const placewise::scene::Scene got = placewise::scene::ReadSceneFile(Path("imported.json"));
  EXPECT_NEAR(got.table.size.x(), truth.table.size.x(), 0.01);
  EXPECT_NEAR(got.table.size.y(), truth.table.size.y(), 0.01);
  ASSERT_EQ(got.objects.size(), truth.objects.size());
  for (const placewise::scene::Object& want : truth.objects) {
    const placewise::scene::Object* match = got.Find(want.id);
    ASSERT_NE(match, nullptr) << want.id;
    EXPECT_LT((match->position - want.position).norm(), 0.01) << want.id;
  }

  // With the camera's pose known the same objects come back.
  const RunResult posed = Exec({"scene", "import", "--cloud", Path("view/cloud.pcd"), "--camera",
                                Path("view/scene_camera.json"), "-o", Path("posed.json")});
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  EXPECT_THAT(posed.out, HasSubstr("Imported 6 objects"));
  EXPECT_EQ(placewise::scene::ReadSceneFile(Path("posed.json")).objects.size(), 6u);
}

TEST_F(PerceptionCli, RenderRgbdTakesTheImageSize) {
  const RunResult run = Exec({"scene", "render-rgbd", PLACEWISE_SOURCE_DIR "/scenes/fruits.json",
                              "-o", Path("small"), "--width", "160", "--height", "120"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("160 x 120"));
  std::ifstream camera(Path("small/scene_camera.json"));
  const nlohmann::json bop = nlohmann::json::parse(camera);
  EXPECT_EQ(bop["0"]["width"], 160);
  EXPECT_EQ(bop["0"]["cam_K"].size(), 9u);

  // The camera file renders the same view again, whatever --width says.
  const RunResult again =
      Exec({"scene", "render-rgbd", PLACEWISE_SOURCE_DIR "/scenes/fruits.json", "-o", Path("again"),
            "--camera", Path("small/scene_camera.json"), "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["width"], 160);
  std::ifstream first(Path("small/depth.png"), std::ios::binary);
  std::ifstream second(Path("again/depth.png"), std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(first), {}),
            std::string(std::istreambuf_iterator<char>(second), {}));
}

TEST_F(PerceptionCli, BadCloudsAreBadInput) {
  const RunResult missing =
      Exec({"scene", "import", "--cloud", Path("missing.pcd"), "-o", Path("s.json"), "--json"});
  EXPECT_EQ(missing.exit_code, 2);
  const nlohmann::json error = nlohmann::json::parse(missing.out);
  EXPECT_EQ(error["error"]["code"], "bad_input");
  EXPECT_THAT(error["error"]["message"].get<std::string>(), HasSubstr("does not exist"));

  std::ofstream(Path("garbled.pcd")) << "garbage";
  const RunResult garbled =
      Exec({"scene", "import", "--cloud", Path("garbled.pcd"), "-o", Path("s.json")});
  EXPECT_EQ(garbled.exit_code, 2);
  EXPECT_THAT(garbled.err, HasSubstr("cannot read a point cloud"));
  EXPECT_FALSE(fs::exists(Path("s.json")));

  const RunResult no_cloud = Exec({"scene", "import", "-o", Path("s.json")});
  EXPECT_EQ(no_cloud.exit_code, 1);
  const RunResult bad_voxel = Exec(
      {"scene", "import", "--cloud", Path("garbled.pcd"), "--voxel", "-1", "-o", Path("s.json")});
  EXPECT_EQ(bad_voxel.exit_code, 2);
  EXPECT_THAT(bad_voxel.err, HasSubstr("voxel_leaf"));
}

// The point-cloud commands run in a plug-in the binary loads for them alone: without it they
// fail naming where they looked, and every other command works as before.
TEST_F(PerceptionCli, AMissingPluginIsBadInputNamingWhereItLooked) {
  fs::create_directories(Path("no_plugin_here"));
  ::setenv("PLACEWISE_PLUGIN_DIR", Path("no_plugin_here").c_str(), 1);
  const RunResult render = Exec({"scene", "render-rgbd", PLACEWISE_SOURCE_DIR "/scenes/fruits.json",
                                 "-o", Path("view"), "--json"});
  const RunResult import =
      Exec({"scene", "import", "--cloud", Path("c.pcd"), "-o", Path("s.json")});
  const RunResult place = Exec({"place", "--scene", PLACEWISE_SOURCE_DIR "/scenes/fruits.json",
                                "--object", "025_mug", "--where", "left of the plate"});
  ::unsetenv("PLACEWISE_PLUGIN_DIR");
  EXPECT_EQ(render.exit_code, 2);
  const nlohmann::json error = nlohmann::json::parse(render.out);
  EXPECT_THAT(error["error"]["message"].get<std::string>(),
              HasSubstr("libplacewise_cli_cloud.so"));
  EXPECT_THAT(render.err, HasSubstr("no_plugin_here"));
  EXPECT_EQ(import.exit_code, 2);
  EXPECT_THAT(import.err, HasSubstr("PLACEWISE_PLUGIN_DIR"));
  EXPECT_EQ(place.exit_code, 0) << place.err;
}

// A file in the plug-in's place that is no plug-in: the loader's message, not a crash.
TEST_F(PerceptionCli, ABrokenPluginIsBadInputWithTheLoadersMessage) {
  fs::create_directories(Path("broken"));
  Write("broken/libplacewise_cli_cloud.so", "not a shared object");
  ::setenv("PLACEWISE_PLUGIN_DIR", Path("broken").c_str(), 1);
  const RunResult render = Exec({"scene", "render-rgbd", PLACEWISE_SOURCE_DIR "/scenes/fruits.json",
                                 "-o", Path("view")});
  ::unsetenv("PLACEWISE_PLUGIN_DIR");
  EXPECT_EQ(render.exit_code, 2);
  EXPECT_THAT(render.err, HasSubstr("cannot load the point-cloud plug-in"));
  EXPECT_FALSE(fs::exists(Path("view/rgb.png")));
}

}  // namespace
