#include <placewise/perception/cloud.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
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
              HasSubstr("cannot read a point cloud from '" + Path("short.pcd") +
                        "': the header counts 100 points of 12 bytes (1200 bytes), but the "
                        "binary body holds 2"));
  // Found by the fuzzer (bench/fuzz cloud): a header whose FIELDS outnumber its TYPEs made PCL's
  // header reader throw std::out_of_range, past the InputError the library promises.
  {
    std::ofstream out(Path("fields.pcd"), std::ios::binary);
    const std::string bytes = "# .PC\010\226v0.7\012DATAION]DATA0.7\012FIELDS x y \377\377\377\377\377\377\377\377 4 4\012TYPE F F F\012COUNT 1 1 1\012WIDTH 3\012HEIGHT 1\012VIEW0 0 0\012POINTS 3\012DATA ascii\012\377\377\3770 0 0\0121 0 0\0120 1 0\012";
    out << bytes;
  }
  EXPECT_THAT(LoadError("fields.pcd"),
              HasSubstr("cannot read a point cloud"));
  // Found by the fuzzer too: no POINTS line (and no COUNT), so PCL's reader kept no points, and
  // its conversion took the address of point 0 of an empty cloud (undefined behaviour). A line
  // that is no header line is now an error naming it.
  std::ofstream(Path("nopoints.pcd"))
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nC\017UNT 1 1 1\n"
         "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\ntOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(LoadError("nopoints.pcd"),
              HasSubstr("': header line 6 starts with 'C\\u000fUNT', not VERSION, FIELDS"));
  // A header of no points reads as an empty cloud, which has no table.
  std::ofstream(Path("empty.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nPOINTS 0\n"
                                      "DATA ascii\n";
  EXPECT_EQ(ReadPointCloud(Path("empty.pcd")).size(), 0);
  EXPECT_THAT(LoadError("empty.pcd"), HasSubstr("the cloud has no points"));
  // And a SIZE past any integer, on which PCL's ASCII reader wrote past its buffer (a segfault).
  std::ofstream(Path("size.pcd")) << "# .PCD v0.7\nFIELDS x y z\nSIZE 8 "
                                  << std::string(60, '5') << " 4\nPOINTS 4\nDATA ascii\n";
  EXPECT_THAT(LoadError("size.pcd"),
              HasSubstr("cannot read a point cloud"));
  // A negative SIZE (found by the fuzzer): PCL's header reader allocated about 24 GB for it.
  // placewise's reader names the number.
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
  // PCL went on reading header lines after DATA while they started with a keyword (found by the
  // fuzzer: a POINTS of 3·10^16 after DATA). placewise's reader ends the header at DATA, whose
  // word must be one of three.
  std::ofstream(Path("after.pcd")) << "#\nFIELDS x  3\nDATA ay z2T 0 0 0 1 0 0 0\n"
                                      "POINTS 33333333333333300\n";
  EXPECT_THAT(LoadError("after.pcd"),
              HasSubstr("DATA 'ay z2T 0 0 0 1 0 0 0' is not ascii, binary or binary_compressed "
                        "(header line 3)"));
  // And what follows DATA is the body, even when it reads as a header line: 24 bytes, 2 points.
  std::ofstream(Path("body.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\n"
                                     "DATA binary\nPOINTS 33333333333333300";
  EXPECT_EQ(ReadPointCloud(Path("body.pcd")).size(), 2);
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

// The little-endian bytes of a uint32 and of a float.
std::string Le32(std::uint32_t value) {
  std::string bytes(4, '\0');
  for (int k = 0; k < 4; ++k) bytes[k] = static_cast<char>(value >> (8 * k));
  return bytes;
}
std::string FloatBytes(float value) { return Le32(std::bit_cast<std::uint32_t>(value)); }

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST_F(TempDir, PcdAsciiReadsValuesTypesAndColours) {
  // CRLF line ends, a comment, a double z, a skipped field of two 16-bit values, and the colour
  // as PCL writes it (the integer of its bits), with tabs, and as older files do (the float of
  // those bits, here 0x00102030).
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\r\nVERSION 0.7\r\nFIELDS x y z intensity rgb\r\n"
      "SIZE 4 4 8 2 4\r\nTYPE F F F I U\r\nCOUNT 1 1 1 2 1\r\nWIDTH 3\r\nHEIGHT 1\r\n"
      "VIEWPOINT 0.5 -1 2 1 0 0 0\r\nPOINTS 3\r\nDATA ascii\r\n";
  WriteBytes(Path("a.pcd"), header +
                                "1.5 -2 0.25 -7 300 16744448\r\n"
                                "0\t1e-3\t-4 0 0 255\r\n"
                                "nan 2 3 1 1 1.48091464e-39\r\n");
  const PointCloud cloud = ReadPointCloud(Path("a.pcd"));
  ASSERT_EQ(cloud.size(), 3);
  ASSERT_TRUE(cloud.has_colors());
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(1.5f, -2.0f, 0.25f));
  EXPECT_EQ(cloud.points.col(1), Eigen::Vector3f(0.0f, 0.001f, -4.0f));
  EXPECT_TRUE(std::isnan(cloud.points(0, 2)));  // kept: the analysis drops and counts it
  EXPECT_EQ(cloud.points(1, 2), 2.0f);
  EXPECT_EQ(cloud.colors.col(0).cast<int>(), Eigen::Vector3i(255, 128, 0));
  EXPECT_EQ(cloud.colors.col(1).cast<int>(), Eigen::Vector3i(0, 0, 255));
  EXPECT_EQ(cloud.colors.col(2).cast<int>(), Eigen::Vector3i(16, 32, 48));
  EXPECT_EQ(cloud.sensor_origin, Eigen::Vector3d(0.5, -1.0, 2.0));

  const auto LoadError = [&](const std::string& body) {
    WriteBytes(Path("b.pcd"), header + body);
    return ErrorOf([&] { (void)ReadPointCloud(Path("b.pcd")); });
  };
  const std::string good = "1.0 2.0 3.0 0 0 0\n";
  // Line 13 is the second point's: too few values, too many, a bad number.
  EXPECT_THAT(LoadError(good + "1 2 3 0 0\n" + good),
              HasSubstr("': line 13 has 5 values, but a point has 6 (point 2 of 3)"));
  EXPECT_THAT(LoadError(good + "1 2 3 0 0 0 0\n" + good),
              HasSubstr("line 13 has 7 values, but a point has 6"));
  EXPECT_THAT(LoadError(good + "1 2 3x 0 0 0\n" + good),
              HasSubstr("line 13: '3x' of field 'z' is not a number"));
  EXPECT_THAT(LoadError(good + "1 2 3 40000 0 0\n" + good),
              HasSubstr("line 13: '40000' of field 'intensity' is not a whole number of a signed "
                        "16-bit field"));
  EXPECT_THAT(LoadError(good + "1 2 3 0 0 -\n" + good),
              HasSubstr("line 13: '-' of field 'rgb' is not a colour"));
  // Fewer lines than points (a blank line is skipped), and more.
  EXPECT_THAT(LoadError(good + "\n" + good),
              HasSubstr("the ASCII body ends at line 14 after 2 of 3 points"));
  EXPECT_THAT(LoadError(good + good + good + good),
              HasSubstr("line 15: more points than the header's 3"));
}

TEST_F(TempDir, PcdBinaryCompressedDecodes) {
  // Two points, field after field: x x y y z z rgb rgb (32 bytes). The LZF data: a literal run of
  // one 0 byte (control 0x00), a back-reference of 7 bytes one byte back (0xA0 0x00) — both x
  // are 0 — and a literal run of the other 24 bytes (control 23).
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
      "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 1 1 0 0 0\nPOINTS 2\nDATA binary_compressed\n";
  const std::string rest = FloatBytes(1.0f) + FloatBytes(2.0f) + FloatBytes(0.5f) +
                           FloatBytes(-1.0f) + Le32(0x00FF8000) + Le32(0x000000FF);
  const std::string lzf = std::string("\x00\x00\xA0\x00", 4) + "\x17" + rest;
  WriteBytes(Path("c.pcd"), header + Le32(static_cast<std::uint32_t>(lzf.size())) + Le32(32) + lzf);
  const PointCloud cloud = ReadPointCloud(Path("c.pcd"));
  ASSERT_EQ(cloud.size(), 2);
  ASSERT_TRUE(cloud.has_colors());
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(0.0f, 1.0f, 0.5f));
  EXPECT_EQ(cloud.points.col(1), Eigen::Vector3f(0.0f, 2.0f, -1.0f));
  EXPECT_EQ(cloud.colors.col(0).cast<int>(), Eigen::Vector3i(255, 128, 0));
  EXPECT_EQ(cloud.colors.col(1).cast<int>(), Eigen::Vector3i(0, 0, 255));
  EXPECT_EQ(cloud.sensor_origin, Eigen::Vector3d(0, 0, 1));

  const auto LoadError = [&](const std::string& body) {
    WriteBytes(Path("bad.pcd"), header + body);
    return ErrorOf([&] { (void)ReadPointCloud(Path("bad.pcd")); });
  };
  // A back-reference before the first byte: one byte back from output byte 0.
  const std::string back = std::string("\x20\x00", 2) + "\x17" + rest;
  EXPECT_THAT(LoadError(Le32(static_cast<std::uint32_t>(back.size())) + Le32(32) + back),
              HasSubstr("the compressed body is corrupt: the back-reference at compressed byte 0 "
                        "points 1 bytes back from output byte 0, before the start"));
  // Cut short: the sizes promise more compressed bytes than follow, or the data ends inside a
  // literal run.
  EXPECT_THAT(
      LoadError(Le32(static_cast<std::uint32_t>(lzf.size())) + Le32(32) + lzf.substr(0, 20)),
      HasSubstr("the compressed body is cut short: it says 29 compressed bytes, but 20 "
                "follow"));
  EXPECT_THAT(LoadError(Le32(20) + Le32(32) + lzf.substr(0, 20)),
              HasSubstr("the compressed body is corrupt: the compressed data ends inside the "
                        "instruction at its byte 4"));
  EXPECT_THAT(LoadError(Le32(29)), HasSubstr("the binary_compressed body has 4 bytes"));
  // Data that expands to less, or more, than its points; a size the points do not take.
  EXPECT_THAT(LoadError(Le32(4) + Le32(32) + lzf.substr(0, 4)),
              HasSubstr("the compressed data expands to 8 bytes, not the stated 32"));
  const std::string longer = lzf + std::string("\x00\x00", 2);
  EXPECT_THAT(LoadError(Le32(static_cast<std::uint32_t>(longer.size())) + Le32(32) + longer),
              HasSubstr("the instruction at compressed byte 29 expands past the stated 32 bytes"));
  EXPECT_THAT(LoadError(Le32(29) + Le32(48) + lzf),
              HasSubstr("the header counts 2 points of 16 bytes (32 bytes), but the compressed "
                        "body expands to 48"));
}

TEST_F(TempDir, PcdHeaderErrorsNameTheLine) {
  const auto LoadError = [&](const std::string& text) {
    WriteBytes(Path("h.pcd"), text);
    return ErrorOf([&] { (void)ReadPointCloud(Path("h.pcd")); });
  };
  const std::string fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  EXPECT_THAT(LoadError(fields + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n"),
              HasSubstr("WIDTH 3 × HEIGHT 2 is 6 points, but POINTS is 5 (header line 6)"));
  EXPECT_THAT(LoadError("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n"),
              HasSubstr("FIELDS names 3 fields, but SIZE gives 2 (header line 2)"));
  EXPECT_THAT(LoadError(fields + "COUNT 1 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
              HasSubstr("FIELDS names 3 fields, but COUNT gives 2 (header line 4)"));
  EXPECT_THAT(LoadError("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n"),
              HasSubstr("field 'z' is TYPE F of SIZE 2: a float has 4 or 8 bytes (header line 3)"));
  EXPECT_EQ(LoadError(fields + "POINTS 1\nDATA ascii\n1 2 3\n"), "(no error)");
  EXPECT_THAT(LoadError(fields + "POINTS 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
              HasSubstr("a second POINTS line (header line 5), after the one of line 4"));
  EXPECT_THAT(LoadError(fields + "VIEWPOINT 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n"),
              HasSubstr("VIEWPOINT '0 0 0' is not 7 finite numbers (tx ty tz qw qx qy qz) "
                        "(header line 4)"));
  EXPECT_THAT(LoadError(fields + "POINTS 1\n"),
              HasSubstr("the header ends at line 4 without a DATA line"));
  EXPECT_THAT(LoadError(fields + "DATA ascii\n"),
              HasSubstr("the header has neither WIDTH nor POINTS"));
  EXPECT_THAT(LoadError("FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n1 2\n"),
              HasSubstr("has no x, y, z fields"));
  // The two inputs the fuzzer found the heap corrupted after (PCL's reader, under ASan): header
  // lines that are no header lines.
  EXPECT_THAT(LoadError("#I\n\xd6int16" + std::string(75, '\xff') + "IELDS xODS( xO\xf4"),
              HasSubstr("header line 2 starts with '\\xd6int16"));
  EXPECT_THAT(LoadError(std::string("# .RRR\x01\0\0\0\0\0\0\x01"
                                    "dRRRR vH0RSION 0.7\n"
                                    "FIELDSFIEL 1 0 0 0\nPOINTS 6\nDA\0\0\0\0 Z\0x { z\n",
                                    76) +
                        std::string(114, 'q') + "\xcf "),
              HasSubstr("header line 2 starts with 'FIELDSFIEL'"));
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
