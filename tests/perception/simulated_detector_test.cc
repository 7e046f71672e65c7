#include <placewise/perception/simulated_detector.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <set>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "tests/perception/source_contract.h"

namespace placewise::perception {
namespace {

using ::testing::HasSubstr;

// Well apart and away from the edges, so that noise of a few centimetres never merges, drops or
// stacks anything; a plate with an apple on it, a bowl with a lemon inside, and a cracker box
// lying on its side (an imported scene can hold one).
scene::Scene Truth() {
  scene::Scene truth = scene::ParseScene(R"({"version": 1, "table": {"size": [1.2, 0.8]},
    "objects": [
      {"id": "029_plate", "position": [-0.3, 0.15, 0.0]},
      {"id": "013_apple", "position": [-0.3, 0.15, 0.0267], "yaw": 0.7},
      {"id": "024_bowl", "position": [0.25, 0.2, 0.0]},
      {"id": "014_lemon", "position": [0.25, 0.2, 0.005]},
      {"id": "011_banana", "position": [0.0, -0.2, 0.0], "yaw": -2.5},
      {"id": "apple_2", "class": "013_apple", "position": [-0.35, -0.2, 0.0]},
      {"id": "025_mug", "position": [0.4, -0.15, 0.0], "yaw": 1.2}],
    "held": null})");
  scene::Object box = scene::MakeObject("003_cracker_box", "003_cracker_box");
  // On its broad face: model x up, the box's resting x = model y, resting y = model z.
  scene::SetLying(box, Eigen::Vector3d(0.164, 0.2134, 0.0718));
  box.position = Eigen::Vector3d(0.0, 0.15, 0.0);
  box.yaw = 0.4;
  truth.objects.push_back(box);
  truth.imported_from = "truth";
  EXPECT_NO_THROW((void)scene::ValidateScene(truth));
  return truth;
}

double AngleBetween(double a, double b) { return std::remainder(a - b, 2 * std::numbers::pi); }

const scene::Object& Nearest(const scene::Scene& scene, const scene::Object& want) {
  const scene::Object* best = nullptr;
  for (const scene::Object& o : scene.objects) {
    if (o.class_id != want.class_id) continue;
    if (!best || (o.position - want.position).norm() < (best->position - want.position).norm())
      best = &o;
  }
  EXPECT_NE(best, nullptr) << want.id;
  return *best;
}

TEST(SimulatedDetector, WithoutNoiseTheSceneComesBackWithinAMillimetre) {
  const scene::Scene truth = Truth();
  const SimulatedSource source(truth, SimulatedDetectorOptions{});
  testing::ExpectSourceRecovers(source, truth, 0.001);
  const ImportedScene imported = source.Load();
  EXPECT_TRUE(imported.warnings.empty()) << imported.warnings.front();
  for (const scene::Object& want : truth.objects) {
    SCOPED_TRACE(want.id);
    const scene::Object& got = Nearest(imported.scene, want);
    EXPECT_LE((got.position - want.position).norm(), 0.001);
    EXPECT_EQ(got.lying, want.lying);
    EXPECT_NEAR(got.height(), want.height(), 0.001);
    EXPECT_NEAR(AngleBetween(got.yaw, want.yaw), 0.0, 1e-6);
    EXPECT_EQ(imported.scene.RestingOn(got).kind, truth.RestingOn(want).kind);
  }
}

TEST(SimulatedDetector, EveryCameraGivesTheSameScene) {
  const scene::Scene truth = Truth();
  SimulatedDetectorOptions options;
  options.model_set = "ycb_ichores";
  Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
  // A camera at the table's +y side, 1 m up, looking at the centre and tilted 30° down.
  const Eigen::Vector3d eye(0.1, 1.2, 0.8);
  const Eigen::Vector3d forward = (-eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  side.linear() << right, forward.cross(right), forward;
  side.translation() = eye;
  options.table_from_camera = side;
  // The corners it reports are the true ones: the table frame, and so the scene, come back.
  testing::ExpectSourceRecovers(SimulatedSource(truth, options), truth, 0.001);
}

TEST(SimulatedDetector, SameSeedSameDetections) {
  const scene::Scene truth = Truth();
  SimulatedDetectorOptions options;
  options.position_noise = 0.01;
  options.yaw_noise = 0.05;
  options.miss_rate = 0.2;
  options.false_positive_rate = 0.2;
  options.seed = 42;
  const std::string a = WriteDetections(SimulateDetections(truth, options).frames.at(0));
  const std::string b = WriteDetections(SimulateDetections(truth, options).frames.at(0));
  EXPECT_EQ(a, b);
  options.seed = 43;
  EXPECT_NE(a, WriteDetections(SimulateDetections(truth, options).frames.at(0)));
}

// Noise, measured on what comes back from the whole path (detections → scene).
struct Errors {
  std::vector<double> x, y, yaw;
};

Errors Measure(const SimulatedDetectorOptions& base, int runs) {
  const scene::Scene truth = Truth();
  Errors errors;
  for (int run = 0; run < runs; ++run) {
    SimulatedDetectorOptions options = base;
    options.seed = 1000 + run;
    const ImportedScene imported = SimulatedSource(truth, options).Load();
    for (const scene::Object& want : truth.objects) {
      const scene::Object& got = Nearest(imported.scene, want);
      errors.x.push_back(got.FootprintCentroid().x() - want.FootprintCentroid().x());
      errors.y.push_back(got.FootprintCentroid().y() - want.FootprintCentroid().y());
      errors.yaw.push_back(AngleBetween(got.yaw, want.yaw));
    }
  }
  return errors;
}

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / v.size();
}

double Std(const std::vector<double>& v) {
  const double m = Mean(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / (v.size() - 1));
}

// Mean within 4 standard errors of 0; the sample standard deviation within 4 of its standard
// errors (σ / √(2n)) of σ.
void ExpectNormal(const std::vector<double>& v, double sigma) {
  const double n = static_cast<double>(v.size());
  EXPECT_NEAR(Mean(v), 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(Std(v), sigma, 4.0 * sigma / std::sqrt(2.0 * n));
}

TEST(SimulatedDetector, NoiseStatisticsMatchSigma) {
  SimulatedDetectorOptions options;
  options.position_noise = 0.01;
  options.yaw_noise = 0.05;
  const Errors errors = Measure(options, 150);
  ASSERT_GE(errors.x.size(), 1000u);
  SCOPED_TRACE("x");
  ExpectNormal(errors.x, 0.01);
  SCOPED_TRACE("y");
  ExpectNormal(errors.y, 0.01);
  SCOPED_TRACE("yaw");
  ExpectNormal(errors.yaw, 0.05);
}

TEST(SimulatedDetector, FramesAveragedShrinkTheNoise) {
  SimulatedDetectorOptions options;
  options.position_noise = 0.005;
  options.frames = 4;
  const Errors errors = Measure(options, 60);
  // Four frames merged: σ / √4.
  ExpectNormal(errors.x, 0.0025);
}

TEST(SimulatedDetector, MissAndFalsePositiveRates) {
  const scene::Scene truth = Truth();
  SimulatedDetectorOptions options;
  options.miss_rate = 0.25;
  options.false_positive_rate = 0.1;
  options.frames = 50;
  const SimulatedDetections detections = SimulateDetections(truth, options);
  ASSERT_EQ(detections.frames.size(), 50u);
  // A detection is true when a truth object of its class is within 1 mm of it; the simulated
  // false ones are anywhere.
  double trials = 0;
  double found = 0;
  double false_positives = 0;
  const Eigen::Isometry3d table_from_camera = DefaultCameraPose(truth.table.size);
  for (const DetectionFrame& frame : detections.frames) {
    std::vector<bool> seen(truth.objects.size(), false);
    for (const Detection& d : frame.detections) {
      bool matched = false;
      for (std::size_t i = 0; i < truth.objects.size(); ++i) {
        const Detection want = DetectionOf(truth.objects[i], "ycb_ichores", table_from_camera);
        if (want.name == d.name && (want.position - d.position).norm() < 1e-6) {
          seen[i] = true, matched = true;
        }
      }
      if (!matched) ++false_positives;
    }
    for (bool s : seen) found += s;
    trials += truth.objects.size();
  }
  const double p_found = 0.75;
  EXPECT_NEAR(found / trials, p_found, 4.0 * std::sqrt(p_found * (1 - p_found) / trials));
  EXPECT_NEAR(false_positives / trials, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / trials));
}

TEST(SimulatedDetector, ObjectsNoDetectorKnowsAreNamed) {
  scene::Scene truth = Truth();
  scene::Object box = scene::MakeCustomObject("box_a", scene::Shape::Box(0.05, 0.05, 0.05));
  box.position = Eigen::Vector3d(-0.45, 0.3, 0.0);
  truth.objects.push_back(box);
  SimulatedDetectorOptions options;
  const SimulatedDetections detections = SimulateDetections(truth, options);
  ASSERT_EQ(detections.warnings.size(), 1u);
  EXPECT_THAT(detections.warnings[0], HasSubstr("box_a"));
  EXPECT_EQ(detections.frames[0].detections.size(), truth.objects.size() - 1);
}

TEST(SimulatedDetector, SeenObjectsKeepTheTruthsIdsFalseOnesTheirClass) {
  scene::Scene truth = Truth();
  truth.held = scene::MakeObject("017_orange", "017_orange");
  SimulatedDetectorOptions options;
  options.position_noise = 0.005;
  options.false_positive_rate = 1.0;  // one false detection per object
  options.seed = 3;
  const ImportedScene seen = SimulatedSource(truth, options).Load();
  for (const scene::Object& want : truth.objects) {
    const scene::Object* got = seen.scene.Find(want.id);
    ASSERT_NE(got, nullptr) << want.id;
    EXPECT_EQ(got->class_id, want.class_id);
    EXPECT_LT((got->FootprintCentroid() - want.FootprintCentroid()).norm(), 0.03) << want.id;
  }
  const std::vector<std::string> ids = seen.scene.ids();
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
  EXPECT_GT(ids.size(), truth.objects.size());
  ASSERT_TRUE(seen.scene.held.has_value());
  EXPECT_EQ(seen.scene.held->id, "017_orange");
}

TEST(SimulatedDetector, InvalidOptionsAreNamed) {
  struct Case {
    std::function<void(SimulatedDetectorOptions&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](SimulatedDetectorOptions& o) { o.position_noise = -0.01; }, "position_noise"},
      {[](SimulatedDetectorOptions& o) { o.yaw_noise = std::nan(""); }, "yaw_noise"},
      {[](SimulatedDetectorOptions& o) { o.height_noise = -1; }, "height_noise"},
      {[](SimulatedDetectorOptions& o) { o.miss_rate = 1.5; }, "miss_rate"},
      {[](SimulatedDetectorOptions& o) { o.false_positive_rate = -0.1; }, "false_positive_rate"},
      {[](SimulatedDetectorOptions& o) { o.confidence = 2; }, "confidence"},
      {[](SimulatedDetectorOptions& o) { o.frames = 0; }, "frames"},
      {[](SimulatedDetectorOptions& o) { o.model_set = "ycb"; }, "model_set"},
  };
  for (const Case& c : cases) {
    SimulatedDetectorOptions options;
    EXPECT_TRUE(options.IsValid(nullptr));
    c.edit(options);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_THAT(error, HasSubstr(c.message));
    EXPECT_THROW((void)SimulateDetections(Truth(), options), scene::InputError);
  }
}

}  // namespace
}  // namespace placewise::perception
