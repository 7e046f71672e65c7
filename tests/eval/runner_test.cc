// The runner: each run judged and recorded; reports in their formats; shards merge into the
// same table as one run; seeds do not depend on sharding; the true final scene under noise.
#include <placewise/eval/runner.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <placewise/scene/error.h>
#include "tests/eval/plan_offline.h"

namespace placewise::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

// The offline planner with immediate moves, a fresh one per run (as the CLI makes them).
using testing::PlanOffline;

Suite SmallSuite() {
  const json scene = json::parse(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                  {"id": "024_bowl", "position": [0.2, 0.17, 0.0]},
                  {"id": "011_banana", "position": [-0.15, -0.15, 0.0], "yaw": 0.3},
                  {"id": "013_apple", "position": [0.25, -0.18, 0.0]}], "held": null})");
  json scenarios = json::array();
  const auto simple = [&](const std::string& id, const std::string& command,
                          const std::string& object, const std::string& relation,
                          const std::string& reference) {
    scenarios.push_back(
        {{"id", id},
         {"category", "simple"},
         {"term", relation},
         {"command", command},
         {"scene", scene},
         {"goal",
          json::array({{{"object", object}, {"relation", relation}, {"reference", reference}}})}});
  };
  simple("left", "Place the banana to the left of the plate", "011_banana", "left_of", "029_plate");
  simple("on", "put the apple on the plate", "013_apple", "on_top_of", "029_plate");
  simple("in", "put the apple in the bowl", "013_apple", "inside", "024_bowl");
  // A goal the command does not reach: the planner does what it is told, the goal fails.
  simple("wrong", "put the banana in front of the plate", "011_banana", "behind", "029_plate");
  scenarios.push_back({{"id", "fruits"},
                       {"category", "high_level"},
                       {"command", "make a bowl of fruits"},
                       {"scene", scene},
                       {"goal", json::array({{{"object", {{"category", "fruit"}}},
                                              {"relation", "inside"},
                                              {"reference", "024_bowl"}}})}});
  scenarios.push_back({{"id", "pineapple"},
                       {"category", "infeasible"},
                       {"command", "put the pineapple in the bowl"},
                       {"scene", scene},
                       {"expect", "refusal"}});
  return ParseSuite(json{{"version", 1}, {"suite", "small"}, {"scenarios", scenarios}}.dump());
}

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("placewise_eval_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Dir(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Runner, JudgesEveryRunAndWritesRecordsTranscriptsAndRenders) {
  RunOptions options;
  options.out_dir = Dir("run");
  options.planner_name = "offline";
  options.placer_name = "phrase grammar";
  int calls = 0;
  options.progress = [&](int done, int total, const RunRecord&) {
    ++calls;
    EXPECT_EQ(total, 6);
    EXPECT_LE(done, total);
  };
  const std::vector<RunRecord> records = RunSuite(SmallSuite(), PlanOffline, options);
  ASSERT_EQ(records.size(), 6u);
  EXPECT_EQ(calls, 6);
  std::map<std::string, const RunRecord*> by_id;
  for (const RunRecord& r : records) by_id[r.id] = &r;
  EXPECT_TRUE(by_id["left"]->success) << by_id["left"]->failure;
  EXPECT_TRUE(by_id["on"]->success) << by_id["on"]->failure;
  EXPECT_TRUE(by_id["in"]->success) << by_id["in"]->failure;
  EXPECT_TRUE(by_id["fruits"]->success) << by_id["fruits"]->failure;
  EXPECT_TRUE(by_id["pineapple"]->success) << by_id["pineapple"]->failure;
  EXPECT_TRUE(by_id["pineapple"]->refused);
  EXPECT_FALSE(by_id["wrong"]->success);
  EXPECT_THAT(by_id["wrong"]->failure, HasSubstr("011_banana"));
  EXPECT_GE(by_id["fruits"]->steps, 4);  // two picks and two places at least
  for (const char* sub : {"records/left_r0.json", "transcripts/left_r0.jsonl",
                          "renders/left_before.png", "renders/left_after.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "run" / sub)) << sub;
  }
  // The transcript: a start line, one line per step, an end line.
  std::ifstream transcript(dir_ / "run" / "transcripts" / "left_r0.jsonl");
  std::vector<json> lines;
  for (std::string line; std::getline(transcript, line);) lines.push_back(json::parse(line));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines.front()["type"], "start");
  EXPECT_EQ(lines.front()["placer"], "phrase grammar");
  EXPECT_EQ(lines.back()["type"], "end");
  // Records read back as they were written.
  const RunRecord back = ParseRecord(RecordJson(*by_id["wrong"]));
  EXPECT_EQ(back.failure, by_id["wrong"]->failure);
  EXPECT_EQ(back.seed, by_id["wrong"]->seed);
  EXPECT_EQ(back.goal_failures, by_id["wrong"]->goal_failures);
}

TEST_F(Runner, ReportsInTheirFormats) {
  RunOptions options;
  options.repeat = 2;
  options.jobs = 2;
  const std::vector<RunRecord> records = RunSuite(SmallSuite(), PlanOffline, options);
  ASSERT_EQ(records.size(), 12u);
  const Summary summary = Summarize(records);
  ASSERT_EQ(summary.categories.size(), 5u);
  EXPECT_EQ(summary.categories[0].category, "simple");
  EXPECT_EQ(summary.categories[0].scenarios, 4);
  EXPECT_EQ(summary.categories[0].runs, 8);
  EXPECT_EQ(summary.categories[0].successes, 6);
  EXPECT_DOUBLE_EQ(summary.categories[0].success_rate, 0.75);
  EXPECT_EQ(summary.categories[3].category, "clarification");
  EXPECT_EQ(summary.categories[3].runs, 0);
  EXPECT_EQ(summary.categories[4].category, "total");
  EXPECT_EQ(summary.categories[4].successes, 10);
  ASSERT_EQ(summary.failures.size(), 2u);  // "wrong", twice
  EXPECT_THAT(summary.failures[0], HasSubstr("wrong r0"));

  const std::string md = SummaryMarkdown(summary);
  EXPECT_THAT(md, HasSubstr("| Category | Scenarios | Runs | Success rate | Average steps |"));
  EXPECT_THAT(md, HasSubstr("| simple | 4 | 8 | 75.0 % (6/8) |"));
  EXPECT_THAT(md, HasSubstr("| **total** | 6 | 12 |"));
  const std::string csv = RecordsCsv(records);
  std::istringstream lines(csv);
  int n = 0;
  for (std::string line; std::getline(lines, line);) ++n;
  EXPECT_EQ(n, 13);  // header + one line per run
  EXPECT_THAT(csv, HasSubstr(",put the banana in front of the plate\n"));
  const json j = json::parse(SummaryJson(summary, records));
  EXPECT_EQ(j["categories"][4]["runs"], 12);
  EXPECT_EQ(j["runs"].size(), 12u);
  WriteRunReport(Dir("report"), summary, records);
  for (const char* f : {"summary.md", "summary.csv", "summary.json", "summary.png"})
    EXPECT_GT(fs::file_size(dir_ / "report" / f), 100u) << f;
}

TEST_F(Runner, ShardsMergeIntoTheSameTableAsOneRun) {
  RunOptions whole;
  whole.repeat = 2;
  whole.out_dir = Dir("whole");
  whole.renders = false;
  const Summary one = Summarize(RunSuite(SmallSuite(), PlanOffline, whole));
  EXPECT_FALSE(fs::exists(fs::path(whole.out_dir) / "renders"));  // no renders: no folder
  std::vector<std::string> dirs;
  for (int i = 1; i <= 3; ++i) {
    RunOptions shard = whole;
    shard.shard_index = i;
    shard.shard_count = 3;
    shard.out_dir = Dir("shard" + std::to_string(i));
    const std::vector<RunRecord> part = RunSuite(SmallSuite(), PlanOffline, shard);
    EXPECT_EQ(part.size(), 4u);  // 2 of the 6 scenarios, twice
    dirs.push_back(shard.out_dir);
  }
  const std::vector<RunRecord> merged = MergeRecords(dirs);
  ASSERT_EQ(merged.size(), 12u);
  const Summary two = Summarize(merged);
  EXPECT_EQ(SummaryMarkdown(two), SummaryMarkdown(one));
  // Same seeds, whatever the sharding.
  const std::vector<RunRecord> all = MergeRecords({Dir("whole")});
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].seed, merged[i].seed);
  // A run in two folders is refused, naming it.
  try {
    (void)MergeRecords({Dir("whole"), dirs[0]});
    FAIL() << "a run given twice was merged";
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is in both"));
  }
  EXPECT_THROW((void)MergeRecords({Dir("nothing")}), scene::InputError);
}

TEST_F(Runner, ASessionRunsItsCommandsInOrderOnTheSameScene) {
  const json scene = json::parse(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                  {"id": "011_banana", "position": [-0.15, -0.15, 0.0], "yaw": 0.3},
                  {"id": "013_apple", "position": [0.25, -0.18, 0.0]}], "held": null})");
  const json scenario = {
      {"id", "two"},
      {"category", "simple"},
      {"term", "next_to"},
      {"tags", {"session"}},
      {"commands", {"put the banana on the plate", "put the apple next to the banana"}},
      {"scene", scene},
      {"goal", json::parse(R"([
          {"object": "011_banana", "relation": "on_top_of", "reference": "029_plate"},
          {"object": "013_apple", "relation": "next_to", "reference": "011_banana"}])")}};
  const Suite suite = ParseSuite(
      json{{"version", 1}, {"suite", "s"}, {"scenarios", json::array({scenario})}}.dump());
  const std::vector<RunRecord> records = RunSuite(suite, PlanOffline, {});
  ASSERT_EQ(records.size(), 1u);
  EXPECT_TRUE(records[0].success) << records[0].failure;
  EXPECT_EQ(records[0].command, "put the banana on the plate | put the apple next to the banana");
  EXPECT_GE(records[0].steps, 4);
  const Summary summary = Summarize(records);
  ASSERT_EQ(summary.tags.size(), 1u);
  EXPECT_EQ(summary.tags[0].term, "session");
  EXPECT_EQ(summary.tags[0].successes, 1);
  EXPECT_THAT(SummaryMarkdown(summary), HasSubstr("| session | 1 | 100.0 % (1/1) |"));
}

TEST(RunOptions, AreChecked) {
  RunOptions o;
  o.shard_index = 3;
  o.shard_count = 2;
  EXPECT_THROW(o.Validate(), scene::InputError);
  o = {};
  o.repeat = 0;
  EXPECT_THROW(o.Validate(), scene::InputError);
  o = {};
  o.jobs = 0;
  EXPECT_THROW(o.Validate(), scene::InputError);
  EXPECT_NE(RunSeed(1, "a", 0), RunSeed(1, "a", 1));
  EXPECT_NE(RunSeed(1, "a", 0), RunSeed(2, "a", 0));
  EXPECT_NE(RunSeed(1, "a", 0), RunSeed(1, "b", 0));
  EXPECT_EQ(RunSeed(7, "a", 3), RunSeed(7, "a", 3));
}

TEST(TrueFinalScene, MovedObjectsLandWhereTheyWerePutTheRestStaysTrue) {
  const Suite suite = SmallSuite();
  const scene::Scene& truth = suite.scenarios[0].scene;
  scene::Scene seen = truth;  // the detector saw every object 1 cm off
  for (scene::Object& o : seen.objects) o.position.x() += 0.01;
  scene::Scene after = seen;
  after.Find("011_banana")->position = {0.05, 0.2, 0.0};
  const scene::Scene final_scene = TrueFinalScene(truth, seen, after);
  EXPECT_TRUE(final_scene.Find("011_banana")->position.isApprox(Eigen::Vector3d(0.05, 0.2, 0.0)));
  EXPECT_TRUE(final_scene.Find("029_plate")->position.isApprox(truth.Find("029_plate")->position));
  EXPECT_EQ(final_scene.objects.size(), truth.objects.size());
}

}  // namespace
}  // namespace placewise::eval
