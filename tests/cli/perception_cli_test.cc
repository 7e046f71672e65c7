// `placewise scene import` and `--perception sim` as a user meets them: files in, files out,
// warnings on stderr, exit codes of the CLI contract (README).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <placewise/perception/detections.h>
#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/scene_io.h>
#include "tests/cli/cli_fixture.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;
using namespace placewise;

using placewise::testing::CliFixture;
using placewise::testing::RunResult;

const char* kTruth = R"({"version": 1, "table": {"size": [0.9, 0.6]},
  "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
              {"id": "011_banana", "position": [-0.2, -0.15, 0.0], "yaw": 0.3},
              {"id": "013_apple", "position": [0.3, 0.2, 0.0]},
              {"id": "017_orange", "position": [0.3, -0.2, 0.0]}], "held": null})";

class PerceptionCli : public CliFixture {
 protected:
  PerceptionCli() : CliFixture("placewise_perception_cli_") {}
  void SetUp() override {
    CliFixture::SetUp();
    Write("truth.json", kTruth);
  }
  // The detections a noiseless detector reports for `truth`, written to `name`.
  std::string Detections(const std::string& name, const scene::Scene& truth,
                         perception::SimulatedDetectorOptions options = {}) const {
    const perception::SimulatedDetections d = perception::SimulateDetections(truth, options);
    return Write(name, perception::WriteDetections(d.frames.at(0)));
  }
};

TEST_F(PerceptionCli, ImportWritesASceneThatLoadsAgain) {
  const scene::Scene truth = scene::ParseScene(kTruth);
  const std::string detections = Detections("d.json", truth);
  const RunResult run = Exec({"scene", "import", "--detections", detections, "-o", Path("s.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("4 objects"));
  const scene::Scene imported = scene::ReadSceneFile(Path("s.json"));
  ASSERT_EQ(imported.objects.size(), 4u);
  for (const scene::Object& want : truth.objects) {
    const scene::Object* got = imported.Find(want.id);
    ASSERT_NE(got, nullptr) << want.id;
    EXPECT_LT((got->position - want.position).norm(), 0.001) << want.id;
  }
  ASSERT_TRUE(imported.imported_from.has_value());
  EXPECT_THAT(*imported.imported_from, HasSubstr("d.json"));
  EXPECT_EQ(Exec({"scene", "check", Path("s.json")}).exit_code, 0);
}

TEST_F(PerceptionCli, ImportedOverlapsWarnAndStillPlace) {
  // Two apples 5.5 cm apart: 2 cm of overlap.
  scene::SceneReadOptions unchecked;
  unchecked.check_geometry = false;
  const scene::Scene truth = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                {"id": "apple_1", "class": "013_apple", "position": [0.3, 0.1, 0.0]},
                {"id": "apple_2", "class": "013_apple", "position": [0.3, 0.155, 0.0]}]})",
                                               unchecked);
  const std::string detections = Detections("d.json", truth);
  const RunResult run =
      Exec({"scene", "import", "--detections", detections, "-o", Path("s.json"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("warning: 013_apple overlaps 013_apple_2 by 0.020 m"));
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["objects"].size(), 3u);
  ASSERT_EQ(d["warnings"].size(), 1u);
  // The document every source of `scene import` prints (the cloud's in cloud_cli_test.cc).
  std::vector<std::string> keys;
  for (const auto& [key, value] : d.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"objects", "output", "source", "table", "warnings"}));
  EXPECT_EQ(d["output"], Path("s.json"));
  EXPECT_THAT(d["source"].get<std::string>(), HasSubstr("d.json"));
  EXPECT_EQ(d["objects"][1]["class"], "013_apple");
  EXPECT_NEAR(d["objects"][1]["position"][0].get<double>(), 0.3, 0.01);
  EXPECT_TRUE(d["objects"][1].contains("yaw"));
  const RunResult place = Exec({"place", "--scene", Path("s.json"), "--object", "025_mug",
                                "--where", "to the left of the plate", "--json"});
  EXPECT_EQ(place.exit_code, 0) << place.err;
  // scene check passes it and says what is imperfect.
  const RunResult check = Exec({"scene", "check", Path("s.json"), "--json"});
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.err, HasSubstr("warning: "));
  EXPECT_EQ(check.json()["warnings"].size(), 1u);
  const RunResult plan = Exec({"plan", "--scene", Path("s.json"), "--arm", "none", "--json",
                               "put the banana... pick up the apple"});
  EXPECT_NE(plan.exit_code, 2)
      << plan.err;  // the scene loads; what the planner makes of it is its own
}

TEST_F(PerceptionCli, SeveralFramesAreMerged) {
  scene::Scene truth = scene::ParseScene(kTruth);
  const std::string first = Detections("d1.json", truth);
  truth.objects.pop_back();  // the orange only in the first frame
  scene::Object bowl = scene::MakeObject("024_bowl", "024_bowl");
  bowl.position = Eigen::Vector3d(-0.3, 0.15, 0.0);
  truth.objects.push_back(bowl);  // the bowl only in the second
  const std::string second = Detections("d2.json", truth);
  const RunResult run = Exec({"scene", "import", "--detections", first, "--detections", second,
                              "-o", Path("s.json"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.json()["objects"].size(), 5u);
  EXPECT_THAT(run.json()["source"].get<std::string>(), HasSubstr("2 frames"));
}

TEST_F(PerceptionCli, MinConfidenceDropsDetections) {
  const scene::Scene truth = scene::ParseScene(kTruth);
  perception::SimulatedDetectorOptions options;
  options.confidence = 0.6;
  const std::string detections = Detections("d.json", truth, options);
  RunResult run = Exec({"scene", "import", "--detections", detections, "-o", Path("s.json"),
                        "--min-confidence", "0.7", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.json()["objects"].size(), 0u);
  EXPECT_THAT(run.err, HasSubstr("below confidence 0.7"));
  run = Exec({"scene", "import", "--detections", detections, "-o", Path("s.json"), "--json"});
  EXPECT_EQ(run.json()["objects"].size(), 4u);
  run = Exec({"scene", "import", "--detections", detections, "-o", Path("s.json"),
              "--min-confidence", "2"});
  EXPECT_EQ(run.exit_code, 2);
}

TEST_F(PerceptionCli, BadDetectionsAreBadInputNamingTheField) {
  const std::string bad = Write("bad.json", R"({"frame": "camera", "model_set": "ycbv",
    "camera_pose": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "table_size": [0.9, 0.6],
    "detections": [{"name": "pineapple", "position": [0, 0, 0], "orientation": [0, 0, 0, 1],
                    "confidence": 0.9}]})");
  const RunResult run =
      Exec({"scene", "import", "--detections", bad, "-o", Path("s.json"), "--json"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.json()["error"]["field"], "detections[0].name");
  EXPECT_THAT(run.err, HasSubstr("unknown object 'pineapple'"));
  EXPECT_THAT(run.err, HasSubstr("bad.json"));
  EXPECT_FALSE(fs::exists(Path("s.json")));
  EXPECT_EQ(Exec({"scene", "import", "--detections", Path("missing.json"), "-o", Path("s.json")})
                .exit_code,
            2);
  EXPECT_EQ(Exec({"scene", "import", "-o", Path("s.json")}).exit_code, 1);
}

TEST_F(PerceptionCli, PlaceThroughTheSimulatedDetector) {
  const std::vector<std::string> base = {
      "place",   "--scene", Path("truth.json"),         "--object",
      "025_mug", "--where", "to the left of the plate", "--json"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult run = Exec(args);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return run.exit_code == 0 ? run.json()["position"] : nlohmann::json();
  };
  const nlohmann::json truth = with({});
  // No noise: the perceived scene is the truth, within rounding.
  const nlohmann::json clean = with({"--perception", "sim", "--noise", "0"});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(clean[i].get<double>(), truth[i].get<double>(), 1e-6);
  const nlohmann::json a = with({"--perception", "sim", "--noise", "0.02", "--seed", "1"});
  const nlohmann::json b = with({"--perception", "sim", "--noise", "0.02", "--seed", "1"});
  const nlohmann::json c = with({"--perception", "sim", "--noise", "0.02", "--seed", "2"});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const RunResult bad = Exec({"place", "--scene", Path("truth.json"), "--object", "025_mug",
                              "--where", "anywhere", "--perception", "sim", "--noise", "-1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("position_noise"));
}

TEST_F(PerceptionCli, PlanThroughTheSimulatedDetector) {
  const RunResult run = Exec({"plan", "--scene", Path("truth.json"), "--arm", "none", "--json",
                              "--perception", "sim", "--noise", "0.005", "--yaw-noise", "0.02",
                              "--seed", "4", "Place the banana on the plate"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["scene"]["objects"].size(), 4u);
  // The truth file is unchanged; the plan ran on what the detector saw (an imported scene).
  EXPECT_EQ(scene::ReadSceneFile(Path("truth.json")).objects.size(), 4u);
  EXPECT_TRUE(d["scene"].contains("source"));
}

}  // namespace
