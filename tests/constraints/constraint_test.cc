#include <placewise/constraints/constraint.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise::constraints {
namespace {

using ::testing::HasSubstr;

scene::Scene TwoObjects() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                {"id": "011_banana", "position": [-0.2, -0.15, 0.0], "yaw": 0.3}], "held": null})");
}

std::string ErrorOf(const std::string& json, const scene::Scene* scene = nullptr) {
  try {
    ParseConstraintSet(json, scene);
  } catch (const scene::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConstraintSet, ParsesEveryRelationAndOptionalField) {
  const scene::Scene scene = TwoObjects();
  const ConstraintSet set = ParseConstraintSet(R"({"object": "025_mug", "yaw": 0.5, "constraints": [
      {"relation": "left_of", "reference": "029_plate", "frame": "user", "max_gap": 0.15, "gap": 0.04},
      {"relation": "near", "reference": ["029_plate", "011_banana"], "weight": 0.5, "required": false},
      {"relation": "between", "reference": ["029_plate", "011_banana"], "t_min": 0.3, "t_max": 0.7, "max_offset": 0.05},
      {"relation": "in_region", "region": "back_side"},
      {"relation": "far_from", "reference": "011_banana", "min_gap": 0.3},
      {"relation": "behind", "reference": "029_plate", "frame": "object", "max_angle": 0.3}]})",
                                               &scene);
  ASSERT_EQ(set.constraints.size(), 6u);
  EXPECT_EQ(set.object, "025_mug");
  ASSERT_TRUE(set.yaw.has_value());
  EXPECT_DOUBLE_EQ(*set.yaw, 0.5);
  EXPECT_EQ(set.constraints[0].relation, Relation::kLeftOf);
  EXPECT_EQ(set.constraints[0].frame, Frame::kUser);
  EXPECT_DOUBLE_EQ(*set.constraints[0].thresholds.max_gap, 0.15);
  EXPECT_DOUBLE_EQ(LimitsOf(set.constraints[0]).gap, 0.04);
  EXPECT_EQ(set.constraints[1].reference.size(), 2u);
  EXPECT_FALSE(set.constraints[1].required);
  EXPECT_DOUBLE_EQ(set.constraints[1].weight, 0.5);
  EXPECT_DOUBLE_EQ(LimitsOf(set.constraints[2]).t_min, 0.3);
  EXPECT_EQ(set.constraints[3].region, Region::kBackSide);
  EXPECT_DOUBLE_EQ(LimitsOf(set.constraints[4]).min_gap, 0.3);
  EXPECT_EQ(set.constraints[5].frame, Frame::kObject);
}

TEST(ConstraintSet, DefaultThresholdsFollowTheDesignTable) {
  auto limits = [](Relation relation) {
    Constraint c;
    c.relation = relation;
    return LimitsOf(c);
  };
  EXPECT_DOUBLE_EQ(limits(Relation::kLeftOf).max_gap, 0.25);
  EXPECT_DOUBLE_EQ(limits(Relation::kBehind).max_angle, std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(limits(Relation::kNextTo).max_gap, 0.10);
  EXPECT_DOUBLE_EQ(limits(Relation::kNear).max_gap, 0.20);
  EXPECT_DOUBLE_EQ(limits(Relation::kFarFrom).min_gap, 0.35);
  EXPECT_DOUBLE_EQ(limits(Relation::kBetween).t_min, 0.25);
  EXPECT_DOUBLE_EQ(limits(Relation::kBetween).t_max, 0.75);
  EXPECT_DOUBLE_EQ(limits(Relation::kBetween).max_offset, 0.10);
  // Preferred gaps are "a few centimetres" and lie inside the allowed band.
  EXPECT_GT(limits(Relation::kLeftOf).gap, 0.0);
  EXPECT_LE(limits(Relation::kLeftOf).gap, 0.08);
  EXPECT_GE(limits(Relation::kFarFrom).gap, 0.35);
}

TEST(ConstraintSet, UnknownRelationSuggestsTheNearestName) {
  const std::string error = ErrorOf(
      R"({"object": "025_mug", "constraints": [{"relation": "leftof", "reference": "029_plate"}]})");
  EXPECT_THAT(error, HasSubstr("constraints[0].relation"));
  EXPECT_THAT(error, HasSubstr("did you mean \"left_of\"?"));
  EXPECT_THAT(
      ErrorOf(R"({"object": "m", "constraints": [{"relation": "ontopof", "reference": "p"}]})"),
      HasSubstr("\"on_top_of\""));
  EXPECT_THAT(
      ErrorOf(R"({"object": "m", "constraints": [{"relation": "levitate", "reference": "p"}]})"),
      HasSubstr("one of left_of"));
}

TEST(ConstraintSet, BetweenWithOneReferenceSaysItNeedsTwo) {
  const std::string error = ErrorOf(
      R"({"object": "m", "constraints": [{"relation": "between", "reference": ["029_plate"]}]})");
  EXPECT_THAT(error, HasSubstr("between needs two references"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "m", "constraints": [{"relation": "between", "reference": "029_plate"}]})"),
      HasSubstr("needs two"));
}

TEST(ConstraintSet, UnknownReferenceListsTheScenesIds) {
  const scene::Scene scene = TwoObjects();
  const std::string error = ErrorOf(
      R"({"object": "025_mug", "constraints": [{"relation": "near", "reference": "dishes"}]})",
      &scene);
  EXPECT_THAT(error, HasSubstr("reference 'dishes' is not in the scene"));
  EXPECT_THAT(error, HasSubstr("029_plate"));
  EXPECT_THAT(error, HasSubstr("011_banana"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "025_mug", "constraints": [{"relation": "near", "reference": "029_plat"}]})",
          &scene),
      HasSubstr("did you mean \"029_plate\""));
}

TEST(ConstraintSet, FieldErrorsNameTheField) {
  const scene::Scene scene = TwoObjects();
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": [{"relation": "near", "refrence": "p"}]})"),
              HasSubstr("did you mean \"reference\""));
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": [{"relation": "near"}]})"),
              HasSubstr("near needs a reference"));
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": [{"relation": "in_region"}]})"),
              HasSubstr("needs a region"));
  EXPECT_THAT(
      ErrorOf(R"({"object": "m", "constraints": [{"relation": "in_region", "region": "centre"}]})"),
      HasSubstr("did you mean \"center\""));
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": [{"relation": "near", "reference": 3}]})"),
              HasSubstr("constraints[0].reference"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "m", "constraints": [{"relation": "near", "reference": "p", "weight": -1}]})"),
      HasSubstr("constraints[0].weight"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "m", "constraints": [{"relation": "left_of", "reference": "p", "max_angle": 45}]})"),
      HasSubstr("radians"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "m", "constraints": [{"relation": "left_of", "reference": "p", "frame": "camera"}]})"),
      HasSubstr("unknown frame"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "m", "constraints": [{"relation": "near", "reference": "p", "min_gap": 0.3, "max_gap": 0.1}]})"),
      HasSubstr("larger than max_gap"));
  EXPECT_THAT(ErrorOf(R"({"constraints": []})"), HasSubstr("object"));
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": {}})"), HasSubstr("constraints"));
  EXPECT_THAT(ErrorOf(R"({"object": "m", "constraints": [], })"),
              HasSubstr("malformed constraint JSON"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "029_plate", "constraints": [{"relation": "near", "reference": "029_plate"}]})",
          &scene),
      HasSubstr("relative to itself"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "025_mug", "constraints": [{"relation": "on_top_of", "reference": ["029_plate", "011_banana"]}]})",
          &scene),
      HasSubstr("takes one reference"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "025_mug", "constraints": [{"relation": "left_of", "reference": ["029_plate", "011_banana"], "frame": "object"}]})",
          &scene),
      HasSubstr("single reference"));
  EXPECT_THAT(
      ErrorOf(
          R"({"object": "025_mug", "constraints": [{"relation": "near", "reference": ["029_plate", "029_plate"]}]})",
          &scene),
      HasSubstr("appears twice"));
}

TEST(ConstraintSet, WritesWhatItReads) {
  const scene::Scene scene = TwoObjects();
  const std::string text = R"({"object": "025_mug", "yaw": -0.25, "constraints": [
      {"relation": "right_of", "reference": "029_plate", "frame": "user", "max_gap": 0.2},
      {"relation": "near", "reference": ["029_plate", "011_banana"], "weight": 2, "required": false},
      {"relation": "between", "reference": ["029_plate", "011_banana"], "max_offset": 0.05},
      {"relation": "in_region", "region": "left_side", "frame": "user"}]})";
  const ConstraintSet set = ParseConstraintSet(text, &scene);
  EXPECT_EQ(ParseConstraintSet(WriteConstraintSet(set), &scene), set);
}

TEST(ConstraintSet, DescribesConstraintsForPeople) {
  Constraint c;
  c.relation = Relation::kLeftOf;
  c.reference = {"029_plate"};
  EXPECT_EQ(Describe(c), "to the left of 029_plate");
  c.frame = Frame::kUser;
  EXPECT_EQ(Describe(c), "to the left of 029_plate (from the user's side)");
  c = Constraint{};
  c.relation = Relation::kBetween;
  c.reference = {"013_apple", "017_orange"};
  EXPECT_EQ(Describe(c), "between 013_apple and 017_orange");
  c = Constraint{};
  c.relation = Relation::kInRegion;
  c.region = Region::kCenter;
  EXPECT_EQ(Describe(c), "in the centre of the table");
  c = Constraint{};
  c.relation = Relation::kNear;
  c.reference = {"013_apple", "017_orange"};
  EXPECT_EQ(Describe(c), "near [013_apple, 017_orange]");
}

TEST(ConstraintSet, PointsAndNegationsParseAndWriteBack) {
  const ConstraintSet set = ParseConstraintSet(R"({"object": "025_mug", "constraints": [
      {"relation": "at", "point": [0.1, -0.2], "tolerance": 0.03},
      {"relation": "inside", "reference": "024_bowl", "not": true}]})");
  ASSERT_EQ(set.constraints.size(), 2u);
  EXPECT_EQ(set.constraints[0].relation, Relation::kAt);
  EXPECT_DOUBLE_EQ(set.constraints[0].point.y(), -0.2);
  EXPECT_DOUBLE_EQ(LimitsOf(set.constraints[0]).tolerance, 0.03);
  EXPECT_TRUE(set.constraints[1].negated);
  EXPECT_FALSE(SetsHeight(set.constraints[1]));
  EXPECT_EQ(Describe(set.constraints[1]), "not inside 024_bowl");
  EXPECT_EQ(Describe(set.constraints[0]), "within 0.030 m of (0.100, -0.200)");
  EXPECT_EQ(ParseConstraintSet(WriteConstraintSet(set)), set);
  EXPECT_DOUBLE_EQ(LimitsOf(Constraint::At({0, 0}, 0.0)).tolerance, 0.0);
  for (const char* bad : {R"({"relation": "at"})", R"({"relation": "at", "point": [1]})",
                          R"({"relation": "at", "point": [0, 0], "reference": "x"})",
                          R"({"relation": "near", "reference": "x", "point": [0, 0]})",
                          R"({"relation": "near", "reference": "x", "not": "yes"})"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(ParseConstraintSet(std::string(R"({"object": "o", "constraints": [)") + bad +
                                    "]}"),
                 scene::InputError);
  }
}

TEST(ConstraintSet, NamesRoundTrip) {
  for (Relation relation : AllRelations())
    EXPECT_EQ(RelationNamed(RelationName(relation)), relation);
  for (const std::string& name : RegionNames()) EXPECT_EQ(RegionName(*RegionNamed(name)), name);
  EXPECT_EQ(FrameNamed("user"), Frame::kUser);
  EXPECT_FALSE(RelationNamed("Left_Of").has_value());
}

}  // namespace
}  // namespace placewise::constraints
