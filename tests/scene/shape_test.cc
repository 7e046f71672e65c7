#include <placewise/scene/shape.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>
#include <placewise/scene/scene_io.h>

namespace placewise::scene {
namespace {

using ::testing::HasSubstr;

// Footprints come from float clouds: allow float rounding, far below the 1 mm the solver cares
// about.
constexpr double kFloat = 1e-6;

void ExpectFootprintExtent(const ShapeModel& model, double sx, double sy, double tolerance) {
  const Box2 box = BoundingBox(model.footprint);
  EXPECT_NEAR(box.extent().x(), sx, tolerance);
  EXPECT_NEAR(box.extent().y(), sy, tolerance);
  // The object frame is centred on the footprint's box.
  EXPECT_NEAR(box.center().x(), 0.0, tolerance);
  EXPECT_NEAR(box.center().y(), 0.0, tolerance);
}

void ExpectBottomAtZero(const ShapeModel& model) {
  ASSERT_GT(model.cloud.cols(), 0);
  EXPECT_NEAR(model.cloud.row(2).minCoeff(), 0.0, kFloat);
  EXPECT_NEAR(model.cloud.row(2).maxCoeff(), model.height, kFloat);
}

TEST(Shape, FactoriesFillKindAndSize) {
  const Shape box = Shape::Box(0.1, 0.2, 0.3);
  EXPECT_EQ(box.kind, ShapeKind::kBox);
  EXPECT_EQ(box.size, Eigen::Vector3d(0.1, 0.2, 0.3));
  const Shape cylinder = Shape::Cylinder(0.04, 0.08);
  EXPECT_EQ(cylinder.kind, ShapeKind::kCylinder);
  EXPECT_EQ(cylinder.size, Eigen::Vector3d(0.08, 0.08, 0.08));
  const Shape mesh = Shape::Mesh("a/b.ply", 0.001);
  EXPECT_EQ(mesh.kind, ShapeKind::kMesh);
  EXPECT_EQ(mesh.mesh_path, "a/b.ply");
  EXPECT_EQ(mesh.mesh_scale, 0.001);
  EXPECT_STREQ(ShapeKindName(ShapeKind::kEllipsoid), "ellipsoid");
  EXPECT_STREQ(ShapeKindName(ShapeKind::kMesh), "mesh");
}

TEST(Shape, BoxFootprint) {
  const auto model = ModelOf(Shape::Box(0.2, 0.1, 0.05));
  ExpectFootprintExtent(*model, 0.2, 0.1, kFloat);
  EXPECT_NEAR(model->height, 0.05, kFloat);
  ExpectBottomAtZero(*model);
  EXPECT_EQ(model->footprint.size(), 4u);
  EXPECT_TRUE(IsConvexCcw(model->footprint));
  EXPECT_NEAR(Area(model->footprint), 0.02, 1e-8);
  EXPECT_NEAR(model->centroid.norm(), 0.0, kFloat);
  EXPECT_NEAR(model->radius, std::hypot(0.1, 0.05), kFloat);
  EXPECT_FALSE(model->rotation_invariant);
  EXPECT_TRUE(model->half_turn_symmetric);
}

TEST(Shape, SquareBoxIsNotADisc) {
  const auto model = ModelOf(Shape::Box(0.1, 0.1, 0.1));
  EXPECT_FALSE(model->rotation_invariant);
  EXPECT_TRUE(model->half_turn_symmetric);
}

TEST(Shape, CylinderFootprintIsADisc) {
  const auto model = ModelOf(Shape::Cylinder(0.05, 0.12));
  ExpectFootprintExtent(*model, 0.1, 0.1, 0.001);
  EXPECT_NEAR(model->height, 0.12, kFloat);
  ExpectBottomAtZero(*model);
  EXPECT_TRUE(IsConvexCcw(model->footprint));
  EXPECT_GE(model->footprint.size(), 12u);
  EXPECT_LE(static_cast<int>(model->footprint.size()), kMaxPolygonVertices);
  for (const Point2& p : model->footprint) EXPECT_NEAR(p.norm(), 0.05, 0.001);
  EXPECT_NEAR(Area(model->footprint), std::numbers::pi * 0.05 * 0.05, 0.02 * 0.0079);
  EXPECT_NEAR(MinWidth(model->footprint), 0.1, 0.001);
  EXPECT_TRUE(model->rotation_invariant);
  EXPECT_TRUE(model->half_turn_symmetric);
}

TEST(Shape, EllipticCylinderIsHalfTurnSymmetricOnly) {
  Shape shape;
  shape.kind = ShapeKind::kCylinder;
  shape.size = Eigen::Vector3d(0.12, 0.06, 0.05);
  const auto model = ModelOf(shape);
  ExpectFootprintExtent(*model, 0.12, 0.06, 0.001);
  EXPECT_NEAR(model->height, 0.05, kFloat);
  EXPECT_FALSE(model->rotation_invariant);
  EXPECT_TRUE(model->half_turn_symmetric);
}

TEST(Shape, EllipsoidFootprintIsItsEquator) {
  Shape shape;
  shape.kind = ShapeKind::kEllipsoid;
  shape.size = Eigen::Vector3d(0.08, 0.12, 0.06);
  const auto model = ModelOf(shape);
  ExpectFootprintExtent(*model, 0.08, 0.12, 0.001);
  EXPECT_NEAR(model->height, 0.06, kFloat);
  ExpectBottomAtZero(*model);
  EXPECT_TRUE(IsConvexCcw(model->footprint));
  EXPECT_FALSE(model->rotation_invariant);
  EXPECT_TRUE(model->half_turn_symmetric);
}

TEST(Shape, CatalogShapesMatchTheirModelBoxes) {
  for (const CatalogEntry& entry : Catalog::Builtin().entries()) {
    const auto model = ModelOf(entry.shape);
    SCOPED_TRACE(entry.class_id);
    ExpectFootprintExtent(*model, entry.shape.size.x(), entry.shape.size.y(), 0.002);
    EXPECT_NEAR(model->height, entry.shape.size.z(), kFloat);
    EXPECT_TRUE(IsConvexCcw(model->footprint));
  }
  // The plate is a disc; the banana is not.
  EXPECT_TRUE(ModelOf(Catalog::Builtin().Find("029_plate")->shape)->rotation_invariant);
  EXPECT_FALSE(ModelOf(Catalog::Builtin().Find("011_banana")->shape)->rotation_invariant);
}

TEST(Shape, SampleSurfaceStaysInsideTheBox) {
  const Eigen::Matrix3Xd cloud = SampleSurface(Shape::Cylinder(0.03, 0.1));
  ASSERT_GT(cloud.cols(), 100);
  for (Eigen::Index i = 0; i < cloud.cols(); ++i) {
    EXPECT_LE(cloud.col(i).head<2>().norm(), 0.03 + kFloat);
    EXPECT_GE(cloud(2, i), -kFloat);
    EXPECT_LE(cloud(2, i), 0.1 + kFloat);
  }
}

TEST(ModelOf, CachesEqualShapes) {
  const auto a = ModelOf(Shape::Box(0.123, 0.045, 0.067));
  const auto b = ModelOf(Shape::Box(0.123, 0.045, 0.067));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), ModelOf(Shape::Box(0.123, 0.045, 0.068)).get());
  Shape cylinder;
  cylinder.kind = ShapeKind::kCylinder;
  cylinder.size = Eigen::Vector3d(0.08, 0.08, 0.1);
  EXPECT_EQ(ModelOf(cylinder).get(), ModelOf(Shape::Cylinder(0.04, 0.1)).get());
  // Same size, different kind.
  Shape ellipsoid = cylinder;
  ellipsoid.kind = ShapeKind::kEllipsoid;
  EXPECT_NE(ModelOf(ellipsoid).get(), ModelOf(cylinder).get());
  EXPECT_EQ(a->shape, Shape::Box(0.123, 0.045, 0.067));
}

TEST(ModelOf, ConcurrentCallsShareOneModel) {
  const Shape shape = Shape::Box(0.0731, 0.0422, 0.0913);
  std::vector<const ShapeModel*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&seen, &shape, i] { seen[i] = ModelOf(shape).get(); });
  }
  for (std::thread& thread : threads) thread.join();
  for (const ShapeModel* model : seen) EXPECT_EQ(model, seen[0]);
  EXPECT_NE(seen[0], nullptr);
}

TEST(ModelOf, ShapeWithoutAreaIsAnInputError) {
  try {
    (void)ModelOf(Shape::Box(0.1, 0.0, 0.1));
    FAIL() << "a flat box has no footprint";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "shape");
    EXPECT_THAT(e.what(), HasSubstr("no area"));
  }
}

// A fresh folder per test, so that the ModelOf cache (keyed by path) never mixes files.
class MeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("placewise_shape_test_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // The InputError that loading `path` throws.
  static InputError LoadError(const std::string& path) {
    try {
      (void)ModelOf(Shape::Mesh(path));
    } catch (const InputError& e) {
      return e;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      return InputError("", "");
    }
    ADD_FAILURE() << "loaded " << path;
    return InputError("", "");
  }

  std::filesystem::path dir_;
};

// A box in millimetres, x in [100, 300], y in [-50, 50], z in [20, 80]: not at the origin, so
// the loader must move the frame to the bottom centre.
constexpr const char* kBoxPly = R"(ply
format ascii 1.0
comment placewise test box, millimetres
element vertex 8
property float x
property float y
property float z
element face 12
property list uchar int vertex_indices
end_header
100 -50 20
300 -50 20
300 50 20
100 50 20
100 -50 80
300 -50 80
300 50 80
100 50 80
3 0 2 1
3 0 3 2
3 4 5 6
3 4 6 7
3 0 1 5
3 0 5 4
3 1 2 6
3 1 6 5
3 2 3 7
3 2 7 6
3 3 0 4
3 3 4 7
)";

// A right tetrahedron in metres with its corner at (1, 2, 0.5).
constexpr const char* kTetrahedronObj = R"(# placewise test tetrahedron
o tetrahedron
v 1.0 2.0 0.5
v 1.1 2.0 0.5
v 1.0 2.1 0.5
v 1.0 2.0 0.6
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
)";

TEST_F(MeshTest, LoadsAsciiPlyBox) {
  const std::string path = Write("box.ply", kBoxPly);
  const auto model = ModelOf(Shape::Mesh(path, 0.001));
  ExpectFootprintExtent(*model, 0.2, 0.1, kFloat);
  EXPECT_NEAR(model->height, 0.06, kFloat);
  ExpectBottomAtZero(*model);
  // Every footprint vertex lies on the box's outline (the hull may keep float-noise vertices
  // along an edge).
  const Polygon2 outline = RectanglePolygon(Point2(-0.1, -0.05), Point2(0.1, 0.05));
  for (const Point2& p : model->footprint) {
    EXPECT_NEAR(PointSignedDistance(outline, p), 0.0, kFloat) << p.transpose();
  }
  EXPECT_NEAR(Area(model->footprint), 0.02, 1e-7);
  EXPECT_TRUE(IsConvexCcw(model->footprint));
  EXPECT_TRUE(model->half_turn_symmetric);
  EXPECT_FALSE(model->rotation_invariant);
  EXPECT_EQ(model->shape.kind, ShapeKind::kMesh);
  EXPECT_NEAR(model->shape.size.x(), 0.2, kFloat);
  EXPECT_NEAR(model->shape.size.y(), 0.1, kFloat);
  EXPECT_NEAR(model->shape.size.z(), 0.06, kFloat);
  // The bottom centre of the file's box is the origin of the object frame.
  const Eigen::Vector3d low = model->cloud.rowwise().minCoeff();
  const Eigen::Vector3d high = model->cloud.rowwise().maxCoeff();
  EXPECT_NEAR(low.x(), -0.1, kFloat);
  EXPECT_NEAR(high.x(), 0.1, kFloat);
  EXPECT_NEAR(low.y(), -0.05, kFloat);
  EXPECT_NEAR(high.y(), 0.05, kFloat);
  // The same file at another scale is another model.
  const auto metres = ModelOf(Shape::Mesh(path, 0.002));
  EXPECT_NE(metres.get(), model.get());
  EXPECT_NEAR(metres->height, 0.12, kFloat);
  EXPECT_EQ(ModelOf(Shape::Mesh(path, 0.001)).get(), model.get());
}

TEST_F(MeshTest, LoadsObjTetrahedron) {
  const std::string path = Write("tetrahedron.obj", kTetrahedronObj);
  const auto model = ModelOf(Shape::Mesh(path));
  ExpectFootprintExtent(*model, 0.1, 0.1, kFloat);
  EXPECT_NEAR(model->height, 0.1, kFloat);
  ExpectBottomAtZero(*model);
  ASSERT_EQ(model->footprint.size(), 3u);
  EXPECT_NEAR(Area(model->footprint), 0.005, 1e-7);
  // The right angle sits at the box's (−x, −y) corner.
  EXPECT_NEAR(PointSignedDistance(model->footprint, Point2(-0.05, -0.05)), 0.0, kFloat);
  EXPECT_GT(PointSignedDistance(model->footprint, Point2(0.05, 0.05)), 0.05);
  EXPECT_NEAR(model->centroid.x(), 0.1 / 3 - 0.05, kFloat);
  EXPECT_NEAR(model->centroid.y(), 0.1 / 3 - 0.05, kFloat);
  EXPECT_FALSE(model->half_turn_symmetric);
  EXPECT_FALSE(model->rotation_invariant);
}

TEST_F(MeshTest, LoadsPlyAndObjOfTheSameBoxAlike) {
  const std::string obj = Write("box.obj", R"(v 100 -50 20
v 300 -50 20
v 300 50 20
v 100 50 20
v 100 -50 80
v 300 -50 80
v 300 50 80
v 100 50 80
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
)");
  const std::string ply = Write("box.ply", kBoxPly);
  const auto from_obj = ModelOf(Shape::Mesh(obj, 0.001));
  const auto from_ply = ModelOf(Shape::Mesh(ply, 0.001));
  EXPECT_NEAR(from_obj->height, from_ply->height, kFloat);
  EXPECT_NEAR(Area(from_obj->footprint), Area(from_ply->footprint), 1e-7);
  ExpectFootprintExtent(*from_obj, 0.2, 0.1, kFloat);
}

TEST_F(MeshTest, HalfTurnSymmetryToleratesAVertexOnOneEdgeOnly) {
  // A box with an extra vertex 0.1 µm outside the middle of one long edge: the footprint keeps a
  // vertex there that the opposite edge lacks, yet turning by π changes nothing that matters.
  const std::string path = Write("bumped_box.obj", R"(v 100 -50 20
v 300 -50 20
v 300 50 20
v 100 50 20
v 100 -50 80
v 300 -50 80
v 300 50 80
v 100 50 80
v 200 -50.0001 20
f 1 3 2
f 5 6 7
)");
  const auto model = ModelOf(Shape::Mesh(path, 0.001));
  EXPECT_EQ(model->footprint.size(), 5u);
  EXPECT_TRUE(model->half_turn_symmetric);
  EXPECT_FALSE(model->rotation_invariant);
}

TEST_F(MeshTest, MissingFileNamesThePath) {
  const std::string path = (dir_ / "nothing_here.ply").string();
  const InputError e = LoadError(path);
  EXPECT_EQ(e.field(), "shape.mesh");
  EXPECT_THAT(e.what(), HasSubstr(path));
  EXPECT_THAT(e.what(), HasSubstr("does not exist"));
}

TEST_F(MeshTest, UnsupportedExtensionNamesThePath) {
  const std::string path = Write("box.stl", "solid box\nendsolid box\n");
  const InputError e = LoadError(path);
  EXPECT_EQ(e.field(), "shape.mesh");
  EXPECT_THAT(e.what(), HasSubstr(path));
  EXPECT_THAT(e.what(), HasSubstr(".ply"));
}

TEST_F(MeshTest, GarbagePlyNamesThePath) {
  const std::string path = Write("garbage.ply", "this is not a mesh\n\x01\x02\x03 at all\n");
  const InputError e = LoadError(path);
  EXPECT_EQ(e.field(), "shape.mesh");
  EXPECT_THAT(e.what(), HasSubstr(path));
}

TEST_F(MeshTest, EmptyPlyNamesThePath) {
  const std::string path = Write("empty.ply", "");
  EXPECT_THAT(LoadError(path).what(), HasSubstr(path));
}

TEST_F(MeshTest, GarbageObjNamesThePath) {
  const std::string path = Write("garbage.obj", "lorem ipsum dolor\nsit amet\n");
  const InputError e = LoadError(path);
  EXPECT_EQ(e.field(), "shape.mesh");
  EXPECT_THAT(e.what(), HasSubstr(path));
}

TEST_F(MeshTest, TruncatedPlyNamesThePath) {
  const std::string text = kBoxPly;
  const std::string path = Write("truncated.ply", text.substr(0, text.find("300 50 20")));
  EXPECT_THAT(LoadError(path).what(), HasSubstr(path));
}

TEST_F(MeshTest, FaceIndexOutOfRangeNamesThePath) {
  const std::string ply = Write("bad_index.ply", R"(ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 0
0.1 0 0
0 0.1 0.1
3 0 1 7
)");
  EXPECT_THAT(LoadError(ply).what(), HasSubstr(ply));
  const std::string obj = Write("bad_index.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0.1\nf 1 2 9\n");
  EXPECT_THAT(LoadError(obj).what(), HasSubstr(obj));
  // OBJ counts from 1: index 0 names no vertex.
  const std::string zero = Write("zero_index.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0.1\nf 0 1 2\n");
  EXPECT_THAT(LoadError(zero).what(), HasSubstr(zero));
}

// A folder of BOP models replaces the primitives of the classes its set has.
TEST_F(MeshTest, ModelFolderGivesCatalogClassesTheirMeshes) {
  // 013_apple is bop_id 11 of ycb_ichores; the test box stands in for its mesh.
  Write("obj_000011.ply", kBoxPly);
  ModelMeshes meshes;
  meshes.dir = dir_.string();
  const Object apple = MakeObject("013_apple", "013_apple", Catalog::Builtin(), &meshes);
  EXPECT_EQ(apple.shape.kind, ShapeKind::kMesh);
  ExpectFootprintExtent(*apple.model, 0.2, 0.1, kFloat);
  EXPECT_NEAR(apple.height(), 0.06, kFloat);
  EXPECT_TRUE(apple.HasCategory("fruit"));  // still the catalog's apple
  // The apple is not in ycbv: with that set it keeps its primitive.
  meshes.set = "ycbv";
  EXPECT_EQ(MakeObject("013_apple", "013_apple", Catalog::Builtin(), &meshes).shape.kind,
            ShapeKind::kEllipsoid);
  // A class the set has, whose file is missing, is an error naming the path.
  try {
    (void)MakeObject("025_mug", "025_mug", Catalog::Builtin(), &meshes);
    ADD_FAILURE() << "made a mug without its mesh";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "models");
    EXPECT_THAT(e.what(), HasSubstr("obj_000014.ply"));
  }
  // Scenes read with a model folder keep it for the objects made for them later.
  SceneReadOptions options;
  options.meshes = ModelMeshes{dir_.string(), "ycb_ichores"};
  const Scene scene = ParseScene(
      R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [{"id": "013_apple", "position": [0, 0, 0]}]})",
      options);
  EXPECT_EQ(scene.Find("013_apple")->shape.kind, ShapeKind::kMesh);
  EXPECT_EQ(scene.NewObject("apple_2", "013_apple").shape.kind, ShapeKind::kMesh);
}

TEST_F(MeshTest, DirectoryIsNotAMesh) {
  std::filesystem::create_directories(dir_ / "folder.ply");
  const std::string path = (dir_ / "folder.ply").string();
  EXPECT_THAT(LoadError(path).what(), HasSubstr(path));
}

}  // namespace
}  // namespace placewise::scene
