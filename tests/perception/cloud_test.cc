#include <placewise/perception/cloud.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <placewise/perception/rgbd.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "tests/perception/source_contract.h"
#include "tests/support/random_scenes.h"

namespace placewise::perception {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

scene::Scene Breakfast() {
  return scene::ReadSceneFile(PLACEWISE_SOURCE_DIR "/scenes/breakfast.json");
}

// What the default camera sees of the scene, in the camera's frame (as a sensor reports it).
PointCloud CameraCloud(const scene::Scene& scene, int width = 640, int height = 480) {
  const Camera camera = DefaultCamera(scene.table, width, height);
  return CloudOf(RenderRgbd(scene, camera), camera, CloudFrame::kCamera);
}

// A camera on the other side of the table (+x), looking back at the robot's side.
Camera OppositeCamera(const scene::Table& table) {
  Camera camera = DefaultCamera(table);
  const Eigen::Isometry3d half_turn(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  camera.camera_to_table = half_turn * camera.camera_to_table;
  return camera;
}

PointCloud Merged(const PointCloud& a, const PointCloud& b) {
  PointCloud out;
  out.points.resize(3, a.points.cols() + b.points.cols());
  out.points << a.points, b.points;
  out.colors.resize(3, a.colors.cols() + b.colors.cols());
  out.colors << a.colors, b.colors;
  return out;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const scene::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("placewise_cloud_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST(CloudSource, RecoversBreakfastFromOneRenderedView) {
  const scene::Scene truth = Breakfast();
  const CloudSource source(CameraCloud(truth));
  testing::ExpectSourceRecovers(source, truth, 0.01);
}

TEST(CloudSource, RecoversBreakfastWithoutColoursBySizeAlone) {
  scene::Scene truth = Breakfast();
  // Without colour an apple is an orange: the catalog's boxes differ by 3 mm.
  std::erase_if(truth.objects, [](const scene::Object& o) { return o.id == "013_apple"; });
  PointCloud cloud = CameraCloud(truth);
  cloud.colors.resize(3, 0);
  testing::ExpectSourceRecovers(CloudSource(cloud), truth, 0.01);
}

TEST(CloudSource, ReportsClassScoresAndMeasurements) {
  const scene::Scene truth = Breakfast();
  const CloudScene analysed = AnalyseCloud(CameraCloud(truth));
  ASSERT_EQ(analysed.clusters.size(), truth.objects.size());
  EXPECT_TRUE(analysed.imported.warnings.empty()) << analysed.imported.warnings.front();
  for (const ClusterReport& cluster : analysed.clusters) {
    SCOPED_TRACE(cluster.id);
    EXPECT_EQ(cluster.class_id, cluster.best_class);
    EXPECT_GE(cluster.score, CloudOptions().min_score);
    EXPECT_LE(cluster.score, 1.0);
    ASSERT_TRUE(cluster.rgb.has_value());
    const scene::Object* object = truth.Find(cluster.class_id);
    ASSERT_NE(object, nullptr);
    EXPECT_NEAR(cluster.height, object->height(), 0.006);
    EXPECT_GT(cluster.points, 15);
  }
  // The camera is on the robot's side: the table frame's x points away from it.
  const Eigen::Vector3d camera_in_table = analysed.cloud_to_table * Eigen::Vector3d::Zero();
  EXPECT_LT(camera_in_table.x(), 0.0);
  EXPECT_GT(camera_in_table.z(), 0.0);
}

TEST(CloudSource, UsesAKnownCameraPose) {
  const scene::Scene truth = Breakfast();
  const Camera camera = DefaultCamera(truth.table);
  CloudOptions options;
  options.cloud_to_table = camera.camera_to_table;
  const CloudSource source(CloudOf(RenderRgbd(truth, camera), camera, CloudFrame::kCamera),
                           options);
  testing::ExpectSourceRecovers(source, truth, 0.01);
}

TEST(CloudSource, RecoversRandomScenesFromTwoViews) {
  for (const unsigned seed : {3u, 11u, 29u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    placewise::testing::RandomScenes random(seed);
    placewise::testing::RandomSceneOptions scene_options;
    scene_options.min_objects = 4;
    scene_options.max_objects = 7;
    scene_options.stack_fraction = 0.0;  // a stacked object joins its support's cluster
    scene_options.min_gap = 0.04;        // farther apart than the clustering tolerance
    scene_options.min_table = {0.8, 0.5};
    const scene::Scene truth = random.Scene(scene_options);
    const Camera front = DefaultCamera(truth.table);
    const Camera back = OppositeCamera(truth.table);
    const PointCloud cloud = Merged(CloudOf(RenderRgbd(truth, front), front, CloudFrame::kTable),
                                    CloudOf(RenderRgbd(truth, back), back, CloudFrame::kTable));
    CloudOptions options;
    options.cloud_to_table = Eigen::Isometry3d::Identity();
    testing::ExpectSourceRecovers(CloudSource(cloud, options), truth, 0.01);
  }
}

TEST(CloudSource, RecoversRandomScenesFromOneView) {
  // One camera sees most objects whole; a tall object can hide one behind it (of seeds 1-40,
  // seed 35 loses a meat can behind a coffee can), which is what the two-view test avoids.
  for (unsigned seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    placewise::testing::RandomScenes random(seed);
    placewise::testing::RandomSceneOptions scene_options;
    scene_options.min_objects = 4;
    scene_options.max_objects = 7;
    scene_options.stack_fraction = 0.0;
    scene_options.min_gap = 0.04;
    scene_options.min_table = {0.8, 0.5};
    const scene::Scene truth = random.Scene(scene_options);
    testing::ExpectSourceRecovers(CloudSource(CameraCloud(truth)), truth, 0.01);
  }
}

TEST(CloudSource, RecoversBreakfastFromMillimetreDepth) {
  // As a BOP depth.png holds it: 16-bit millimetres, here with depth_scale 0.5 (0.5 mm steps).
  const scene::Scene truth = Breakfast();
  Camera camera = DefaultCamera(truth.table);
  camera.depth_scale = 0.5;
  const RgbdImage image = RenderRgbd(truth, camera);
  const PointCloud cloud =
      DepthToCloud(camera, image.DepthRaw(camera.depth_scale), CloudFrame::kCamera, image.rgb);
  testing::ExpectSourceRecovers(CloudSource(cloud), truth, 0.01);
}

TEST(CloudSource, SplitsObjectsStandingOnASupport) {
  // An apple on the plate and a gelatin box on a pudding box: one cluster each, split at the
  // support's flat top; what stands on it rests at the support's model top.
  scene::Scene truth = Breakfast();
  scene::Object apple = truth.NewObject("013_apple", "013_apple");
  std::erase_if(truth.objects, [](const scene::Object& o) { return o.id == "013_apple"; });
  const scene::Object& plate = *truth.Find("029_plate");
  apple.position = {plate.position.x() + 0.03, plate.position.y() - 0.02, plate.top()};
  truth.objects.push_back(apple);
  scene::Object pudding = truth.NewObject("008_pudding_box", "008_pudding_box");
  pudding.position = {0.3, 0.15, 0.0};
  pudding.yaw = 0.3;
  scene::Object gelatin = truth.NewObject("009_gelatin_box", "009_gelatin_box");
  gelatin.position = {0.305, 0.15, pudding.top()};
  gelatin.yaw = 0.5;
  truth.objects.push_back(pudding);
  truth.objects.push_back(gelatin);
  scene::ValidateScene(truth);
  const CloudSource source(CameraCloud(truth));
  testing::ExpectSourceRecovers(source, truth, 0.01);
  const scene::Scene got = source.Load().scene;
  ASSERT_NE(got.Find("013_apple"), nullptr);
  EXPECT_NEAR(got.Find("013_apple")->position.z(), plate.top(), 1e-9);
  ASSERT_NE(got.Find("009_gelatin_box"), nullptr);
  EXPECT_NEAR(got.Find("009_gelatin_box")->position.z(), pudding.top(), 1e-9);
  EXPECT_EQ(got.RestingOn(*got.Find("009_gelatin_box")).id, "008_pudding_box");
}

TEST(CloudSource, RecoversBreakfastThroughADistortedLens) {
  const scene::Scene truth = Breakfast();
  Camera camera = DefaultCamera(truth.table);
  camera.distortion = {-0.12, 0.03, 0.0005, -0.0008, 0.0};
  testing::ExpectSourceRecovers(
      CloudSource(CloudOf(RenderRgbd(truth, camera), camera, CloudFrame::kCamera)), truth, 0.01);
}

TEST(CloudSource, UpIsWhereTheObjectsAreWhenTheSensorIsOnThePlane) {
  // A cloud already in the table frame, without a sensor origin (as a PLY file has none).
  const scene::Scene truth = Breakfast();
  const Camera camera = DefaultCamera(truth.table);
  PointCloud cloud = CloudOf(RenderRgbd(truth, camera), camera, CloudFrame::kTable);
  cloud.sensor_origin.setZero();
  const CloudScene analysed = AnalyseCloud(cloud);
  EXPECT_EQ(analysed.imported.scene.objects.size(), truth.objects.size());
  EXPECT_GT((analysed.cloud_to_table.linear() * Eigen::Vector3d::UnitZ()).z(), 0.99);
}

TEST(CloudSource, AnObjectOutsideTheCatalogIsUnknown) {
  scene::Scene truth = Breakfast();
  scene::Object odd = scene::MakeCustomObject("odd", scene::Shape::Box(0.3, 0.03, 0.02));
  odd.position = {0.05, 0.23, 0.0};
  odd.color = "green";
  truth.objects.push_back(odd);
  const CloudScene analysed = AnalyseCloud(CameraCloud(truth));
  const scene::Object* unknown = analysed.imported.scene.Find("unknown_1");
  ASSERT_NE(unknown, nullptr);
  EXPECT_TRUE(unknown->is_custom());
  EXPECT_EQ(unknown->color, "green");
  EXPECT_NEAR(unknown->shape.size.x(), 0.3, 0.01);
  EXPECT_NEAR(unknown->shape.size.z(), 0.02, 0.003);
  EXPECT_NEAR(unknown->position.x(), 0.05, 0.01);
  EXPECT_NEAR(unknown->position.y(), 0.23, 0.01);
  ASSERT_FALSE(analysed.imported.warnings.empty());
  EXPECT_THAT(analysed.imported.warnings.front(), HasSubstr("unknown_1: no catalog class fits"));
  // Custom objects match custom objects in the shared test.
  testing::ExpectSourceRecovers(CloudSource(CameraCloud(truth)), truth, 0.01);
}

TEST_F(TempDir, PcdAndPlyFilesRoundTrip) {
  const scene::Scene truth = Breakfast();
  PointCloud cloud = CameraCloud(truth);
  cloud.sensor_origin = {0.1, -0.2, 0.3};
  for (const char* name : {"cloud.pcd", "cloud.ply"}) {
    SCOPED_TRACE(name);
    WritePointCloud(cloud, Path(name));
    const PointCloud back = ReadPointCloud(Path(name));
    ASSERT_EQ(back.size(), cloud.size());
    ASSERT_TRUE(back.has_colors());
    EXPECT_EQ((back.points - cloud.points).cwiseAbs().maxCoeff(), 0.0f);
    EXPECT_TRUE(back.colors == cloud.colors);
    if (std::string(name) == "cloud.pcd") {
      EXPECT_LT((back.sensor_origin - cloud.sensor_origin).norm(), 1e-6);
    }
  }
  cloud.sensor_origin.setZero();
  WritePointCloud(cloud, Path("camera.pcd"));
  testing::ExpectSourceRecovers(CloudSource(Path("camera.pcd")), truth, 0.01);
  PointCloud plain = cloud;
  plain.colors.resize(3, 0);
  WritePointCloud(plain, Path("plain.ply"));
  const PointCloud back = ReadPointCloud(Path("plain.ply"));
  EXPECT_FALSE(back.has_colors());
  EXPECT_EQ(back.size(), plain.size());
}

TEST(CloudSource, NanPointsAreDroppedAndCounted) {
  const scene::Scene truth = Breakfast();
  PointCloud cloud = CameraCloud(truth);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (Eigen::Index i = 0; i < cloud.points.cols(); i += 100) cloud.points(i % 3, i) = nan;
  cloud.points(0, 1) = std::numeric_limits<float>::infinity();
  const Eigen::Index bad = (cloud.points.cols() + 99) / 100 + 1;
  const CloudSource source(cloud);
  const ImportedScene imported = source.Load();
  ASSERT_FALSE(imported.warnings.empty());
  EXPECT_THAT(imported.warnings.front(),
              HasSubstr("dropped " + std::to_string(bad) + " of " + std::to_string(cloud.size()) +
                        " points that are NaN or infinite"));
  testing::ExpectSourceRecovers(source, truth, 0.01);
}

TEST(CloudSource, BadCloudsAreClearErrors) {
  PointCloud empty;
  EXPECT_THAT(ErrorOf([&] { (void)CloudSource(empty).Load(); }),
              HasSubstr("cloud: the cloud has no points"));

  PointCloud nans;
  nans.points = Eigen::Matrix3Xf::Constant(3, 50, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THAT(ErrorOf([&] { (void)CloudSource(nans).Load(); }),
              HasSubstr("every one of its 50 points is NaN or infinite"));

  // Points spread through a 1 m cube: no plane holds 500 of them.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-0.5f, 0.5f);
  PointCloud cube;
  cube.points.resize(3, 3000);
  for (Eigen::Index i = 0; i < cube.points.cols(); ++i) {
    cube.points.col(i) << uniform(rng), uniform(rng), uniform(rng);
  }
  const std::string message = ErrorOf([&] { (void)CloudSource(cube).Load(); });
  EXPECT_THAT(message, HasSubstr("no table plane found: the largest plane has "));
  EXPECT_THAT(message, HasSubstr("min_plane_points is 500"));

  PointCloud mismatched = cube;
  mismatched.colors.resize(3, 10);
  EXPECT_THAT(ErrorOf([&] { (void)CloudSource(mismatched).Load(); }),
              HasSubstr("has 10 colours for 3000 points"));
}

TEST_F(TempDir, BadFilesAreClearErrors) {
  // The error of loading the file `name` of this folder.
  const auto LoadError = [&](const std::string& name) {
    return ErrorOf([&] { (void)CloudSource(Path(name)).Load(); });
  };
  EXPECT_THAT(LoadError("missing.pcd"),
              HasSubstr("cloud file '" + Path("missing.pcd") + "' does not exist"));
  std::ofstream(Path("garbled.pcd")) << "this is not a point cloud\n\x01\x02\x03";
  EXPECT_THAT(LoadError("garbled.pcd"),
              HasSubstr("cannot read a point cloud from '" + Path("garbled.pcd") + "'"));
  std::ofstream(Path("garbled.ply")) << "ply\nformat nonsense\nend_header\n";
  EXPECT_THAT(LoadError("garbled.ply"),
              HasSubstr("cannot read a point cloud from '" + Path("garbled.ply") + "'"));
  std::ofstream(Path("cloud.xyz")) << "0 0 0\n";
  EXPECT_THAT(LoadError("cloud.xyz"),
              HasSubstr("is neither .pcd nor .ply"));
  // A header that promises more points than the file holds.
  std::ofstream(Path("short.pcd")) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 100\nHEIGHT 1\nPOINTS 100\n"
                                      "DATA binary\nab";
  EXPECT_THAT(LoadError("short.pcd"),
              HasSubstr("cannot read a point cloud"));
  // Found by the fuzzer (bench/fuzz cloud): a header whose FIELDS outnumber its TYPEs made PCL's
  // header reader throw std::out_of_range, past the InputError the library promises.
  {
    std::ofstream out(Path("fields.pcd"), std::ios::binary);
    const std::string bytes = "# .PC\010\226v0.7\012DATAION]DATA0.7\012FIELDS x y \377\377\377\377\377\377\377\377 4 4\012TYPE F F F\012COUNT 1 1 1\012WIDTH 3\012HEIGHT 1\012VIEW0 0 0\012POINTS 3\012DATA ascii\012\377\377\3770 0 0\0121 0 0\0120 1 0\012";
    out << bytes;
  }
  EXPECT_THAT(LoadError("fields.pcd"),
              HasSubstr("cannot read a point cloud"));
  // Found by the fuzzer too: no POINTS line (and no COUNT), so PCL's reader keeps no points, and
  // its conversion took the address of point 0 of an empty cloud (undefined behaviour).
  std::ofstream(Path("nopoints.pcd"))
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nC\017UNT 1 1 1\n"
         "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\ntOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string no_points = LoadError("nopoints.pcd");
  EXPECT_THAT(no_points, HasSubstr("the cloud has no points"));
  // And a SIZE past any integer, on which PCL's ASCII reader wrote past its buffer (a segfault).
  std::ofstream(Path("size.pcd")) << "# .PCD v0.7\nFIELDS x y z\nSIZE 8 "
                                  << std::string(60, '5') << " 4\nPOINTS 4\nDATA ascii\n";
  EXPECT_THAT(LoadError("size.pcd"),
              HasSubstr("cannot read a point cloud"));
  // A negative SIZE (found by the fuzzer): PCL's header reader allocated about 24 GB for it. The
  // header is now checked before PCL reads it, and the message names the number.
  std::ofstream(Path("negative.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE -4 4 4\n"
                                         "TYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n"
                                         "DATA ascii\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(LoadError("negative.pcd"),
              HasSubstr("'" + Path("negative.pcd") +
                        "': SIZE -4 of field 1 is not 1, 2, 4 or 8 bytes"));
  // A COUNT of zero, and a header that counts more points than its file could hold.
  std::ofstream(Path("count.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\n"
                                      "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n";
  EXPECT_THAT(LoadError("count.pcd"),
              HasSubstr("COUNT 0 of field 2 is not a whole number from 1 to 1048576"));
  std::ofstream(Path("many.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                     "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\n"
                                     "DATA binary\n";
  EXPECT_THAT(LoadError("many.pcd"),
              HasSubstr("the header counts 4000000000 points of 12 bytes, more than a file of"));
  std::ofstream(Path("width.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\n"
                                      "HEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(LoadError("width.pcd"),
              HasSubstr("WIDTH -3 is not a whole number of points"));
  // PCL goes on reading header lines after DATA while they start with a keyword (found by the
  // fuzzer: a POINTS of 3·10^16 after DATA), so the check does too.
  std::ofstream(Path("after.pcd")) << "#\nFIELDS x  3\nDATA ay z2T 0 0 0 1 0 0 0\n"
                                      "POINTS 33333333333333300\n";
  EXPECT_THAT(LoadError("after.pcd"),
              HasSubstr("POINTS 33333333333333300 is not a whole number of points"));
  // A binary body is no header, however long it runs without a newline: 1.2 MB of zeros.
  {
    std::ofstream out(Path("zeros.pcd"), std::ios::binary);
    out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000\n"
           "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100000\nDATA binary\n"
        << std::string(1200000, '\0');
  }
  EXPECT_EQ(ReadPointCloud(Path("zeros.pcd")).size(), 100000);
  // A PLY header's negative count (found by the fuzzer): PCL's reader allocated about 48 GB. PLY
  // clouds are now read by placewise's own PLY reader, which names the line.
  const std::string ply_header = "ply\nformat ascii 1.0\nelement vertex ";
  const std::string ply_rest = "\nproperty float x\nproperty float y\nproperty float z\n"
                               "end_header\n1 0 0\n1 1 1\n";
  std::ofstream(Path("negative.ply")) << ply_header << "-2" << ply_rest;
  EXPECT_THAT(LoadError("negative.ply"),
              HasSubstr("cannot read a point cloud from '" + Path("negative.ply") +
                        "': header line 3: expected 'element NAME COUNT'"));
  std::ofstream(Path("many.ply")) << ply_header << "4000000000" << ply_rest;
  EXPECT_THAT(LoadError("many.ply"),
              HasSubstr("the header declares 4000000000 vertex elements, more than the file's"));
  // The same header with its true count reads.
  std::ofstream(Path("two.ply")) << ply_header << "2" << ply_rest;
  EXPECT_EQ(ReadPointCloud(Path("two.ply")).size(), 2);
}

TEST(CloudOptions, ValidateNamesTheField) {
  CloudOptions options;
  options.voxel_leaf = -1.0;
  EXPECT_THAT(ErrorOf([&] { options.Validate(); }), HasSubstr("voxel_leaf"));
  options = CloudOptions();
  options.min_height = 1.0;
  EXPECT_THAT(ErrorOf([&] { options.Validate(); }), HasSubstr("min_height"));
  options = CloudOptions();
  options.min_score = 2.0;
  EXPECT_THAT(ErrorOf([&] { options.Validate(); }), HasSubstr("min_score"));
  options = CloudOptions();
  options.max_cluster_points = 3;
  EXPECT_THAT(ErrorOf([&] { options.Validate(); }), HasSubstr("min_cluster_points"));
  // And the source validates before it reads anything.
  options = CloudOptions();
  options.plane_distance = 0.0;
  EXPECT_THAT(ErrorOf([&] { (void)CloudSource(PointCloud(), options).Load(); }),
              HasSubstr("plane_distance"));
}

}  // namespace
}  // namespace placewise::perception
