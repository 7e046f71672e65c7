#include <placewise/perception/camera.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <placewise/scene/error.h>

namespace placewise::perception {
namespace {

using ::testing::HasSubstr;

// fx = 500, fy = 400, cx = 320, cy = 240; camera frame = table frame.
Camera SimpleCamera() {
  Camera camera;
  camera.fx = 500.0;
  camera.fy = 400.0;
  camera.cx = 320.0;
  camera.cy = 240.0;
  return camera;
}

// Looking straight down from 1 m above the table centre: image right = table +x, image down =
// table −y.
Camera TopDownCamera() {
  Camera camera = SimpleCamera();
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitX();
  r.col(1) = -Eigen::Vector3d::UnitY();
  r.col(2) = -Eigen::Vector3d::UnitZ();
  camera.camera_to_table.linear() = r;
  camera.camera_to_table.translation() = Eigen::Vector3d(0, 0, 1);
  return camera;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const scene::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Camera, ProjectsPinholeByHand) {
  // x/z = 0.05, y/z = -0.1: u = 320 + 500 * 0.05 = 345, v = 240 + 400 * -0.1 = 200.
  const auto px = Project(SimpleCamera(), {{0.1, -0.2, 2.0}, {0.0, 0.0, 1.0}});
  EXPECT_NEAR(px[0].x(), 345.0, 1e-9);
  EXPECT_NEAR(px[0].y(), 200.0, 1e-9);
  EXPECT_NEAR(px[1].x(), 320.0, 1e-9);
  EXPECT_NEAR(px[1].y(), 240.0, 1e-9);
}

TEST(Camera, ProjectsThroughItsPose) {
  // 1 m below the camera; table (0.1, 0.05) is 0.1 right and 0.05 up in the image.
  const auto px = Project(TopDownCamera(), {{0.0, 0.0, 0.0}, {0.1, 0.05, 0.0}, {0.1, 0.05, 0.5}});
  EXPECT_NEAR(px[0].x(), 320.0, 1e-9);
  EXPECT_NEAR(px[0].y(), 240.0, 1e-9);
  EXPECT_NEAR(px[1].x(), 320.0 + 500.0 * 0.1, 1e-9);
  EXPECT_NEAR(px[1].y(), 240.0 - 400.0 * 0.05, 1e-9);
  // Half as far away: twice the offset.
  EXPECT_NEAR(px[2].x(), 320.0 + 500.0 * 0.2, 1e-9);
  EXPECT_NEAR(px[2].y(), 240.0 - 400.0 * 0.1, 1e-9);
}

TEST(Camera, ProjectsWithDistortionByHand) {
  Camera camera = SimpleCamera();
  camera.distortion = {0.1, 0.01, 0.001, -0.002, 0.0};
  // x = 0.05, y = -0.1, r² = 0.0125; radial = 1 + 0.1 r² + 0.01 r⁴ = 1.0012515625.
  // x_d = x radial + 2 p1 x y + p2 (r² + 2x²) = 0.0500625781 - 0.00001 - 0.000035
  // y_d = y radial + p1 (r² + 2y²) + 2 p2 x y = -0.1001251563 + 0.0000325 + 0.00002
  const double xd = 0.05 * 1.0012515625 - 0.00001 - 0.000035;
  const double yd = -0.1 * 1.0012515625 + 0.0000325 + 0.00002;
  const auto px = Project(camera, {{0.1, -0.2, 2.0}});
  EXPECT_NEAR(px[0].x(), 320.0 + 500.0 * xd, 1e-6);
  EXPECT_NEAR(px[0].y(), 240.0 + 400.0 * yd, 1e-6);
  // And it differs from the undistorted pixel by more than the tolerance.
  EXPECT_GT(std::abs(px[0].x() - 345.0) + std::abs(px[0].y() - 200.0), 0.01);
}

TEST(Camera, PointBehindTheCameraHasNoPixel) {
  const auto px = Project(SimpleCamera(), {{0.0, 0.0, -1.0}, {0.0, 0.0, 0.0}});
  EXPECT_TRUE(std::isnan(px[0].x()));
  EXPECT_TRUE(std::isnan(px[1].y()));
}

// Every depth pixel back-projected and projected again lands on its own pixel centre, with and
// without distortion; pixels without depth are skipped.
void ExpectDepthRoundTrip(const Camera& camera) {
  std::vector<float> depth(static_cast<std::size_t>(camera.width * camera.height));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      depth[v * camera.width + u] = 0.8f + 0.001f * static_cast<float>(u + v);
    }
  }
  depth[5] = 0.0f;
  depth[6] = std::numeric_limits<float>::quiet_NaN();
  depth[7] = std::numeric_limits<float>::infinity();
  const PointCloud cloud = DepthToCloud(camera, depth, CloudFrame::kTable);
  ASSERT_EQ(cloud.size(), depth.size() - 3);
  EXPECT_TRUE((cloud.sensor_origin - camera.camera_to_table.translation()).norm() < 1e-12);
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    points.push_back(cloud.points.col(i).cast<double>());
  }
  const std::vector<Eigen::Vector2d> pixels = Project(camera, points);
  double worst = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (i >= 5 && i <= 7) continue;
    const Eigen::Vector2d want(static_cast<double>(i % camera.width),
                               static_cast<double>(i / camera.width));
    worst = std::max(worst, (pixels[n++] - want).norm());
  }
  EXPECT_LT(worst, 0.01);
  // The camera-frame depth of a point is the depth value.
  const PointCloud in_camera = DepthToCloud(camera, depth, CloudFrame::kCamera);
  EXPECT_NEAR(in_camera.points(2, 0), depth[0], 1e-6);
}

TEST(Camera, DepthToCloudAndBackLandsOnThePixel) {
  Camera camera = TopDownCamera();
  camera.width = 160;
  camera.height = 120;
  camera.cx = 80.0;
  camera.cy = 60.0;
  camera.fx = camera.fy = 150.0;
  ExpectDepthRoundTrip(camera);
  camera.distortion = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  ExpectDepthRoundTrip(camera);
}

TEST(Camera, RawDepthUsesTheDepthScale) {
  Camera camera = SimpleCamera();
  camera.width = 4;
  camera.height = 2;
  camera.depth_scale = 0.1;  // raw 15000 = 1500 mm
  std::vector<std::uint16_t> raw(8, 15000);
  raw[3] = 0;
  std::vector<std::uint8_t> rgb(24, 7);
  rgb[0] = 200;
  const PointCloud cloud = DepthToCloud(camera, raw, CloudFrame::kCamera, rgb);
  ASSERT_EQ(cloud.size(), 7u);
  ASSERT_TRUE(cloud.has_colors());
  EXPECT_NEAR(cloud.points(2, 0), 1.5, 1e-6);
  EXPECT_NEAR(cloud.points(0, 0), (0.0 - 320.0) / 500.0 * 1.5, 1e-5);
  EXPECT_EQ(cloud.colors(0, 0), 200);
  EXPECT_EQ(cloud.colors(1, 0), 7);
}

TEST(Camera, DepthOfTheWrongSizeIsAnError) {
  Camera camera = SimpleCamera();
  EXPECT_THAT(ErrorOf([&] {
                (void)DepthToCloud(camera, std::vector<float>(10, 1.0f), CloudFrame::kCamera);
              }),
              HasSubstr("depth image has 10 pixels"));
  camera.width = 2;
  camera.height = 1;
  EXPECT_THAT(ErrorOf([&] {
                (void)DepthToCloud(camera, std::vector<float>(2, 1.0f), CloudFrame::kCamera,
                                   std::vector<std::uint8_t>(3, 0));
              }),
              HasSubstr("colour image has 1 pixels"));
}

TEST(BopCamera, ReadsBopFields) {
  // YCB-Video's camera (BOP ycbv test scene), with a pose: world-to-camera rotation about x by
  // 180° and the table 1 m in front of the camera.
  const Camera camera = ParseBopCamera(R"({"0": {
      "cam_K": [1066.778, 0.0, 312.9869, 0.0, 1067.487, 241.3109, 0.0, 0.0, 1.0],
      "depth_scale": 0.1,
      "cam_R_w2c": [1, 0, 0, 0, -1, 0, 0, 0, -1], "cam_t_w2c": [0, 0, 1000]}})");
  EXPECT_DOUBLE_EQ(camera.fx, 1066.778);
  EXPECT_DOUBLE_EQ(camera.fy, 1067.487);
  EXPECT_DOUBLE_EQ(camera.cx, 312.9869);
  EXPECT_DOUBLE_EQ(camera.cy, 241.3109);
  EXPECT_DOUBLE_EQ(camera.depth_scale, 0.1);
  EXPECT_EQ(camera.width, 640);
  // The camera sits 1 m above the table origin looking down.
  EXPECT_LT((camera.camera_to_table.translation() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((camera.camera_to_table.linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ())
                .norm(),
            1e-12);
}

TEST(BopCamera, TakesTheSmallestImageIdOrTheOneAsked) {
  const std::string text = R"({"10": {"cam_K": [100, 0, 50, 0, 100, 50, 0, 0, 1]},
                               "2": {"cam_K": [200, 0, 50, 0, 200, 50, 0, 0, 1]}})";
  EXPECT_DOUBLE_EQ(ParseBopCamera(text).fx, 200.0);
  EXPECT_DOUBLE_EQ(ParseBopCamera(text, "10").fx, 100.0);
  EXPECT_THAT(ErrorOf([&] { (void)ParseBopCamera(text, "3"); }),
              HasSubstr("[\"3\"]: no such image (the file has 10 and 2)"));
}

TEST(BopCamera, WriteReadRoundTrip) {
  Camera camera = TopDownCamera();
  camera.width = 1280;
  camera.height = 960;
  camera.distortion = {-0.1, 0.02, 0.001, 0.002, -0.003};
  camera.depth_scale = 0.25;
  camera.camera_to_table = Eigen::Translation3d(0.3, -0.2, 0.9) *
                           Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.3, -1.0, 0.2).normalized());
  const std::string path =
      (std::filesystem::temp_directory_path() / "placewise_bop_camera_test.json").string();
  WriteBopCameraFile(camera, path, 7);
  const Camera back = ReadBopCamera(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, 1280);
  EXPECT_EQ(back.height, 960);
  EXPECT_LT((back.K() - camera.K()).norm(), 1e-9);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(back.distortion[i], camera.distortion[i]);
  EXPECT_DOUBLE_EQ(back.depth_scale, 0.25);
  EXPECT_LT((back.camera_to_table.matrix() - camera.camera_to_table.matrix()).norm(), 1e-9);
}

TEST(BopCamera, BadFieldsAreNamed) {
  const std::string k = R"("cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1])";
  auto parse = [](const std::string& text) {
    return ErrorOf([&] { (void)ParseBopCamera(text, "", "cam.json"); });
  };
  EXPECT_THAT(parse(R"({"0": {"depth_scale": 1}})"), HasSubstr("cam.json[\"0\"].cam_K: missing"));
  EXPECT_THAT(parse(R"({"0": {"cam_K": [500, 0, 320, 0, 500, 240, 0, 0]}})"),
              HasSubstr("cam_K: expected 9 numbers"));
  EXPECT_THAT(parse(R"({"0": {"cam_K": [500, 0, 320, 0, "a", 240, 0, 0, 1]}})"),
              HasSubstr("cam_K[4]: expected a number"));
  EXPECT_THAT(parse(R"({"0": {"cam_K": [500, 3, 320, 0, 500, 240, 0, 0, 1]}})"),
              HasSubstr("cam_K: expected [fx, 0, cx, 0, fy, cy, 0, 0, 1]"));
  EXPECT_THAT(parse(R"({"0": {"cam_K": [-500, 0, 320, 0, 500, 240, 0, 0, 1]}})"),
              HasSubstr("cam_K: focal lengths must be > 0"));
  EXPECT_THAT(parse(R"({"0": {)" + k + R"(, "depth_scale": -1}})"),
              HasSubstr("depth_scale: must be > 0"));
  EXPECT_THAT(parse(R"({"0": {)" + k + R"(, "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1]}})"),
              HasSubstr("cam_t_w2c: missing"));
  EXPECT_THAT(parse(R"({"0": {)" + k +
                    R"(, "cam_R_w2c": [1, 0, 0, 0, 2, 0, 0, 0, 1], "cam_t_w2c": [0, 0, 0]}})"),
              HasSubstr("cam_R_w2c: is not a rotation matrix"));
  EXPECT_THAT(parse(R"({"0": {)" + k + R"(, "cam_t_w2c": [0, 0]}})"),
              HasSubstr("cam_R_w2c: missing"));
  EXPECT_THAT(parse(R"({"0": {)" + k + R"(, "width": -3}})"),
              HasSubstr("width: expected a positive whole number"));
  EXPECT_THAT(parse(R"({"0": {)" + k + R"(, "dist_coeffs": [0, 0, 0]}})"),
              HasSubstr("dist_coeffs: expected 5 numbers"));
  EXPECT_THAT(parse(R"({"0": {"cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1)"),
              HasSubstr("malformed camera JSON"));
  EXPECT_THAT(parse("[]"), HasSubstr("cam.json: expected an object of images"));
  EXPECT_THAT(ErrorOf([] { (void)ReadBopCamera("/nonexistent/scene_camera.json"); }),
              HasSubstr("cannot open '/nonexistent/scene_camera.json'"));
}

TEST(Camera, ValidateNamesTheField) {
  Camera camera;
  camera.fx = 0.0;
  EXPECT_THAT(ErrorOf([&] { camera.Validate(); }), HasSubstr("camera.fx"));
  camera = Camera();
  camera.width = 0;
  EXPECT_THAT(ErrorOf([&] { camera.Validate(); }), HasSubstr("camera.size"));
  camera = Camera();
  camera.camera_to_table.linear() *= 2.0;
  EXPECT_THAT(ErrorOf([&] { camera.Validate(); }), HasSubstr("camera.pose"));
}

}  // namespace
}  // namespace placewise::perception
