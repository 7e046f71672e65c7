#include <placewise/scene/catalog.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <placewise/scene/error.h>

namespace placewise::scene {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

nlohmann::json ReadModelsFile() {
  const std::string path = PLACEWISE_SOURCE_DIR "/scene/data/ycb_models.json";
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

const CatalogEntry& Entry(const std::string& class_id) {
  const CatalogEntry* entry = Catalog::Builtin().Find(class_id);
  if (entry == nullptr) throw std::runtime_error("no catalog entry " + class_id);
  return *entry;
}

TEST(Catalog, EveryClassOfBothModelSetsIsPresent) {
  const nlohmann::json models = ReadModelsFile();
  const Catalog& catalog = Catalog::Builtin();
  int classes = 0;
  for (const std::string set_name : {"ycbv", "ycb_ichores"}) {
    ASSERT_TRUE(models.at("sets").contains(set_name));
    for (const auto& [class_id, model] : models.at("sets").at(set_name).items()) {
      const CatalogEntry* entry = catalog.Find(class_id);
      ASSERT_NE(entry, nullptr) << set_name << " class " << class_id << " is missing";
      EXPECT_EQ(entry->class_id, class_id);
      ASSERT_TRUE(entry->model_frames.count(set_name))
          << class_id << " lacks its " << set_name << " box";
      const ModelFrame& frame = entry->model_frames.at(set_name);
      EXPECT_EQ(frame.bop_id, model.at("bop_id").get<int>()) << class_id;
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(frame.size[i], model.at("size")[i].get<double>()) << class_id << " size " << i;
        EXPECT_EQ(frame.bbox_min[i], model.at("bbox_min")[i].get<double>()) << class_id;
      }
      ++classes;
    }
  }
  EXPECT_EQ(classes, 41);
  // 21 ycbv classes and 20 ycb_ichores classes, 29 distinct.
  EXPECT_EQ(catalog.entries().size(), 29u);
  EXPECT_EQ(catalog.class_ids().size(), catalog.entries().size());
  EXPECT_EQ(catalog.Find("999_unicorn"), nullptr);
}

TEST(Catalog, SizesComeFromYcbIchoresWhereItHasTheClassElseYcbv) {
  const nlohmann::json sets = ReadModelsFile().at("sets");
  for (const CatalogEntry& entry : Catalog::Builtin().entries()) {
    const bool in_ichores = sets.at("ycb_ichores").contains(entry.class_id);
    const nlohmann::json& model =
        sets.at(in_ichores ? "ycb_ichores" : "ycbv").at(entry.class_id).at("size");
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(entry.shape.size[i], model[i].get<double>()) << entry.class_id << " axis " << i;
    }
  }
  // Spot checks: the plate is only in ycb_ichores, the drill only in ycbv, the mug's height
  // differs between the sets.
  EXPECT_DOUBLE_EQ(Entry("029_plate").shape.size.x(), 0.2601);
  EXPECT_DOUBLE_EQ(Entry("035_power_drill").shape.size.y(), 0.1874);
  EXPECT_DOUBLE_EQ(Entry("025_mug").shape.size.z(), 0.0813);
  EXPECT_DOUBLE_EQ(Entry("002_master_chef_can").shape.size.x(), 0.1025);
}

TEST(Catalog, PrimitivesFitTheObjects) {
  EXPECT_EQ(Entry("011_banana").shape.kind, ShapeKind::kEllipsoid);
  EXPECT_EQ(Entry("029_plate").shape.kind, ShapeKind::kCylinder);
  EXPECT_EQ(Entry("003_cracker_box").shape.kind, ShapeKind::kBox);
}

TEST(Catalog, CategoryIdsAreTheTenCategories) {
  EXPECT_THAT(
      Catalog::Builtin().category_ids(),
      ::testing::UnorderedElementsAre("fruit", "citrus", "dish", "container", "drink ware",
                                      "condiment", "canned food", "snack box", "cleaning", "tool"));
}

TEST(Catalog, CategoriesAreAssignedSensibly) {
  EXPECT_TRUE(Entry("011_banana").HasCategory("fruit"));
  EXPECT_FALSE(Entry("011_banana").HasCategory("citrus"));
  for (const char* id : {"013_apple", "015_peach", "016_pear", "018_plum"}) {
    EXPECT_TRUE(Entry(id).HasCategory("fruit")) << id;
    EXPECT_FALSE(Entry(id).HasCategory("citrus")) << id;
  }
  for (const char* id : {"014_lemon", "017_orange"}) {
    EXPECT_TRUE(Entry(id).HasCategory("fruit")) << id;
    EXPECT_TRUE(Entry(id).HasCategory("citrus")) << id;
  }
  EXPECT_TRUE(Entry("029_plate").HasCategory("dish"));
  EXPECT_TRUE(Entry("024_bowl").HasCategory("dish"));
  EXPECT_TRUE(Entry("024_bowl").HasCategory("container"));
  EXPECT_TRUE(Entry("025_mug").HasCategory("drink ware"));
  EXPECT_TRUE(Entry("025_mug").HasCategory("container"));
  EXPECT_FALSE(Entry("025_mug").HasCategory("dish"));
  EXPECT_TRUE(Entry("006_mustard_bottle").HasCategory("condiment"));
  EXPECT_TRUE(Entry("005_tomato_soup_can").HasCategory("canned food"));
  EXPECT_TRUE(Entry("010_potted_meat_can").HasCategory("canned food"));
  EXPECT_TRUE(Entry("003_cracker_box").HasCategory("snack box"));
  EXPECT_TRUE(Entry("021_bleach_cleanser").HasCategory("cleaning"));
  EXPECT_TRUE(Entry("035_power_drill").HasCategory("tool"));
  EXPECT_TRUE(Entry("037_scissors").HasCategory("tool"));
  EXPECT_FALSE(Entry("035_power_drill").HasCategory("fruit"));
}

TEST(Catalog, EveryCategoryHasAMember) {
  const Catalog& catalog = Catalog::Builtin();
  for (const std::string& category : catalog.category_ids()) {
    int members = 0;
    for (const CatalogEntry& entry : catalog.entries()) members += entry.HasCategory(category);
    EXPECT_GT(members, 0) << category;
  }
}

TEST(Catalog, Colours) {
  const Catalog& catalog = Catalog::Builtin();
  EXPECT_EQ(Entry("011_banana").color, "yellow");
  EXPECT_EQ(Entry("014_lemon").color, "yellow");
  EXPECT_EQ(Entry("017_orange").color, "orange");
  EXPECT_EQ(Entry("013_apple").color, "red");
  EXPECT_EQ(Entry("016_pear").color, "green");
  EXPECT_EQ(Entry("035_power_drill").color, "black");
  EXPECT_EQ(catalog.ColorNamed("yellow"), "yellow");
  EXPECT_EQ(catalog.ColorNamed("Yellow"), "yellow");
  // Synonyms ("gray") are words, the language module's; the catalog knows its own names.
  EXPECT_EQ(catalog.ColorNamed("gray"), std::nullopt);
  EXPECT_EQ(catalog.ColorNamed("pink"), std::nullopt);
  EXPECT_EQ(catalog.ColorNamed("banana"), std::nullopt);
  EXPECT_EQ(catalog.ColorRgb("yellow"), Eigen::Vector3i(240, 210, 40));
  EXPECT_EQ(catalog.ColorRgb("red"), Eigen::Vector3i(200, 45, 40));
  // An unknown colour draws in neutral grey rather than failing.
  EXPECT_EQ(catalog.ColorRgb("pink"), Eigen::Vector3i(160, 160, 160));
  EXPECT_EQ(catalog.color_names().size(), 10u);
  for (const CatalogEntry& entry : catalog.entries()) {
    EXPECT_EQ(catalog.ColorNamed(entry.color), entry.color) << entry.class_id;
  }
}

TEST(Catalog, SupportAndContainerFlags) {
  const CatalogEntry& plate = Entry("029_plate");
  EXPECT_TRUE(plate.is_support());
  EXPECT_DOUBLE_EQ(*plate.support_inset, 0.03);
  EXPECT_FALSE(plate.container.has_value());

  EXPECT_FALSE(Entry("013_apple").is_support());
  EXPECT_FALSE(Entry("013_apple").container.has_value());
  EXPECT_FALSE(Entry("011_banana").is_support());
  EXPECT_TRUE(Entry("003_cracker_box").is_support());

  const CatalogEntry& bowl = Entry("024_bowl");
  ASSERT_TRUE(bowl.container.has_value());
  EXPECT_FALSE(bowl.is_support());
  EXPECT_DOUBLE_EQ(bowl.container->opening.x(), 0.15);
  EXPECT_DOUBLE_EQ(bowl.container->opening.y(), 0.15);
  EXPECT_DOUBLE_EQ(bowl.container->depth, 0.05);
  EXPECT_LT(bowl.container->depth, bowl.shape.size.z());
  EXPECT_LT(bowl.container->opening.x(), bowl.shape.size.x());

  const CatalogEntry& mug = Entry("025_mug");
  ASSERT_TRUE(mug.container.has_value());
  EXPECT_DOUBLE_EQ(mug.container->center.x(), -0.0135);
  EXPECT_DOUBLE_EQ(mug.container->depth, 0.075);
  EXPECT_TRUE(mug.graspable);
}

// A minimal pair of documents that parses; each malformed variant below breaks one thing.
constexpr const char* kModels = R"({"sets": {"s": {"1_thing": {"bop_id": 1,
    "size": [0.1, 0.2, 0.3], "bbox_min": [-0.05, -0.1, 0.0]}}}})";

std::string Annotations(const std::string& class_spec,
                        const std::string& categories = R"(["fruit"])") {
  return R"({"colors": {"red": [200, 45, 40]}, "categories": )" + categories +
         R"(, "classes": {"1_thing": )" + class_spec + "}}";
}

constexpr const char* kGoodClass =
    R"({"name": "thing", "categories": ["fruit"], "color": "red",
        "primitive": "box", "container": {"opening": [0.05, 0.04], "depth": 0.02}})";

InputError ParseError(const std::string& models, const std::string& annotations) {
  try {
    (void)Catalog::Parse(models, annotations);
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return InputError("", "");
  }
  ADD_FAILURE() << "parsed without error:\n" << models << "\n" << annotations;
  return InputError("", "");
}

TEST(CatalogParse, MinimalDocumentsParse) {
  const Catalog catalog = Catalog::Parse(kModels, Annotations(kGoodClass));
  ASSERT_EQ(catalog.entries().size(), 1u);
  const CatalogEntry* thing = catalog.Find("1_thing");
  ASSERT_NE(thing, nullptr);
  EXPECT_EQ(thing->shape.size, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(catalog.HasCategory("fruit"));
  EXPECT_THAT(thing->categories, ElementsAre("fruit"));
  ASSERT_TRUE(thing->container.has_value());
  EXPECT_EQ(thing->container->opening, Eigen::Vector2d(0.05, 0.04));
  EXPECT_EQ(thing->container->center, Eigen::Vector2d::Zero());
}

TEST(CatalogParse, AnnotatedGrasps) {
  const std::string with_grasp =
      R"({"name": "thing", "categories": [], "color": "red", "primitive": "box",
          "grasps": [{"position": [0, 0, 0.2], "approach": [0, 0, -2], "closing": [0, 3, 0],
                      "width": 0.05}]})";
  const Catalog catalog = Catalog::Parse(kModels, Annotations(with_grasp));
  const CatalogEntry* thing = catalog.Find("1_thing");
  ASSERT_EQ(thing->grasps.size(), 1u);
  EXPECT_EQ(thing->grasps[0].approach, Eigen::Vector3d(0, 0, -1));  // normalised
  EXPECT_EQ(thing->grasps[0].closing, Eigen::Vector3d(0, 1, 0));
  EXPECT_DOUBLE_EQ(thing->grasps[0].width, 0.05);

  std::string skew = with_grasp;
  skew.replace(skew.find("[0, 3, 0]"), 9, "[0, 3, 1]");
  EXPECT_THAT(ParseError(kModels, Annotations(skew)).what(), HasSubstr("perpendicular"));
  std::string narrow = with_grasp;
  narrow.replace(narrow.find("0.05}"), 5, "0.0}");
  const InputError e = ParseError(kModels, Annotations(narrow));
  EXPECT_EQ(e.field(), "classes.1_thing.grasps[0].width");
  // The built-in mug has its rim grasps annotated.
  EXPECT_FALSE(Catalog::Builtin().Find("025_mug")->grasps.empty());
}

TEST(CatalogParse, MalformedJson) {
  EXPECT_THAT(ParseError("{\"sets\": ", Annotations(kGoodClass)).what(),
              HasSubstr("malformed JSON"));
  EXPECT_THAT(ParseError(kModels, "{\"colors\": [}").what(), HasSubstr("malformed JSON"));
}

TEST(CatalogParse, NumberTooLargeForADouble) {
  const InputError e = ParseError(R"({"sets": {"s": {"1_thing": {"bop_id": 1,
      "size": [1e999, 0.2, 0.3], "bbox_min": [-0.05, -0.1, 0.0]}}}})",
                                  Annotations(kGoodClass));
  EXPECT_EQ(e.field(), "catalog");
  EXPECT_THAT(e.what(), HasSubstr("1e999"));
}

TEST(CatalogParse, MissingSections) {
  EXPECT_THAT(ParseError(kModels, R"({"categories": {}, "classes": {}})").what(),
              HasSubstr("colors"));
  EXPECT_THAT(ParseError(kModels, R"({"colors": {}, "classes": {}})").what(),
              HasSubstr("categories"));
  EXPECT_THAT(ParseError(kModels, R"({"colors": {}, "categories": {}})").what(),
              HasSubstr("classes"));
  EXPECT_THAT(ParseError("{}", Annotations(kGoodClass)).what(), HasSubstr("sets"));
  EXPECT_THAT(ParseError("[]", Annotations(kGoodClass)).what(), HasSubstr("catalog"));
}

TEST(CatalogParse, ModelsWithoutSetsAndNoClassesIsAnInputError) {
  const std::string empty = R"({"colors": {}, "categories": {}, "classes": {}})";
  EXPECT_THAT(ParseError("{}", empty).what(), HasSubstr("sets"));
  EXPECT_THAT(ParseError("[1, 2]", empty).what(), HasSubstr("catalog"));
}

TEST(CatalogParse, BadClassSpecs) {
  EXPECT_EQ(ParseError(kModels, Annotations(R"({"name": "thing", "categories": [], "color": "mauve",
                                                "primitive": "box"})"))
                .field(),
            "classes.1_thing.color");
  EXPECT_EQ(ParseError(kModels, Annotations(R"({"name": "thing", "categories": ["veg"],
                                                "color": "red", "primitive": "box"})"))
                .field(),
            "classes.1_thing.categories");
  EXPECT_EQ(ParseError(kModels, Annotations(R"({"name": "thing", "color": "red",
                                                "primitive": "cone"})"))
                .field(),
            "classes.1_thing.primitive");
  EXPECT_EQ(ParseError(kModels, Annotations(R"({"name": "thing", "tags": [3], "color": "red",
                                                "primitive": "box"})"))
                .field(),
            "classes.1_thing.tags");
  EXPECT_EQ(ParseError(kModels, Annotations(R"({"name": "thing", "color": "red", "primitive": "box",
                                                "container": {"opening": [0.1], "depth": 0.02}})"))
                .field(),
            "classes.1_thing.container.opening");
  EXPECT_THAT(ParseError(kModels, Annotations(R"({"color": "red", "primitive": "box"})")).what(),
              HasSubstr("name"));
  EXPECT_THAT(
      ParseError(kModels, Annotations(R"({"name": 5, "color": "red", "primitive": "box"})")).what(),
      HasSubstr("catalog"));
}

TEST(CatalogParse, BadModelBoxes) {
  const std::string good = Annotations(kGoodClass);
  EXPECT_EQ(ParseError(R"({"sets": {"s": {"1_thing": {"bop_id": 1, "size": [0.1, 0.2],
                           "bbox_min": [0, 0, 0]}}}})",
                       good)
                .field(),
            "s.1_thing.size");
  EXPECT_EQ(ParseError(R"({"sets": {"s": {"1_thing": {"bop_id": 1, "size": [0.1, "x", 0.3],
                           "bbox_min": [0, 0, 0]}}}})",
                       good)
                .field(),
            "s.1_thing.size");
  EXPECT_THAT(ParseError(R"({"sets": {"s": {"1_thing": {"size": [0.1, 0.2, 0.3],
                             "bbox_min": [0, 0, 0]}}}})",
                         good)
                  .what(),
              HasSubstr("bop_id"));
}

TEST(CatalogParse, EveryModelClassNeedsAnAnnotationAndViceVersa) {
  const InputError unannotated = ParseError(
      R"({"sets": {"s": {"1_thing": {"bop_id": 1, "size": [0.1, 0.2, 0.3], "bbox_min": [0, 0, 0]},
                         "2_other": {"bop_id": 2, "size": [0.1, 0.2, 0.3], "bbox_min": [0, 0, 0]}}}})",
      Annotations(kGoodClass));
  EXPECT_EQ(unannotated.field(), "catalog.classes");
  EXPECT_THAT(unannotated.what(), HasSubstr("2_other"));

  const InputError no_box = ParseError(R"({"sets": {"s": {}}})", Annotations(kGoodClass));
  EXPECT_EQ(no_box.field(), "classes.1_thing");
  EXPECT_THAT(no_box.what(), HasSubstr("no model set"));
}

}  // namespace
}  // namespace placewise::scene
