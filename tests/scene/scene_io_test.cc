#include <placewise/scene/scene_io.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>

namespace placewise::scene {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kDesignExample = R"({ "version": 1,
  "table": { "size": [0.9, 0.6] },
  "objects": [
    { "id": "029_plate",  "position": [0.05, 0.00, 0.0] },
    { "id": "011_banana", "position": [-0.10, 0.20, 0.0], "yaw": 0.4 },
    { "id": "apple_2", "class": "013_apple", "position": [0.2, -0.1, 0.0] },
    { "id": "box_a", "class": "custom", "shape": { "box": [0.1, 0.1, 0.05] }, "position": [0.3, -0.2, 0] } ],
  "held": null })";

// The InputError that parsing `text` throws; a test failure when it parses or throws another type.
InputError SceneError(const std::string& text) {
  try {
    (void)ParseScene(text);
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what() << "\n" << text;
    return InputError("", "");
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return InputError("", "");
}

// A scene document with the given objects (JSON list items) and optional extra top-level members.
std::string Doc(const std::string& objects, const std::string& extra = "") {
  return R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [)" + objects + "]" + extra +
         "}";
}

json ObjectAt(const std::string& id, double x, double y, double z,
              const std::string& class_id = "") {
  json object = {{"id", id}, {"position", {x, y, z}}};
  if (!class_id.empty()) object["class"] = class_id;
  return object;
}

std::string DocOf(const json& objects) {
  return json{{"version", 1}, {"table", {{"size", {0.9, 0.6}}}}, {"objects", objects}}.dump();
}

std::uint64_t Bits(double value) { return std::bit_cast<std::uint64_t>(value); }

void ExpectSameObject(const Object& a, const Object& b) {
  SCOPED_TRACE(a.id);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.class_id, b.class_id);
  EXPECT_EQ(a.shape, b.shape);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Bits(a.position[i]), Bits(b.position[i])) << "axis " << i;
  EXPECT_EQ(Bits(a.yaw), Bits(b.yaw));
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.categories, b.categories);
  EXPECT_EQ(a.support_inset, b.support_inset);
  EXPECT_EQ(a.is_container(), b.is_container());
  EXPECT_EQ(a.model.get(), b.model.get());
}

void ExpectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(Bits(a.table.size.x()), Bits(b.table.size.x()));
  EXPECT_EQ(Bits(a.table.size.y()), Bits(b.table.size.y()));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) ExpectSameObject(a.objects[i], b.objects[i]);
  ASSERT_EQ(a.held.has_value(), b.held.has_value());
  if (a.held) ExpectSameObject(*a.held, *b.held);
}

Object Posed(Object object, double x, double y, double z, double yaw = 0.0) {
  object.position = Eigen::Vector3d(x, y, z);
  object.yaw = yaw;
  return object;
}

TEST(ParseScene, DesignExample) {
  const Scene scene = ParseScene(kDesignExample);
  EXPECT_EQ(scene.table.size, Eigen::Vector2d(0.9, 0.6));
  EXPECT_THAT(scene.ids(), ElementsAre("029_plate", "011_banana", "apple_2", "box_a"));
  EXPECT_FALSE(scene.held.has_value());

  const Object* plate = scene.Find("029_plate");
  ASSERT_NE(plate, nullptr);
  EXPECT_EQ(plate->class_id, "029_plate");
  EXPECT_EQ(plate->position, Eigen::Vector3d(0.05, 0.0, 0.0));
  EXPECT_EQ(plate->yaw, 0.0);
  EXPECT_TRUE(plate->is_support());
  EXPECT_EQ(plate->name, "plate");

  const Object* banana = scene.Find("011_banana");
  ASSERT_NE(banana, nullptr);
  EXPECT_EQ(banana->yaw, 0.4);
  EXPECT_EQ(banana->color, "yellow");
  EXPECT_TRUE(banana->HasCategory("fruit"));

  const Object* apple = scene.Find("apple_2");
  ASSERT_NE(apple, nullptr);
  EXPECT_EQ(apple->class_id, "013_apple");
  EXPECT_EQ(apple->name, "apple");
  EXPECT_NEAR(apple->height(), 0.0719, 1e-6);

  const Object* box = scene.Find("box_a");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->is_custom());
  EXPECT_EQ(box->shape.kind, ShapeKind::kBox);
  EXPECT_EQ(box->shape.size, Eigen::Vector3d(0.1, 0.1, 0.05));
  EXPECT_TRUE(box->is_support());
  EXPECT_EQ(box->name, "box_a");

  for (const Object& object : scene.objects) {
    EXPECT_EQ(scene.RestingOn(object).kind, Resting::Kind::kTable) << object.id;
  }
  EXPECT_TRUE(scene.ObjectsOn("029_plate").empty());
  EXPECT_EQ(scene.Find("pineapple"), nullptr);
}

TEST(ParseScene, FootprintsFollowThePose) {
  const Scene scene = ParseScene(kDesignExample);
  const Object& box = *scene.Find("box_a");
  const Box2 bounds = BoundingBox(box.Footprint());
  EXPECT_NEAR(bounds.min.x(), 0.25, 1e-6);
  EXPECT_NEAR(bounds.max.x(), 0.35, 1e-6);
  EXPECT_NEAR(bounds.min.y(), -0.25, 1e-6);
  EXPECT_NEAR(bounds.max.y(), -0.15, 1e-6);
  EXPECT_NEAR((box.FootprintCentroid() - Point2(0.3, -0.2)).norm(), 0.0, 1e-6);
  // Turned by 0.4, the banana's long axis (its y) leans towards −x.
  const Object& banana = *scene.Find("011_banana");
  const Box2 turned = BoundingBox(banana.Footprint());
  EXPECT_GT(turned.extent().x(), 0.1089 + 0.01);
  EXPECT_LT(turned.extent().y(), 0.1784 - 0.005);
}

TEST(ParseScene, HeldObjectHasNoPosition) {
  const Scene scene = ParseScene(
      Doc(R"({"id": "029_plate", "position": [0, 0, 0]})", R"(, "held": {"id": "025_mug"})"));
  ASSERT_TRUE(scene.held.has_value());
  EXPECT_EQ(scene.held->id, "025_mug");
  EXPECT_TRUE(scene.held->is_container());
  EXPECT_EQ(scene.held->position, Eigen::Vector3d::Zero());
  EXPECT_THAT(scene.ids(), ElementsAre("029_plate"));
}

TEST(ParseScene, ColourOverrideNamesACatalogColour) {
  const Scene scene = ParseScene(Doc(
      R"({"id": "crate", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "color": "Grey",
          "position": [0, 0, 0]})"));
  EXPECT_EQ(scene.objects.at(0).color, "grey");
  // A file names the catalog's colours; other words for them are the language module's.
  try {
    (void)ParseScene(Doc(
        R"({"id": "crate", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "color": "gray",
            "position": [0, 0, 0]})"));
    FAIL() << "\"gray\" was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects[0].color");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("did you mean \"grey\""));
  }
}

TEST(ParseScene, EmptySceneAndTouchingObjectsAreFine) {
  EXPECT_TRUE(ParseScene(Doc("")).objects.empty());
  const Scene touching = ParseScene(Doc(
      R"({"id": "a", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0, 0, 0]},
             {"id": "b", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0.1, 0, 0]})"));
  EXPECT_EQ(touching.objects.size(), 2u);
}

TEST(ParseScene, YawDecidesWhetherALongBoxFits) {
  const std::string rod =
      R"({"id": "rod", "class": "custom", "shape": {"box": [0.2, 0.02, 0.02]}, "position": [0.38, 0, 0])";
  EXPECT_EQ(SceneError(Doc(rod + "}")).field(), "objects[0].position");
  EXPECT_NO_THROW((void)ParseScene(Doc(rod + R"(, "yaw": 1.5707963267948966})")));
}

TEST(ParseScene, AppleOnThePlateRestsOnTop) {
  const Object plate = MakeObject("029_plate", "029_plate");
  const Scene scene = ParseScene(DocOf(json::array(
      {ObjectAt("029_plate", 0.05, 0.0, 0.0), ObjectAt("013_apple", 0.06, 0.02, plate.top())})));
  const Object& apple = *scene.Find("013_apple");
  const Resting resting = scene.RestingOn(apple);
  EXPECT_EQ(resting.kind, Resting::Kind::kOnTop);
  EXPECT_EQ(resting.id, "029_plate");
  EXPECT_EQ(scene.RestingOn(*scene.Find("029_plate")).kind, Resting::Kind::kTable);
  EXPECT_THAT(scene.ObjectsOn("029_plate"), ElementsAre("013_apple"));
  EXPECT_TRUE(scene.ObjectsOn("013_apple").empty());
}

TEST(ParseScene, AppleInsideTheBowlRestsInside) {
  const Object bowl = MakeObject("024_bowl", "024_bowl");
  ASSERT_TRUE(bowl.is_container());
  EXPECT_NEAR(bowl.InnerBottom(), bowl.top() - 0.05, 1e-12);
  const Scene scene = ParseScene(DocOf(json::array(
      {ObjectAt("024_bowl", -0.2, 0.1, 0.0), ObjectAt("013_apple", -0.2, 0.1, bowl.InnerBottom()),
       ObjectAt("011_banana", 0.2, 0.0, 0.0)})));
  const Resting resting = scene.RestingOn(*scene.Find("013_apple"));
  EXPECT_EQ(resting.kind, Resting::Kind::kInside);
  EXPECT_EQ(resting.id, "024_bowl");
  EXPECT_THAT(scene.ObjectsOn("024_bowl"), ElementsAre("013_apple"));
  EXPECT_TRUE(scene.ObjectsOn("011_banana").empty());
  // Opening of the bowl in the table frame: centred on the bowl, 0.15 across.
  const Box2 opening = BoundingBox(scene.Find("024_bowl")->Opening());
  EXPECT_NEAR(opening.center().x(), -0.2, 1e-9);
  EXPECT_NEAR(opening.extent().x(), 0.15, 1e-9);
  EXPECT_TRUE(scene.Find("011_banana")->Opening().empty());
}

TEST(ParseScene, StackOfTwoBoxes) {
  const Scene scene = ParseScene(Doc(
      R"({"id": "base", "class": "custom", "shape": {"box": [0.2, 0.2, 0.1]}, "position": [0, 0, 0]},
             {"id": "top", "class": "custom", "shape": {"cylinder": {"radius": 0.03, "height": 0.05}},
              "position": [0.02, -0.01, 0.1]})"));
  const Resting resting = scene.RestingOn(*scene.Find("top"));
  EXPECT_EQ(resting.kind, Resting::Kind::kOnTop);
  EXPECT_EQ(resting.id, "base");
  EXPECT_NEAR(scene.Find("top")->top(), 0.15, 1e-6);
}

TEST(ParseScene, ObjectOnTheRimOfThePlateIsRejected) {
  const Object plate = MakeObject("029_plate", "029_plate");
  // 0.12 from the centre: on the plate's footprint, but outside its flat top (inset 0.03).
  const InputError e = SceneError(DocOf(json::array(
      {ObjectAt("029_plate", 0.0, 0.0, 0.0), ObjectAt("013_apple", 0.12, 0.0, plate.top())})));
  EXPECT_EQ(e.field(), "objects[1].position[2]");
  EXPECT_THAT(e.what(), HasSubstr("past the flat top of 029_plate"));
}

TEST(ParseScene, ObjectOnANonSupportIsRejected) {
  const Object apple = MakeObject("013_apple", "013_apple");
  const InputError e = SceneError(DocOf(json::array(
      {ObjectAt("013_apple", 0.0, 0.0, 0.0), ObjectAt("014_lemon", 0.0, 0.0, apple.top())})));
  EXPECT_EQ(e.field(), "objects[1].position[2]");
  EXPECT_THAT(e.what(), HasSubstr("014_lemon"));
  EXPECT_THAT(e.what(), HasSubstr("rests on nothing"));
  EXPECT_THAT(e.what(), HasSubstr("013_apple has no flat top"));
}

TEST(ParseScene, FloatingObjectIsRejected) {
  const InputError e = SceneError(Doc(R"({"id": "013_apple", "position": [0, 0, 0.1]})"));
  EXPECT_EQ(e.field(), "objects[0].position[2]");
  EXPECT_THAT(e.what(), HasSubstr("rests on nothing"));
  // Above a plate, but not at its top.
  const InputError above = SceneError(Doc(R"({"id": "029_plate", "position": [0, 0, 0]},
                                             {"id": "013_apple", "position": [0, 0, 0.1]})"));
  EXPECT_EQ(above.field(), "objects[1].position[2]");
}

TEST(ParseScene, InterpenetratingObjectsAreRejected) {
  const InputError e = SceneError(Doc(R"({"id": "013_apple", "position": [0, 0, 0]},
                        {"id": "apple_2", "class": "013_apple", "position": [0.03, 0, 0]})"));
  EXPECT_EQ(e.field(), "objects[0]");
  EXPECT_THAT(e.what(), HasSubstr("013_apple and apple_2"));
  EXPECT_THAT(e.what(), HasSubstr("objects[1]"));
  EXPECT_THAT(e.what(), HasSubstr("interpenetrate"));
  // A cylinder inside a custom box's footprint, both on the table.
  const InputError box = SceneError(Doc(R"({"id": "029_plate", "position": [0.2, 0, 0]},
             {"id": "box", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0.25, 0, 0]})"));
  EXPECT_EQ(box.field(), "objects[0]");
  EXPECT_THAT(box.what(), HasSubstr("029_plate and box"));
}

TEST(ParseScene, ObjectsAtDifferentHeightsDoNotCollide) {
  // The apple on the box overhangs the plate beside it, but well above the plate's top.
  const Scene scene = ParseScene(Doc(
      R"({"id": "box", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0, 0, 0]},
             {"id": "013_apple", "position": [0.04, 0, 0.1]},
             {"id": "029_plate", "position": [0.18, 0, 0]})"));
  EXPECT_EQ(scene.RestingOn(*scene.Find("013_apple")).id, "box");
}

struct ErrorCase {
  const char* name;
  std::string text;
  std::string field;
  std::string message;  // a substring of what()
};

void PrintTo(const ErrorCase& c, std::ostream* out) { *out << c.name; }

class SceneErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(SceneErrors, NameTheField) {
  const ErrorCase& c = GetParam();
  const InputError e = SceneError(c.text);
  EXPECT_EQ(e.field(), c.field) << e.what();
  EXPECT_THAT(e.what(), HasSubstr(c.message));
  if (!c.field.empty()) {
    EXPECT_THAT(e.what(), ::testing::StartsWith(c.field + ": "));
  }
}

const std::string kApple = R"({"id": "013_apple", "position": [0, 0, 0]})";
const std::string kBox = R"("class": "custom", "position": [0.2, 0.1, 0])";

INSTANTIATE_TEST_SUITE_P(
    ParseScene, SceneErrors,
    ::testing::Values(
        ErrorCase{"MalformedJson", R"({"version": 1, "table": )", "", "line 1, column"},
        ErrorCase{"MalformedJsonLaterLine", "{\n  \"version\": 1,\n  \"objects\": [}\n", "",
                  "line 3"},
        ErrorCase{"NotAnObject", "[1, 2]", "", "JSON object"},
        ErrorCase{"VersionMissing", R"({"table": {"size": [0.9, 0.6]}, "objects": []})", "version",
                  "missing"},
        ErrorCase{"Version2", R"({"version": 2, "table": {"size": [0.9, 0.6]}, "objects": []})",
                  "version", "got 2"},
        ErrorCase{"VersionString",
                  R"({"version": "1", "table": {"size": [0.9, 0.6]}, "objects": []})", "version",
                  "expected 1"},
        ErrorCase{"VersionWrapsAroundInt",
                  R"({"version": 4294967297, "table": {"size": [0.9, 0.6]}, "objects": []})",
                  "version", "expected 1"},
        ErrorCase{"UnknownTopLevelField",
                  R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objcts": []})", "objcts",
                  "did you mean \"objects\""},
        ErrorCase{"TableMissing", R"({"version": 1, "objects": []})", "table", "missing"},
        ErrorCase{"TableNotAnObject", R"({"version": 1, "table": [0.9, 0.6], "objects": []})",
                  "table", "size"},
        ErrorCase{"TableSizeNegative",
                  R"({"version": 1, "table": {"size": [-0.9, 0.6]}, "objects": []})",
                  "table.size[0]", "positive"},
        ErrorCase{"TableSizeZero", R"({"version": 1, "table": {"size": [0.9, 0]}, "objects": []})",
                  "table.size[1]", "positive"},
        ErrorCase{"TableSizeOneNumber",
                  R"({"version": 1, "table": {"size": [0.9]}, "objects": []})", "table.size",
                  "2 numbers"},
        ErrorCase{"TableSizeThreeNumbers",
                  R"({"version": 1, "table": {"size": [0.9, 0.6, 0.7]}, "objects": []})",
                  "table.size", "2 numbers"},
        ErrorCase{"TableSizeNotANumber",
                  R"({"version": 1, "table": {"size": [0.9, "wide"]}, "objects": []})",
                  "table.size[1]", "expected a number"},
        ErrorCase{"TableSizeMisspelt",
                  R"({"version": 1, "table": {"sise": [0.9, 0.6]}, "objects": []})", "table.sise",
                  "did you mean \"size\""},
        ErrorCase{"ObjectsMissing", R"({"version": 1, "table": {"size": [0.9, 0.6]}})", "objects",
                  "missing"},
        ErrorCase{
            "ObjectsNotAList",
            R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": {"id": "013_apple"}})",
            "objects", "list"},
        ErrorCase{"ObjectNotAnObject", Doc(kApple + ", 3"), "objects[1]", "expected an object"},
        ErrorCase{"IdMissing", Doc(R"({"position": [0, 0, 0]})"), "objects[0].id", "missing"},
        ErrorCase{"IdNotAString", Doc(R"({"id": 13, "position": [0, 0, 0]})"), "objects[0].id",
                  "string"},
        ErrorCase{"IdEmpty", Doc(R"({"id": "", "position": [0, 0, 0]})"), "objects[0].id",
                  "non-empty"},
        ErrorCase{"DuplicateId", Doc(kApple + R"(, {"id": "013_apple", "position": [0.2, 0, 0]})"),
                  "objects[1].id", "duplicate id '013_apple'"},
        ErrorCase{"UnknownClassFromId", Doc(R"({"id": "029_plat", "position": [0, 0, 0]})"),
                  "objects[0].id", "did you mean \"029_plate\""},
        ErrorCase{"UnknownClass",
                  Doc(R"({"id": "fruit_1", "class": "013_aple", "position": [0, 0, 0]})"),
                  "objects[0].class", "did you mean \"013_apple\""},
        ErrorCase{"UnknownClassFarFromAny", Doc(R"({"id": "zebra", "position": [0, 0, 0]})"),
                  "objects[0].id", "unknown class 'zebra'"},
        ErrorCase{"ClassNotAString", Doc(R"({"id": "a", "class": 13, "position": [0, 0, 0]})"),
                  "objects[0].class", "string"},
        ErrorCase{"MisspeltPosition", Doc(R"({"id": "013_apple", "posiiton": [0, 0, 0]})"),
                  "objects[0].posiiton", "did you mean \"position\""},
        ErrorCase{"PositionMissing", Doc(R"({"id": "013_apple"})"), "objects[0].position",
                  "missing"},
        ErrorCase{"PositionTwoNumbers", Doc(R"({"id": "013_apple", "position": [0, 0]})"),
                  "objects[0].position", "[x, y, z]"},
        ErrorCase{"PositionNanString", Doc(R"({"id": "013_apple", "position": ["NaN", 0, 0]})"),
                  "objects[0].position[0]", "expected a number, got string"},
        ErrorCase{"PositionNull", Doc(R"({"id": "013_apple", "position": [0, null, 0]})"),
                  "objects[0].position[1]", "expected a number, got null"},
        ErrorCase{"PositionOverflow", Doc(R"({"id": "013_apple", "position": [1e999, 0, 0]})"),
                  "objects[0].position[0]", "1e999"},
        ErrorCase{"PositionNegativeOverflow",
                  Doc(kApple +
                      R"(, {"id": "apple_2", "class": "013_apple", "position": [0.2, 0, -1e999]})"),
                  "objects[1].position[2]", "-1e999"},
        ErrorCase{"TableSizeOverflow",
                  R"({"version": 1, "table": {"size": [0.9, 6e308]}, "objects": []})",
                  "table.size[1]", "6e308"},
        ErrorCase{"YawNotANumber",
                  Doc(R"({"id": "013_apple", "position": [0, 0, 0], "yaw": "north"})"),
                  "objects[0].yaw", "expected a number"},
        ErrorCase{"YawOverflow", Doc(R"({"id": "013_apple", "position": [0, 0, 0], "yaw": 1e400})"),
                  "objects[0].yaw", "1e400"},
        ErrorCase{"CustomWithoutShape", Doc(R"({"id": "box", )" + kBox + "}"), "objects[0].shape",
                  "needs a shape"},
        ErrorCase{
            "CatalogClassWithShape",
            Doc(R"({"id": "013_apple", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0, 0, 0]})"),
            "objects[0].shape", "only objects of class \"custom\""},
        ErrorCase{"ShapeNotAnObject",
                  Doc(R"({"id": "box", "shape": [0.1, 0.1, 0.1], )" + kBox + "}"),
                  "objects[0].shape", "expected an object"},
        ErrorCase{"NegativeBoxSize",
                  Doc(R"({"id": "box", "shape": {"box": [0.1, -0.1, 0.1]}, )" + kBox + "}"),
                  "objects[0].shape.box[1]", "positive"},
        ErrorCase{"BoxTwoNumbers",
                  Doc(R"({"id": "box", "shape": {"box": [0.1, 0.1]}, )" + kBox + "}"),
                  "objects[0].shape.box", "[sx, sy, sz]"},
        ErrorCase{"CylinderRadiusZero",
                  Doc(R"({"id": "can", "shape": {"cylinder": {"radius": 0, "height": 0.1}}, )" +
                      kBox + "}"),
                  "objects[0].shape.cylinder.radius", "positive"},
        ErrorCase{"CylinderHeightMissing",
                  Doc(R"({"id": "can", "shape": {"cylinder": {"radius": 0.03}}, )" + kBox + "}"),
                  "objects[0].shape.cylinder.height", "missing"},
        ErrorCase{"CylinderMisspeltRadius",
                  Doc(R"({"id": "can", "shape": {"cylinder": {"raduis": 0.03, "height": 0.1}}, )" +
                      kBox + "}"),
                  "objects[0].shape.cylinder.raduis", "did you mean \"radius\""},
        ErrorCase{
            "TwoShapeKinds",
            Doc(R"({"id": "box", "shape": {"box": [0.1, 0.1, 0.1], "cylinder": {"radius": 0.1, "height": 0.1}}, )" +
                kBox + "}"),
            "objects[0].shape", "exactly one"},
        ErrorCase{"MisspeltShapeKind",
                  Doc(R"({"id": "box", "shape": {"bx": [0.1, 0.1, 0.1]}, )" + kBox + "}"),
                  "objects[0].shape.bx", "did you mean \"box\""},
        ErrorCase{"MeshMissing",
                  Doc(R"({"id": "thing", "shape": {"mesh": "/nonexistent/placewise/thing.ply"}, )" +
                      kBox + "}"),
                  "objects[0].shape.mesh", "/nonexistent/placewise/thing.ply"},
        ErrorCase{
            "MeshScaleNegative",
            Doc(R"({"id": "thing", "shape": {"mesh": "thing.ply", "scale": -1}, )" + kBox + "}"),
            "objects[0].shape.scale", "positive"},
        ErrorCase{"UnknownColour",
                  Doc(R"({"id": "013_apple", "position": [0, 0, 0], "color": "pink"})"),
                  "objects[0].color", "unknown colour 'pink'"},
        ErrorCase{"OffTheTable", Doc(R"({"id": "013_apple", "position": [0.44, 0, 0]})"),
                  "objects[0].position", "off the table"},
        ErrorCase{"OffTheTableEntirely",
                  Doc(kApple + R"(, {"id": "011_banana", "position": [0, 2, 0]})"),
                  "objects[1].position", "011_banana is off the table"},
        ErrorCase{"BelowTheTable", Doc(R"({"id": "013_apple", "position": [0, 0, -0.01]})"),
                  "objects[0].position[2]", "below the table"},
        ErrorCase{"Floating", Doc(R"({"id": "013_apple", "position": [0, 0, 0.1]})"),
                  "objects[0].position[2]", "rests on nothing"},
        ErrorCase{
            "Interpenetrating",
            Doc(kApple + R"(, {"id": "apple_2", "class": "013_apple", "position": [0.03, 0, 0]})"),
            "objects[0]", "interpenetrate"},
        ErrorCase{"HeldWithPosition",
                  Doc(kApple, R"(, "held": {"id": "025_mug", "position": [0, 0, 0]})"),
                  "held.position", "no position"},
        ErrorCase{"HeldAlsoOnTheTable", Doc(kApple, R"(, "held": {"id": "013_apple"})"), "held.id",
                  "both held and on the table"},
        ErrorCase{"HeldUnknownClass", Doc(kApple, R"(, "held": {"id": "025_mugg"})"), "held.id",
                  "did you mean \"025_mug\""},
        ErrorCase{"HeldNotAnObject", Doc(kApple, R"(, "held": "025_mug")"), "held",
                  "has no position: {\"id\": \"011_banana\"}"}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.name); });

TEST(ParseScene, MalformedJsonHasNoFieldButALocation) {
  const InputError e = SceneError("{\"version\": 1,\n \"table\": {\"size\": [0.9, 0.6]},\n oops}");
  EXPECT_EQ(e.field(), "");
  EXPECT_THAT(e.what(), HasSubstr("malformed scene JSON"));
  EXPECT_THAT(e.what(), HasSubstr("line 3"));
  EXPECT_THAT(e.what(), HasSubstr("column"));
}

TEST(ParseScene, UnknownColourSuggestsAndListsColours) {
  const InputError e =
      SceneError(Doc(R"({"id": "013_apple", "position": [0, 0, 0], "color": "yelow"})"));
  EXPECT_THAT(e.what(), HasSubstr("did you mean \"yellow\""));
  EXPECT_THAT(e.what(), HasSubstr("known: "));
}

TEST(ParseScene, GeometryChecksCanBeTurnedOff) {
  SceneReadOptions options;
  options.check_geometry = false;
  const Scene scene = ParseScene(Doc(R"({"id": "013_apple", "position": [0, 0, 0.1]})"), options);
  EXPECT_EQ(scene.RestingOn(scene.objects.at(0)).kind, Resting::Kind::kNothing);
  EXPECT_THROW(ValidateScene(scene), InputError);
}

Scene RoundTripScene() {
  Scene scene;
  scene.table.size = Eigen::Vector2d(0.9, 0.1 * 6.0);  // 0.6000000000000001
  const Object plate = MakeObject("029_plate", "029_plate");
  scene.objects.push_back(Posed(plate, 0.1 + 0.2, 1.0 / 30.0, 0.0, 0.1 * 3.0));
  scene.objects.push_back(
      Posed(MakeObject("013_apple", "013_apple"), 0.3, 1.0 / 30.0, plate.top(), 2.0 / 3.0));
  scene.objects.push_back(
      Posed(MakeObject("011_banana", "011_banana"), -0.2, 0.15, 0.0, std::nextafter(1.0, 2.0)));
  Object box = MakeCustomObject("box_a", Shape::Box(0.1, 0.07, 1.0 / 21.0));
  box.color = "blue";
  scene.objects.push_back(Posed(box, -0.3, -0.2, 0.0, -std::numbers::pi / 7));
  scene.objects.push_back(
      Posed(MakeCustomObject("can_b", Shape::Cylinder(0.03, 0.1)), 1e-17, -0.2, 0.0, 1e-300));
  Object green = MakeObject("apple_2", "013_apple");
  green.color = "green";
  scene.objects.push_back(Posed(green, -0.1, -0.05, 0.0, -3.0));
  scene.held = MakeObject("025_mug", "025_mug");
  return scene;
}

TEST(WriteScene, RoundTripIsBitForBit) {
  const Scene scene = RoundTripScene();
  ASSERT_NO_THROW(ValidateScene(scene));
  const std::string text = WriteScene(scene);
  const Scene back = ParseScene(text);
  ExpectSameScene(scene, back);
  EXPECT_EQ(WriteScene(back), text);
  EXPECT_EQ(back.RestingOn(*back.Find("013_apple")).kind, Resting::Kind::kOnTop);
}

TEST(WriteScene, WritesVersionOneWithDefaultsLeftOut) {
  const json document = json::parse(WriteScene(RoundTripScene()));
  EXPECT_EQ(document.at("version").get<int>(), 1);
  EXPECT_TRUE(document.at("held").is_object());
  EXPECT_FALSE(document.at("held").contains("position"));
  const json& objects = document.at("objects");
  ASSERT_EQ(objects.size(), 6u);
  EXPECT_FALSE(objects[0].contains("class"));  // class == id
  EXPECT_EQ(objects[5].at("class").get<std::string>(), "013_apple");
  EXPECT_EQ(objects[5].at("color").get<std::string>(), "green");
  EXPECT_FALSE(objects[1].contains("color"));  // the catalog's colour
  EXPECT_EQ(objects[3].at("shape").at("box")[0].get<double>(), 0.1);
  EXPECT_EQ(objects[4].at("shape").at("cylinder").at("radius").get<double>(), 0.03);
  EXPECT_TRUE(json::parse(WriteScene(Scene{})).at("held").is_null());
}

TEST(WriteScene, DesignExampleRoundTrips) {
  const Scene scene = ParseScene(kDesignExample);
  ExpectSameScene(scene, ParseScene(WriteScene(scene)));
}

class SceneFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("placewise_scene_io_test_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(SceneFileTest, MissingFileNamesThePath) {
  const std::string path = (dir_ / "no_such_scene.json").string();
  try {
    (void)ReadSceneFile(path);
    FAIL() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "scene");
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST_F(SceneFileTest, WriteAndReadBack) {
  const Scene scene = RoundTripScene();
  const std::string path = (dir_ / "scene.json").string();
  WriteSceneFile(scene, path);
  ExpectSameScene(scene, ReadSceneFile(path));
  EXPECT_EQ(ReadTextFile(path), WriteScene(scene));
}

TEST_F(SceneFileTest, ErrorsNameTheFieldAndTheFile) {
  const std::string path = Write("bad.json", Doc(R"({"id": "029_plat", "position": [0, 0, 0]})"));
  try {
    (void)ReadSceneFile(path);
    FAIL() << "read a bad scene";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects[0].id");
    EXPECT_THAT(e.what(), HasSubstr("029_plate"));
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

TEST_F(SceneFileTest, RelativeMeshPathsAreTakenFromTheSceneFolder) {
  Write("wedge.obj",
        "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string path = Write(
      "scene.json",
      Doc(R"({"id": "wedge", "class": "custom", "shape": {"mesh": "wedge.obj"}, "position": [0, 0, 0]})"));
  const Scene scene = ReadSceneFile(path);
  const Object& wedge = scene.objects.at(0);
  EXPECT_EQ(wedge.shape.kind, ShapeKind::kMesh);
  EXPECT_EQ(std::filesystem::path(wedge.shape.mesh_path), dir_ / "wedge.obj");
  EXPECT_NEAR(wedge.height(), 0.1, 1e-6);
  EXPECT_FALSE(wedge.is_support());
  // A mesh's size is its bounding box, so that writers and checks see the real extent.
  EXPECT_NEAR(wedge.shape.size.x(), 0.1, 1e-6);
}

TEST(MakeObject, UnknownClassSuggestsTheNearest) {
  try {
    (void)MakeObject("x", "013_appel");
    FAIL() << "made an unknown class";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "class");
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"013_apple\""));
  }
}

TEST(Table, InsideMargin) {
  Table table;
  table.size = Eigen::Vector2d(1.0, 0.5);
  EXPECT_NEAR(table.InsideMargin(RectanglePolygon(Point2(-0.1, -0.1), Point2(0.1, 0.1))), 0.15,
              1e-12);
  EXPECT_NEAR(table.InsideMargin(RectanglePolygon(Point2(0.4, -0.1), Point2(0.6, 0.1))), -0.1,
              1e-12);
  EXPECT_EQ(Area(table.Polygon()), 0.5);
}

// The scenes the README and the demos use must stay valid as the checks evolve.
TEST(ShippedScenes, EveryFileUnderScenesIsValid) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PLACEWISE_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const Scene scene = ReadSceneFile(entry.path().string());
    EXPECT_FALSE(scene.objects.empty());
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(Keepout, AddingOneOverAnObjectNamesItAndAddingAgainReplaces) {
  Scene scene = ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "position": [-0.3, 0.0, 0.0]}]})");
  try {
    AddKeepout(scene, {"robot base", RectanglePolygon({-0.45, -0.1}, {-0.3, 0.1})});
    FAIL() << "an apple under the base was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects[0].position");
    EXPECT_THAT(e.message(), ::testing::HasSubstr("013_apple stands where the robot base is"));
  }
  EXPECT_TRUE(scene.keepouts.empty());
  AddKeepout(scene, {"robot base", RectanglePolygon({-0.45, -0.1}, {-0.36, 0.1})});
  AddKeepout(scene, {"robot base", RectanglePolygon({-0.45, -0.1}, {-0.4, 0.1})});
  ASSERT_EQ(scene.keepouts.size(), 1u);
  EXPECT_NEAR(BoundingBox(scene.keepouts[0].footprint).max.x(), -0.4, 1e-12);
  // Not part of the file.
  EXPECT_EQ(WriteScene(scene).find("robot base"), std::string::npos);
}

}  // namespace
}  // namespace placewise::scene
