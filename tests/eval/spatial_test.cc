// Per-term accuracy: at σ = 0 every placement of ours satisfies its predicate without collision,
// the naive placer is judged by the same predicates, and a biased detector shows up as a bias.
#include <placewise/eval/spatial.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>
#include "tests/eval/plan_offline.h"

namespace placewise::eval {
namespace {

using nlohmann::json;

using testing::PlanOffline;

Suite TermSuite() {
  // A mug between the plate and the banana: "next to the plate" at a fixed 15 cm along +y lands
  // on the mug.
  const json scene = json::parse(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, -0.05, 0.0]},
                  {"id": "025_mug", "position": [0.05, 0.15, 0.0]},
                  {"id": "011_banana", "position": [-0.2, -0.2, 0.0], "yaw": 0.3},
                  {"id": "013_apple", "position": [0.3, -0.2, 0.0]}], "held": null})");
  json scenarios = json::array();
  const auto simple = [&](const std::string& id, const std::string& command,
                          const std::string& object, const std::string& relation) {
    scenarios.push_back({{"id", id},
                         {"category", "simple"},
                         {"term", relation},
                         {"command", command},
                         {"scene", scene},
                         {"goal", json::array({{{"object", object},
                                                {"relation", relation},
                                                {"reference", "029_plate"}}})}});
  };
  simple("next", "put the banana next to the plate", "011_banana", "next_to");
  simple("behind", "put the banana behind the plate", "011_banana", "behind");
  simple("on", "put the apple on the plate", "013_apple", "on_top_of");
  return ParseSuite(json{{"version", 1}, {"suite", "terms"}, {"scenarios", scenarios}}.dump());
}

const TermStats& Term(const SpatialReport& r, const std::string& term) {
  for (const TermStats& t : r.terms) {
    if (t.term == term) return t;
  }
  throw std::runtime_error("no term " + term);
}

TEST(Spatial, AtZeroNoiseOursAlwaysHoldsAndTheNaivePlacerCollides) {
  SpatialOptions options;
  options.repeat = 2;
  const SpatialReport report = RunSpatial(TermSuite(), PlanOffline, options);
  ASSERT_EQ(report.terms.size(), 3u);
  EXPECT_EQ(report.samples.size(), 6u);
  for (const TermStats& t : report.terms) {
    SCOPED_TRACE(t.term);
    EXPECT_EQ(t.placed, 2);
    EXPECT_DOUBLE_EQ(t.satisfaction, 1.0);
    EXPECT_DOUBLE_EQ(t.collision, 0.0);
    EXPECT_NEAR(t.variance, 0.0, 1e-12);  // deterministic: the same pose twice
    EXPECT_GT(t.grid_ms, 0.0);
  }
  // The naive next_to goes 15 cm along +y from the plate's centre: onto the mug.
  EXPECT_DOUBLE_EQ(Term(report, "next_to").naive_collision, 1.0);
  EXPECT_DOUBLE_EQ(Term(report, "next_to").naive_satisfaction, 0.0);
  // Behind: ours is farther along +x than the plate's centre.
  EXPECT_GT(Term(report, "behind").mean_offset.x(), 0.1);
  // On the plate: above its centre.
  EXPECT_GT(Term(report, "on_top_of").mean_offset.z(), 0.0);
  EXPECT_LT(Term(report, "on_top_of").mean_offset.head<2>().norm(), 0.05);
}

TEST(Spatial, ADetectorThatSeesThePlate3cmOffBiasesThePlacementsBy3cm) {
  SpatialOptions exact;
  exact.repeat = 1;
  exact.time_solvers = false;
  const SpatialReport truth = RunSpatial(TermSuite(), PlanOffline, exact);
  SpatialOptions biased = exact;
  biased.perceive = [](const scene::Scene& s, std::uint64_t) {
    scene::Scene seen = s;
    seen.Find("029_plate")->position.y() += 0.03;
    return seen;
  };
  const SpatialReport shifted = RunSpatial(TermSuite(), PlanOffline, biased);
  // On top of the plate the apple follows the plate it saw.
  EXPECT_NEAR(Term(shifted, "on_top_of").mean_offset.y() - Term(truth, "on_top_of").mean_offset.y(),
              0.03, 0.005);
}

TEST(Spatial, ReportsEveryFormatAndAScatterPerTerm) {
  SpatialOptions options;
  options.repeat = 1;
  const SpatialReport report = RunSpatial(TermSuite(), PlanOffline, options);
  const std::string md = SpatialMarkdown(report);
  EXPECT_THAT(md, ::testing::HasSubstr("| Term | Scenarios | Placed | ΔX (m) | ΔY (m) | ΔZ (m) |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| next_to | 1 | 1/1 |"));
  const json j = json::parse(SpatialJson(report));
  EXPECT_EQ(j["terms"].size(), 3u);
  EXPECT_EQ(j["samples"].size(), 3u);
  const auto dir = std::filesystem::temp_directory_path() / "placewise_spatial_report";
  std::filesystem::remove_all(dir);
  WriteSpatialReport(dir.string(), report);
  for (const char* f : {"spatial.md", "spatial.csv", "spatial.json", "spatial_next_to.png",
                        "spatial_behind.png", "spatial_on_top_of.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
  SpatialOptions bad;
  bad.repeat = 0;
  EXPECT_THROW((void)RunSpatial(TermSuite(), PlanOffline, bad), scene::InputError);
}

}  // namespace
}  // namespace placewise::eval
