#include <placewise/perception/detections.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "tests/perception/source_contract.h"

namespace placewise::perception {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// The hand-computed case. A camera pitched 45° down (s = sin 45° = cos 45° = √½), image x to the
// right, y down, z forward. In the camera frame the table's axes are
//   X (away from the camera, level)  = cos45 z_c − sin45 y_c = (0, −s, s)
//   Z (up)                           = −sin45 z_c − cos45 y_c = (0, −s, −s)
//   Y = Z × X = (−s·s − s·s, 0, 0)   = (−1, 0, 0)   (the camera's left)
// The table, 0.8 m along X and 0.6 m along Y, has its centre at O = (0.1, 0, 1) (a little right
// of the optical axis). Corners O ± 0.4 X ± 0.3 Y:
//   left_back  = (0.1 − 0.3, −0.4s, 1 + 0.4s) = (−0.2, −0.28284, 1.28284)
//   right_back = (0.1 + 0.3, −0.4s, 1 + 0.4s) = ( 0.4, −0.28284, 1.28284)
//   left_front = (−0.2, 0.28284, 0.71716),  right_front = (0.4, 0.28284, 0.71716)
// Expected table_from_camera: rows X, Y, Z, and t = −R O = −(X·O, Y·O, Z·O) = −(s, −0.1, −s)
// = (−s, 0.1, s): the camera sits 0.707 m behind the front-back middle, 0.1 m to the table's left
// (+y) and 0.707 m above the top.
const double s = std::sqrt(0.5);
const Eigen::Vector3d kX(0, -s, s), kY(-1, 0, 0), kZ(0, -s, -s), kO(0.1, 0, 1);

TableCorners HandCorners() {
  TableCorners k;
  k.left_back = kO + 0.4 * kX + 0.3 * kY;
  k.right_back = kO + 0.4 * kX - 0.3 * kY;
  k.left_front = kO - 0.4 * kX + 0.3 * kY;
  k.right_front = kO - 0.4 * kX - 0.3 * kY;
  return k;
}

json Vec(const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; }

json CornersJson(const TableCorners& k) {
  return {{"left_back", Vec(k.left_back)},
          {"right_back", Vec(k.right_back)},
          {"left_front", Vec(k.left_front)},
          {"right_front", Vec(k.right_front)}};
}

// A ycbv mug standing at table (0.1, −0.05) with yaw 0: its model frame is the table's, so its
// orientation in the camera frame is the matrix with columns X, Y, Z. The ycbv mug box is
// bbox_min (−0.0585, −0.0465, −0.0407), size (0.117, 0.0931, 0.0814): the model origin is the
// box centre but for 0.00005 along y, 0.0407 above the table top.
json MugDetection() {
  Eigen::Matrix3d r;
  r << kX, kY, kZ;
  const Eigen::Quaterniond q(r);
  return {{"name", "025_mug"},
          {"position", Vec(kO + 0.1 * kX - 0.05 * kY + 0.0407 * kZ)},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}},
          {"confidence", 0.9}};
}

json HandDocument() {
  return {{"frame", "camera"},
          {"model_set", "ycbv"},
          {"table_corners", CornersJson(HandCorners())},
          {"detections", json::array({MugDetection()})}};
}

TEST(TableFrame, HandComputedTiltedCamera) {
  const TableFrame frame = TableFrameFromCorners(HandCorners());
  const Eigen::Matrix3d r = frame.table_from_camera.linear();
  EXPECT_TRUE(r.row(0).transpose().isApprox(kX, 1e-12)) << r;
  EXPECT_TRUE(r.row(1).transpose().isApprox(kY, 1e-12)) << r;
  EXPECT_TRUE(r.row(2).transpose().isApprox(kZ, 1e-12)) << r;
  EXPECT_TRUE(frame.table_from_camera.translation().isApprox(Eigen::Vector3d(-s, 0.1, s), 1e-12))
      << frame.table_from_camera.translation().transpose();
  EXPECT_NEAR(frame.size.x(), 0.8, 1e-12);
  EXPECT_NEAR(frame.size.y(), 0.6, 1e-12);
  // The camera itself: behind, left, above.
  const Eigen::Vector3d camera = frame.table_from_camera * Eigen::Vector3d::Zero();
  EXPECT_NEAR(camera.x(), -s, 1e-12);
  EXPECT_NEAR(camera.z(), s, 1e-12);
}

TEST(TableFrame, NormalTowardsTheCameraWhicheverWayTheFitTurns) {
  // The corners moved behind the camera and mirrored, as a camera under a glass table would see
  // them: the fitted plane's normal is still turned to point at the camera.
  TableCorners k = HandCorners();
  const Eigen::Vector3d lift(0, 0, -3.0);  // moves the table behind the camera
  k.left_back += lift, k.right_back += lift, k.left_front += lift, k.right_front += lift;
  std::swap(k.left_back, k.right_back);
  std::swap(k.left_front, k.right_front);
  const TableFrame frame = TableFrameFromCorners(k);
  const Eigen::Vector3d centroid =
      0.25 * (k.left_back + k.right_back + k.left_front + k.right_front);
  const Eigen::Vector3d normal = frame.table_from_camera.linear().row(2).transpose();
  EXPECT_GT(normal.dot(-centroid), 0.0);
}

TEST(Detections, UprightMugHandComputed) {
  const DetectionFrame frame = ParseDetections(HandDocument().dump());
  const ImportedScene imported = SceneFromDetections({&frame, 1});
  ASSERT_EQ(imported.scene.objects.size(), 1u);
  const scene::Object& mug = imported.scene.objects[0];
  EXPECT_EQ(mug.id, "025_mug");
  EXPECT_EQ(mug.class_id, "025_mug");
  EXPECT_FALSE(mug.lying);
  // Bottom centre: the box centre (0.1, −0.05 + 0.00005, 0.0407) less half the height 0.0407.
  EXPECT_NEAR(mug.position.x(), 0.1, 1e-9);
  EXPECT_NEAR(mug.position.y(), -0.04995, 1e-9);
  EXPECT_NEAR(mug.position.z(), 0.0, 1e-9);
  EXPECT_NEAR(mug.yaw, 0.0, 1e-9);
  EXPECT_NEAR(imported.scene.table.size.x(), 0.8, 1e-12);
  EXPECT_TRUE(imported.scene.imported_from.has_value());
  EXPECT_TRUE(imported.warnings.empty()) << imported.warnings.front();
}

TEST(Detections, DesignExampleParses) {
  const DetectionFrame frame = ParseDetections(R"({ "frame": "camera",
    "model_set": "ycb_ichores",
    "table_corners": { "left_back": [-0.49, 0.19, 2.04], "right_back": [0.45, 0.18, 1.97],
                       "left_front": [-0.42, 0.24, 0.96], "right_front": [0.45, 0.31, 1.00] },
    "detections": [ { "name": "029_plate", "position": [0.07, 0.35, 1.45],
                      "orientation": [0.66, 0.35, -0.31, 0.58], "confidence": 0.94 } ] })");
  ASSERT_EQ(frame.detections.size(), 1u);
  EXPECT_NEAR(frame.detections[0].orientation.norm(), 1.0, 1e-12);  // normalised
  const TableFrame table = TableFrameOf(frame);
  // Mean edge lengths: left |(−0.07, −0.05, 1.08)| = 1.08342 and right |(0, −0.13, 0.97)| =
  // 0.97867 along x; back |(0.94, −0.01, −0.07)| = 0.94266, front |(0.87, 0.07, 0.04)| = 0.87373.
  EXPECT_NEAR(table.size.x(), 0.5 * (1.08342 + 0.97867), 1e-5);
  EXPECT_NEAR(table.size.y(), 0.5 * (0.94266 + 0.87373), 1e-5);
  EXPECT_NEAR((table.table_from_camera * Eigen::Vector3d(-0.0025, 0.23, 1.4925)).norm(), 0.0,
              1e-12);  // the corners' centroid is the origin
}

TEST(Detections, CameraPoseGivesTheSameScene) {
  json document = HandDocument();
  document.erase("table_corners");
  const TableFrame expected = TableFrameFromCorners(HandCorners());
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    const Eigen::Vector4d row = expected.table_from_camera.matrix().row(r);
    rows.push_back({row[0], row[1], row[2], row[3]});
  }
  document["camera_pose"] = rows;
  document["table_size"] = {0.8, 0.6};
  const DetectionFrame by_pose = ParseDetections(document.dump());
  const DetectionFrame by_corners = ParseDetections(HandDocument().dump());
  ASSERT_TRUE(by_pose.camera_pose.has_value());
  const ImportedScene a = SceneFromDetections({&by_pose, 1});
  const ImportedScene b = SceneFromDetections({&by_corners, 1});
  ASSERT_EQ(a.scene.objects.size(), 1u);
  EXPECT_LT((a.scene.objects[0].position - b.scene.objects[0].position).norm(), 1e-9);
  EXPECT_NEAR(a.scene.objects[0].yaw, b.scene.objects[0].yaw, 1e-9);
  EXPECT_TRUE(a.scene.table.size.isApprox(b.scene.table.size, 1e-12));
}

// A table seen straight from above, 1 m up: table x = camera −y, y = camera −x, z = camera −z.
// Then the camera's pose is a rotation by π about the table's... simply: camera_from_table maps
// table (x, y, z) to camera (−y, −x, 1 − z).
Eigen::Isometry3d TopCamera() {
  Eigen::Isometry3d table_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  table_from_camera.linear() = r;
  table_from_camera.translation() = Eigen::Vector3d(0, 0, 1);
  return table_from_camera;
}

DetectionFrame TopFrame(std::vector<Detection> detections) {
  DetectionFrame frame;
  frame.model_set = "ycb_ichores";
  frame.camera_pose = TableFrame{TopCamera(), Eigen::Vector2d(0.9, 0.6)};
  frame.detections = std::move(detections);
  return frame;
}

// A detection of `class_id` whose model-box centre is at table `center`, model rotation
// `rotation` (table frame).
Detection At(const std::string& class_id, const Eigen::Vector3d& center,
             const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
             double confidence = 0.9) {
  const scene::ModelFrame& model =
      scene::Catalog::Builtin().Find(class_id)->model_frames.at("ycb_ichores");
  const Eigen::Isometry3d camera_from_table = TopCamera().inverse();
  Detection d;
  d.name = class_id;
  d.position = camera_from_table * (center - rotation * (model.bbox_min + 0.5 * model.size));
  d.orientation = Eigen::Quaterniond(camera_from_table.linear() * rotation);
  d.confidence = confidence;
  return d;
}

double HalfHeight(const std::string& class_id) {
  return 0.5 * scene::Catalog::Builtin().Find(class_id)->model_frames.at("ycb_ichores").size.z();
}

TEST(Detections, ObjectOnItsSideKeepsThatFootprint) {
  // The cracker box (ycb_ichores 0.0718 x 0.164 x 0.2134) lying on its broad face: its model x
  // points up. Rotation about y by −90°: model x → table z, model z → table −x... pick the one
  // that keeps the box right-handed: R = Ry(−π/2) maps x → (0, 0, 1), y → y, z → (−1, 0, 0).
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ASSERT_TRUE((r * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitZ()));
  const DetectionFrame frame =
      TopFrame({At("003_cracker_box", Eigen::Vector3d(0.1, 0.05, 0.0718 / 2), r)});
  const ImportedScene imported = SceneFromDetections({&frame, 1});
  ASSERT_EQ(imported.scene.objects.size(), 1u);
  const scene::Object& box = imported.scene.objects[0];
  EXPECT_EQ(box.class_id, "003_cracker_box");
  EXPECT_TRUE(box.lying);
  // Resting frame: up = model x; its x = model y (0.164), its y = model z (0.2134), height 0.0718.
  EXPECT_NEAR(box.shape.size.x(), 0.164, 1e-9);
  EXPECT_NEAR(box.shape.size.y(), 0.2134, 1e-9);
  EXPECT_NEAR(box.height(), 0.0718, 1e-6);
  EXPECT_NEAR(box.position.z(), 0.0, 1e-9);
  EXPECT_NEAR(box.FootprintCentroid().x(), 0.1, 1e-9);
  EXPECT_NEAR(box.FootprintCentroid().y(), 0.05, 1e-9);
  // Model y stays along table y: the resting x (model y) points along +y, yaw π/2.
  EXPECT_NEAR(box.yaw, M_PI / 2, 1e-9);
  // Its footprint is the lying box's: 0.164 along y, 0.2134 along x.
  const scene::Box2 extent = scene::BoundingBox(box.Footprint());
  EXPECT_NEAR((extent.max - extent.min).x(), 0.2134, 2e-3);
  EXPECT_NEAR((extent.max - extent.min).y(), 0.164, 2e-3);
  // Written and read back, it still lies so.
  const scene::Scene again = scene::ParseScene(scene::WriteScene(imported.scene));
  ASSERT_TRUE(again.objects[0].lying);
  EXPECT_EQ(again.objects[0].shape, box.shape);
  EXPECT_FALSE(again.objects[0].is_container());
}

TEST(Detections, ConfidenceThresholdDropsObjects) {
  const DetectionFrame frame = TopFrame(
      {At("013_apple", {0.2, 0.1, HalfHeight("013_apple")}, Eigen::Matrix3d::Identity(), 0.4),
       At("017_orange", {-0.2, 0.1, HalfHeight("017_orange")}, Eigen::Matrix3d::Identity(), 0.8)});
  const ImportedScene kept = SceneFromDetections({&frame, 1});
  ASSERT_EQ(kept.scene.objects.size(), 1u);
  EXPECT_EQ(kept.scene.objects[0].id, "017_orange");
  ASSERT_FALSE(kept.warnings.empty());
  EXPECT_THAT(kept.warnings[0], HasSubstr("013_apple (0.4)"));
  DetectionOptions lenient;
  lenient.min_confidence = 0.3;
  EXPECT_EQ(SceneFromDetections({&frame, 1}, lenient).scene.objects.size(), 2u);
  DetectionOptions strict;
  strict.min_confidence = 0.9;
  EXPECT_EQ(SceneFromDetections({&frame, 1}, strict).scene.objects.size(), 0u);
  DetectionOptions invalid;
  invalid.min_confidence = 1.5;
  EXPECT_THROW((void)SceneFromDetections({&frame, 1}, invalid), scene::InputError);
}

TEST(Detections, FramesMergeByClassWithinThreeCentimetres) {
  const double ha = HalfHeight("013_apple");
  const double hb = HalfHeight("011_banana");
  const double hp = HalfHeight("029_plate");
  const std::vector<DetectionFrame> frames = {
      TopFrame({At("013_apple", {0.20, 0.10, ha}), At("011_banana", {-0.2, -0.1, hb})}),
      // The same apple 2 cm further along x, a plate only this frame saw.
      TopFrame({At("013_apple", {0.22, 0.10, ha}), At("029_plate", {-0.1, 0.15, hp})}),
  };
  const ImportedScene merged = SceneFromDetections(frames);
  ASSERT_EQ(merged.scene.objects.size(), 3u) << scene::WriteScene(merged.scene);
  const scene::Object* apple = merged.scene.Find("013_apple");
  ASSERT_NE(apple, nullptr);
  EXPECT_NEAR(apple->FootprintCentroid().x(), 0.21, 1e-3);  // averaged
  EXPECT_NE(merged.scene.Find("011_banana"), nullptr);
  EXPECT_NE(merged.scene.Find("029_plate"), nullptr);

  // 4 cm apart: two apples, with unique ids.
  const std::vector<DetectionFrame> apart = {TopFrame({At("013_apple", {0.20, 0.10, ha})}),
                                             TopFrame({At("013_apple", {0.24, 0.10, ha})})};
  const ImportedScene two = SceneFromDetections(apart);
  ASSERT_EQ(two.scene.objects.size(), 2u);
  EXPECT_EQ(two.scene.objects[0].id, "013_apple");
  EXPECT_EQ(two.scene.objects[1].id, "013_apple_2");
  EXPECT_EQ(two.scene.objects[1].class_id, "013_apple");

  // Different classes at one place are not merged.
  const std::vector<DetectionFrame> classes = {TopFrame({At("013_apple", {0.2, 0.1, ha})}),
                                               TopFrame({At("017_orange", {0.2, 0.1, ha})})};
  EXPECT_EQ(SceneFromDetections(classes).scene.objects.size(), 2u);
}

TEST(Detections, FramesAverageRotations) {
  const double ha = HalfHeight("013_apple");
  auto yawed = [](double yaw) {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  const std::vector<DetectionFrame> frames = {
      TopFrame({At("011_banana", {0.2, 0.1, ha}, yawed(0.2))}),
      TopFrame({At("011_banana", {0.2, 0.1, ha}, yawed(0.4))})};
  const ImportedScene merged = SceneFromDetections(frames);
  ASSERT_EQ(merged.scene.objects.size(), 1u);
  EXPECT_NEAR(merged.scene.objects[0].yaw, 0.3, 1e-9);
}

TEST(Detections, TheSourceRecoversItsScene) {
  const scene::Scene truth = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "013_apple", "position": [0.2, 0.1, 0.0]},
                {"id": "017_orange", "position": [-0.2, 0.1, 0.0]}], "held": null})");
  std::vector<Detection> detections;
  for (const scene::Object& o : truth.objects) {
    const Eigen::Vector2d c = o.FootprintCentroid();
    detections.push_back(At(o.class_id, {c.x(), c.y(), HalfHeight(o.class_id)}));
  }
  const DetectionSource source({TopFrame(detections)}, "two fruits");
  EXPECT_EQ(source.Describe(), "two fruits");
  testing::ExpectSourceRecovers(source, truth, 0.001);
}

TEST(Detections, UpsideDownAndTiltedAreNamed) {
  const double ha = HalfHeight("024_bowl");
  const Eigen::Matrix3d flipped =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d tilted =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const DetectionFrame frame =
      TopFrame({At("024_bowl", {0.2, 0.1, ha}, flipped),
                At("013_apple", {-0.2, 0.1, HalfHeight("013_apple")}, tilted)});
  const ImportedScene imported = SceneFromDetections({&frame, 1});
  ASSERT_EQ(imported.scene.objects.size(), 2u);
  std::string all;
  for (const std::string& w : imported.warnings) all += w + "\n";
  EXPECT_THAT(all, HasSubstr("024_bowl lies upside down"));
  EXPECT_THAT(all, HasSubstr("013_apple is tilted by 0.5 rad"));
}

TEST(Detections, FramesFromTwoCamerasMerge) {
  // The same apple seen by the top camera and, through the corners, by the tilted one of the
  // hand-computed case (whose table is 0.8 x 0.6): one apple, the mean table size.
  const double ha = HalfHeight("013_apple");
  DetectionFrame top = TopFrame({At("013_apple", {0.1, -0.05, ha})});
  top.camera_pose->size = Eigen::Vector2d(0.8, 0.6);
  DetectionFrame tilted;
  tilted.model_set = "ycb_ichores";
  tilted.corners = HandCorners();
  const Eigen::Isometry3d camera_from_table =
      TableFrameFromCorners(HandCorners()).table_from_camera.inverse();
  const scene::ModelFrame& model =
      scene::Catalog::Builtin().Find("013_apple")->model_frames.at("ycb_ichores");
  Detection d;
  d.name = "013_apple";
  d.position =
      camera_from_table * (Eigen::Vector3d(0.11, -0.05, ha) - (model.bbox_min + 0.5 * model.size));
  d.orientation = Eigen::Quaterniond(camera_from_table.linear());
  d.confidence = 0.8;
  tilted.detections.push_back(d);
  const std::vector<DetectionFrame> frames = {top, tilted};
  const ImportedScene merged = SceneFromDetections(frames);
  ASSERT_EQ(merged.scene.objects.size(), 1u);
  EXPECT_NEAR(merged.scene.objects[0].FootprintCentroid().x(), 0.105, 1e-3);
  EXPECT_NEAR(merged.scene.table.size.x(), 0.8, 1e-9);
}

TEST(Detections, TheSourceReadsFiles) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("placewise_detections_" + std::to_string(::getpid()) + ".json"))
                               .string();
  std::ofstream(path) << HandDocument().dump();
  const DetectionSource source({path, path});
  EXPECT_THAT(source.Describe(), HasSubstr("(2 frames)"));
  const ImportedScene imported = source.Load();
  ASSERT_EQ(imported.scene.objects.size(), 1u);  // the same mug twice is one mug
  EXPECT_EQ(imported.scene.imported_from, source.Describe());
  std::filesystem::remove(path);
}

TEST(Detections, WriteParsesBack) {
  const DetectionFrame frame = ParseDetections(HandDocument().dump());
  const DetectionFrame again = ParseDetections(WriteDetections(frame));
  ASSERT_EQ(again.detections.size(), 1u);
  EXPECT_EQ(again.detections[0].name, "025_mug");
  EXPECT_TRUE(again.detections[0].position.isApprox(frame.detections[0].position, 1e-15));
  EXPECT_TRUE(again.corners->left_back.isApprox(frame.corners->left_back, 1e-15));
  const DetectionFrame posed = TopFrame({At("013_apple", {0.2, 0.1, 0.03})});
  const DetectionFrame posed_again = ParseDetections(WriteDetections(posed));
  ASSERT_TRUE(posed_again.camera_pose.has_value());
  EXPECT_TRUE(posed_again.camera_pose->table_from_camera.isApprox(TopCamera(), 1e-12));
}

struct BadCase {
  std::string name;
  std::function<void(json&)> edit;
  std::string field;    // the field the message names
  std::string message;  // a part of the message
};

class BadDetections : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadDetections, IsAnInputErrorNamingTheField) {
  json document = HandDocument();
  GetParam().edit(document);
  try {
    (void)ParseDetections(document.dump());
    FAIL() << "accepted: " << document.dump();
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), GetParam().field) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}

void Swap(json& d, const char* a, const char* b) {
  std::swap(d["table_corners"][a], d["table_corners"][b]);
}

INSTANTIATE_TEST_SUITE_P(
    Detections, BadDetections,
    ::testing::Values(
        BadCase{"UnknownName", [](json& d) { d["detections"][0]["name"] = "025_mugg"; },
                "detections[0].name", "did you mean \"025_mug\""},
        BadCase{"NameNotInTheModelSet", [](json& d) { d["detections"][0]["name"] = "013_apple"; },
                "detections[0].name", "unknown object '013_apple' for model set ycbv"},
        BadCase{"UnknownModelSet", [](json& d) { d["model_set"] = "ycb_ichore"; }, "model_set",
                "unknown model set"},
        BadCase{"MissingModelSet", [](json& d) { d.erase("model_set"); }, "model_set", "missing"},
        BadCase{"MissingFrame", [](json& d) { d.erase("frame"); }, "frame", "missing"},
        BadCase{"WorldFrame", [](json& d) { d["frame"] = "world"; }, "frame",
                "expected \"camera\""},
        BadCase{"MissingDetections", [](json& d) { d.erase("detections"); }, "detections",
                "missing"},
        BadCase{"MissingPosition", [](json& d) { d["detections"][0].erase("position"); },
                "detections[0].position", "missing"},
        BadCase{"MissingOrientation", [](json& d) { d["detections"][0].erase("orientation"); },
                "detections[0].orientation", "missing"},
        BadCase{"MissingConfidence", [](json& d) { d["detections"][0].erase("confidence"); },
                "detections[0].confidence", "missing"},
        BadCase{"MissingName", [](json& d) { d["detections"][0].erase("name"); },
                "detections[0].name", "missing"},
        BadCase{"UnknownField", [](json& d) { d["detections"][0]["score"] = 0.5; },
                "detections[0].score", "unknown field"},
        BadCase{"PositionNotANumber", [](json& d) { d["detections"][0]["position"][1] = "x"; },
                "detections[0].position[1]", "expected a number"},
        BadCase{"QuaternionOfLengthZero",
                [](json& d) {
                  d["detections"][0]["orientation"] = {0, 0, 0, 0};
                },
                "detections[0].orientation", "length 0"},
        BadCase{"QuaternionNotUnit",
                [](json& d) {
                  d["detections"][0]["orientation"] = {0, 0, 0, 2};
                },
                "detections[0].orientation", "not a unit quaternion"},
        BadCase{"QuaternionThreeNumbers",
                [](json& d) {
                  d["detections"][0]["orientation"] = {0, 0, 1};
                },
                "detections[0].orientation", "4 numbers"},
        BadCase{"ConfidenceAboveOne", [](json& d) { d["detections"][0]["confidence"] = 1.5; },
                "detections[0].confidence", "[0, 1]"},
        BadCase{"MissingCorner", [](json& d) { d["table_corners"].erase("left_front"); },
                "table_corners.left_front", "missing"},
        BadCase{
            "DuplicateCorners",
            [](json& d) { d["table_corners"]["right_front"] = d["table_corners"]["left_front"]; },
            "table_corners", "four distinct corners"},
        BadCase{"CollinearCorners",
                [](json& d) {
                  d["table_corners"] = {{"left_back", {0, 0, 1}},
                                        {"right_back", {0.3, 0, 1}},
                                        {"right_front", {0.6, 0, 1}},
                                        {"left_front", {0.9, 0, 1}}};
                },
                "table_corners", "one line"},
        BadCase{"ThreeCornersInALine",
                [](json& d) {
                  // left_front halfway between right_front and left_back: a triangle.
                  d["table_corners"] = {{"left_back", {-0.4, 0.3, 2}},
                                        {"right_back", {0.4, 0.3, 2}},
                                        {"right_front", {0.4, 0.3, 1}},
                                        {"left_front", {0, 0.3, 1.5}}};
                },
                "table_corners", "one line"},
        BadCase{"SelfIntersecting", [](json& d) { Swap(d, "left_front", "right_front"); },
                "table_corners", "crosses itself"},
        BadCase{"LeftAndRightSwapped",
                [](json& d) {
                  Swap(d, "left_front", "right_front");
                  Swap(d, "left_back", "right_back");
                },
                "table_corners", "left and right are swapped"},
        BadCase{"NotPlanar",
                [](json& d) {
                  // 0.2 m off the others' plane: the fit leaves each corner 0.05 m off it, more
                  // than 5 % of the 0.7 m mean size (0.035 m).
                  Eigen::Vector3d p = HandCorners().left_back + 0.2 * kZ;
                  d["table_corners"]["left_back"] = Vec(p);
                },
                "table_corners", "not in one plane"},
        BadCase{"CornersAndPose", [](json& d) { d["camera_pose"] = json::array(); }, "camera_pose",
                "exactly one of"},
        BadCase{"NeitherCornersNorPose", [](json& d) { d.erase("table_corners"); }, "table_corners",
                "exactly one of"},
        BadCase{"PoseNotARotation",
                [](json& d) {
                  d.erase("table_corners");
                  d["camera_pose"] = {{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
                  d["table_size"] = {0.9, 0.6};
                },
                "camera_pose", "not a rotation"},
        BadCase{"PoseWithoutTableSize",
                [](json& d) {
                  d.erase("table_corners");
                  d["camera_pose"] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
                },
                "table_size", "missing"},
        BadCase{"PoseBadLastRow",
                [](json& d) {
                  d.erase("table_corners");
                  d["camera_pose"] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 1, 1}};
                  d["table_size"] = {0.9, 0.6};
                },
                "camera_pose[3]", "[0, 0, 0, 1]"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(Detections, NanAndOverflowAreErrors) {
  json document = HandDocument();
  document["detections"][0]["confidence"] = 0.123456;
  const std::string text = document.dump();
  // JSON has no NaN: a detector that prints one writes an invalid document.
  std::string with_nan = text;
  with_nan.replace(with_nan.find("0.123456"), 8, "NaN");
  EXPECT_THROW((void)ParseDetections(with_nan), scene::InputError);
  std::string huge = text;
  huge.replace(huge.find("0.123456"), 8, "1e999");
  try {
    (void)ParseDetections(huge);
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), "detections[0].confidence");
  }
  TableCorners corners = HandCorners();
  corners.right_back.x() = std::nan("");
  EXPECT_THROW((void)TableFrameFromCorners(corners), scene::InputError);
}

TEST(Detections, FloatingFarAboveTheTableIsAnError) {
  const DetectionFrame frame = TopFrame({At("013_apple", {0.2, 0.1, 0.3})});
  try {
    (void)SceneFromDetections({&frame, 1});
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("013_apple"));
    EXPECT_THAT(e.what(), HasSubstr("above the table"));
  }
}

TEST(Detections, OffTheTableIsDroppedWithAWarning) {
  const DetectionFrame frame = TopFrame({At("013_apple", {0.7, 0.1, HalfHeight("013_apple")})});
  const ImportedScene imported = SceneFromDetections({&frame, 1});
  EXPECT_TRUE(imported.scene.objects.empty());
  ASSERT_EQ(imported.warnings.size(), 1u);
  EXPECT_THAT(imported.warnings[0], HasSubstr("off the table"));
}

TEST(Detections, ReadingAFileNamesIt) {
  try {
    (void)ReadDetectionsFile("/nonexistent/D.json");
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/D.json"));
  }
}

}  // namespace
}  // namespace placewise::perception
