// The scene-file side of imports (scene/scene_io): "source" marks an imported scene, whose
// overlaps and small excursions past the table edge are warnings, and whose catalog objects may
// lie on their side as a box. Hand-written files stay strict.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise::scene {
namespace {

using ::testing::HasSubstr;

std::string Imported(const std::string& objects,
                     const std::string& source = R"({"imported_from": "detections D.json"})") {
  return R"({"version": 1, "table": {"size": [0.9, 0.6]}, "source": )" + source +
         R"(, "objects": [)" + objects + "]}";
}

void ExpectError(const std::string& text, const std::string& field, const std::string& message) {
  try {
    (void)ParseScene(text);
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
}

TEST(ImportedScene, SourceIsCheckedStrictly) {
  ExpectError(Imported("", R"("D.json")"), "source", "expected {\"imported_from\"");
  ExpectError(Imported("", R"({"imported": "D.json"})"), "source.imported", "did you mean");
  ExpectError(Imported("", R"({})"), "source.imported_from", "expected a string");
  EXPECT_EQ(ParseScene(Imported("")).imported_from, "detections D.json");
}

TEST(ImportedScene, APastTheEdgeFootprintIsAWarningWhileItsCentreIsOnTheTable) {
  // The apple (0.075 m wide) centred 0.02 m inside the +x edge reaches 0.018 m past it.
  const Scene scene = ParseScene(Imported(R"({"id": "013_apple", "position": [0.43, 0, 0]})"));
  const std::vector<std::string> warnings = ValidateScene(scene);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("013_apple reaches 0.01"));
  ExpectError(Imported(R"({"id": "013_apple", "position": [0.47, 0, 0]})"), "objects[0].position",
              "off the table");
  ExpectError(R"({"version": 1, "table": {"size": [0.9, 0.6]},
                  "objects": [{"id": "013_apple", "position": [0.43, 0, 0]}]})",
              "objects[0].position", "off the table");
}

TEST(ImportedScene, ACatalogObjectLiesAsABox) {
  const Scene scene = ParseScene(Imported(
      R"({"id": "025_mug", "shape": {"box": [0.0931, 0.0813, 0.117]}, "position": [0, 0, 0]})"));
  const Object& mug = scene.objects[0];
  EXPECT_TRUE(mug.lying);
  EXPECT_EQ(mug.class_id, "025_mug");
  EXPECT_EQ(mug.shape.kind, ShapeKind::kBox);
  EXPECT_NEAR(mug.height(), 0.117, 1e-6);  // the model's cloud is single precision
  EXPECT_FALSE(mug.is_container());        // its opening faces sideways
  EXPECT_FALSE(mug.is_support());          // a cylinder on its side has no flat top
  // Written back with its box, read back the same.
  const Scene again = ParseScene(WriteScene(scene));
  EXPECT_TRUE(again.objects[0].lying);
  EXPECT_EQ(again.objects[0].shape, mug.shape);
  // A box-shaped catalog object on its side keeps its flat top.
  const Scene box = ParseScene(Imported(
      R"({"id": "003_cracker_box", "shape": {"box": [0.164, 0.2134, 0.0718]}, "position": [0, 0, 0]})"));
  EXPECT_TRUE(box.objects[0].is_support());
  ExpectError(Imported(R"({"id": "025_mug", "shape": {"cylinder": {"radius": 0.04, "height": 0.1}},
                           "position": [0, 0, 0]})"),
              "objects[0].shape", "takes only {\"box\"");
}

}  // namespace
}  // namespace placewise::scene
