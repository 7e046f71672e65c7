#include <placewise/perception/rgbd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise::perception {
namespace {

scene::Object Box(const std::string& id, Eigen::Vector3d size, Eigen::Vector3d position,
                  const std::string& color) {
  scene::Object object =
      scene::MakeCustomObject(id, scene::Shape::Box(size.x(), size.y(), size.z()));
  object.position = position;
  object.color = color;
  return object;
}

// The pixel a table point falls in and the camera-frame depth of the point.
struct Seen {
  int index = 0;
  double depth = 0.0;
};
Seen PixelOf(const Camera& camera, const Eigen::Vector3d& p) {
  const Eigen::Vector2d px = Project(camera, {p}).front();
  const int u = static_cast<int>(std::lround(px.x()));
  const int v = static_cast<int>(std::lround(px.y()));
  return {v * camera.width + u, (camera.camera_to_table.inverse() * p).z()};
}

Eigen::Vector3i Rgb(const RgbdImage& image, int index) {
  return Eigen::Vector3i(image.rgb[3 * index], image.rgb[3 * index + 1], image.rgb[3 * index + 2]);
}

TEST(DefaultCamera, SeesTheWholeTableFromTheRobotsSide) {
  const scene::Table table{{0.9, 0.6}};
  const Camera camera = DefaultCamera(table);
  EXPECT_EQ(camera.width, 640);
  EXPECT_EQ(camera.height, 480);
  const Eigen::Vector3d position = camera.camera_to_table.translation();
  EXPECT_LT(position.x(), -0.3);
  EXPECT_NEAR(position.y(), 0.0, 1e-12);
  EXPECT_NEAR(position.z(), -position.x(), 1e-9);  // 45° down
  const Eigen::Vector3d axis = camera.camera_to_table.linear().col(2);
  EXPECT_NEAR(axis.z(), -std::sqrt(0.5), 1e-9);
  for (const double sx : {-0.45, 0.45}) {
    for (const double sy : {-0.3, 0.3}) {
      const Eigen::Vector2d px = Project(camera, {{sx, sy, 0.0}}).front();
      EXPECT_GE(px.x(), 0.0);
      EXPECT_LE(px.x(), 639.0);
      EXPECT_GE(px.y(), 0.0);
      EXPECT_LE(px.y(), 479.0);
    }
  }
  // The image's right is the table's −y (the camera faces +x).
  EXPECT_GT(Project(camera, {{0.0, -0.2, 0.0}}).front().x(), 320.0);
  EXPECT_THROW((void)DefaultCamera(table, 0, 480), scene::InputError);
}

TEST(RenderRgbd, AnEmptyTableIsAPlaneAtZeroOfTheTableColour) {
  scene::Scene scene;
  const Camera camera = DefaultCamera(scene.table, 160, 120);
  const RgbdOptions options;
  const RgbdImage image = RenderRgbd(scene, camera, options);
  const PointCloud cloud = CloudOf(image, camera, CloudFrame::kTable);
  ASSERT_GT(cloud.size(), 1000u);
  EXPECT_LT(cloud.points.row(2).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LE(cloud.points.row(0).cwiseAbs().maxCoeff(), 0.45 + 1e-4);
  EXPECT_LE(cloud.points.row(1).cwiseAbs().maxCoeff(), 0.3 + 1e-4);
  const Seen centre = PixelOf(camera, Eigen::Vector3d::Zero());
  EXPECT_EQ(Rgb(image, centre.index), options.table_rgb);
  // The corners of the image look past the table.
  EXPECT_EQ(image.depth_m[0], 0.0f);
  EXPECT_EQ(Rgb(image, 0), options.background_rgb);
}

TEST(RenderRgbd, DepthIsTheCameraZOfTheNearestSurface) {
  scene::Scene scene;
  scene.objects.push_back(Box("far", {0.1, 0.1, 0.05}, {0.15, 0.0, 0.0}, "blue"));
  const Camera camera = DefaultCamera(scene.table);
  const Eigen::Vector3d far_top(0.15, 0.0, 0.05);
  const Seen seen = PixelOf(camera, far_top);
  {
    const RgbdImage image = RenderRgbd(scene, camera);
    // The ray through the pixel centre meets the top within half a pixel of the point.
    EXPECT_NEAR(image.depth_m[seen.index], seen.depth, 0.003);
    const Eigen::Vector3i blue = scene::Catalog::Builtin().ColorRgb("blue");
    EXPECT_LT((Rgb(image, seen.index) - blue).cwiseAbs().maxCoeff(), 0.2 * 255);
    EXPECT_GT(Rgb(image, seen.index).z(), Rgb(image, seen.index).x());
  }
  // A tall red box between the camera and the blue one hides it: the nearest surface wins.
  scene.objects.push_back(Box("near", {0.1, 0.1, 0.3}, {-0.1, 0.0, 0.0}, "red"));
  const RgbdImage image = RenderRgbd(scene, camera);
  EXPECT_LT(image.depth_m[seen.index], seen.depth - 0.05);
  EXPECT_GT(Rgb(image, seen.index).x(), Rgb(image, seen.index).z());
}

TEST(RenderRgbd, RoundShapesHaveTheirSilhouettes) {
  scene::Scene scene;
  scene::Object apple = scene::MakeObject("013_apple", "013_apple");                    // ellipsoid
  scene::Object can = scene::MakeObject("005_tomato_soup_can", "005_tomato_soup_can");  // cylinder
  apple.position = {0.0, 0.15, 0.0};
  can.position = {0.0, -0.15, 0.0};
  scene.objects = {apple, can};
  const Camera camera = DefaultCamera(scene.table);
  const RgbdImage image = RenderRgbd(scene, camera);
  const PointCloud cloud = CloudOf(image, camera, CloudFrame::kTable);
  double apple_top = 0.0, can_top = 0.0;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3f p = cloud.points.col(i);
    const double r_apple = std::hypot(p.x() - 0.0, p.y() - 0.15);
    const double r_can = std::hypot(p.x() - 0.0, p.y() + 0.15);
    // Every point is on the table or inside an object's box.
    if (p.z() > 1e-4) {
      EXPECT_TRUE(r_apple < 0.0754 / 2 + 1e-3 || r_can < 0.068 / 2 + 1e-3) << p.transpose();
    }
    if (r_apple < 0.04) apple_top = std::max(apple_top, static_cast<double>(p.z()));
    if (r_can < 0.04) can_top = std::max(can_top, static_cast<double>(p.z()));
  }
  EXPECT_NEAR(apple_top, apple.height(), 0.002);
  EXPECT_NEAR(can_top, can.height(), 0.002);
}

TEST(RenderRgbd, MeshesAreThePrismsOfTheirFootprints) {
  // A square pyramid 0.1 m wide and 0.08 m high: its footprint's prism is a box.
  const std::string path =
      (std::filesystem::temp_directory_path() / "placewise_rgbd_pyramid.ply").string();
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 4\n"
                         "property list uchar int vertex_indices\nend_header\n"
                         "-0.05 -0.05 0\n0.05 -0.05 0\n0.05 0.05 0\n-0.05 0.05 0\n0 0 0.08\n"
                         "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n";
  scene::Scene scene;
  scene::Object pyramid = scene::MakeCustomObject("pyramid", scene::Shape::Mesh(path));
  std::filesystem::remove(path);
  pyramid.position = {0.1, 0.0, 0.0};
  scene.objects.push_back(pyramid);
  const Camera camera = DefaultCamera(scene.table);
  const RgbdImage image = RenderRgbd(scene, camera);
  const Seen corner = PixelOf(camera, {0.1 - 0.045, 0.045, 0.08});
  EXPECT_NEAR(image.depth_m[corner.index], corner.depth, 0.003);
}

TEST(RenderRgbd, WritesBopFiles) {
  const scene::Scene scene = scene::ReadSceneFile(PLACEWISE_SOURCE_DIR "/scenes/breakfast.json");
  const Camera camera = DefaultCamera(scene.table, 320, 240);
  const RgbdImage image = RenderRgbd(scene, camera);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "placewise_rgbd_test";
  std::filesystem::remove_all(dir);
  WriteRgbd(image, camera, dir.string());
  const cv::Mat rgb = cv::imread((dir / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread((dir / "depth.png").string(), cv::IMREAD_UNCHANGED);
  const Camera back = ReadBopCamera((dir / "scene_camera.json").string());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(depth.cols, 320);
  ASSERT_EQ(depth.rows, 240);
  const std::vector<std::uint16_t> raw = image.DepthRaw();
  int compared = 0;
  for (int i = 0; i < 320 * 240; i += 97) {
    const int v = i / 320, u = i % 320;
    EXPECT_EQ(depth.at<std::uint16_t>(v, u), raw[i]);
    if (image.depth_m[i] > 0.0f) {
      EXPECT_NEAR(depth.at<std::uint16_t>(v, u), image.depth_m[i] * 1000.0, 0.5);
      ++compared;
    }
    const cv::Vec3b bgr = rgb.at<cv::Vec3b>(v, u);
    EXPECT_EQ(bgr[2], image.rgb[3 * i]);
    EXPECT_EQ(bgr[0], image.rgb[3 * i + 2]);
  }
  EXPECT_GT(compared, 100);
  EXPECT_LT((back.camera_to_table.matrix() - camera.camera_to_table.matrix()).norm(), 1e-9);
  EXPECT_EQ(back.width, 320);
}

TEST(RenderRgbd, InvalidCameraIsAnError) {
  Camera camera;
  camera.fy = -1.0;
  EXPECT_THROW((void)RenderRgbd(scene::Scene(), camera), scene::InputError);
}

}  // namespace
}  // namespace placewise::perception
