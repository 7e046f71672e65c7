// The `placewise` binary as a user meets it: commands, flags, JSON fields and exit codes of
// the CLI contract (README.md, docs/).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <placewise/scene/scene_io.h>
#include "tests/cli/cli_fixture.h"

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using placewise::testing::CliFixture;
using placewise::testing::RunResult;

class Cli : public CliFixture {
 protected:
  Cli() : CliFixture("placewise_cli_") {}
  void SetUp() override {
    CliFixture::SetUp();
    Write("scene.json", R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                  {"id": "011_banana", "position": [-0.2, -0.15, 0.0], "yaw": 0.3},
                  {"id": "apple_1", "class": "013_apple", "position": [0.3, 0.2, 0.0]},
                  {"id": "apple_2", "class": "013_apple", "position": [0.3, -0.2, 0.0]}], "held": null})");
  }
};

TEST_F(Cli, PlaceWhereAnswersWithTheContractFields) {
  const RunResult run = Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug",
                              "--where", "to the left of the plate", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = run.json();
  for (const char* key : {"object", "position", "yaw", "constraints", "clearance", "solve_ms"}) {
    EXPECT_TRUE(d.contains(key)) << key;
  }
  EXPECT_EQ(d["object"], "025_mug");
  ASSERT_EQ(d["position"].size(), 3u);
  EXPECT_GT(d["position"][1].get<double>(), 0.13);  // left of the plate = +y
  ASSERT_EQ(d["constraints"].size(), 1u);
  EXPECT_EQ(d["constraints"][0]["relation"], "left_of");
  EXPECT_EQ(d["constraints"][0]["reference"], "029_plate");
  EXPECT_TRUE(d["constraints"][0]["holds"].get<bool>());
  EXPECT_GT(d["constraints"][0]["margin"].get<double>(), 0.0);
  EXPECT_GE(d["clearance"].get<double>(), 0.01);
}

TEST_F(Cli, PlaceConstraintsFileAndTheSameAnswerTwice) {
  const std::string constraints = Write(
      "c.json",
      R"({"object": "025_mug", "constraints": [{"relation": "behind", "reference": "029_plate"}]})");
  const std::vector<std::string> args = {"place",   "--scene",       Path("scene.json"), "--object",
                                         "025_mug", "--constraints", constraints,        "--json"};
  const RunResult first = Exec(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_GT(first.json()["position"][0].get<double>(), 0.18);  // behind = +x beyond the plate
  const RunResult second = Exec(args);
  EXPECT_EQ(first.json()["position"], second.json()["position"]);
  EXPECT_EQ(first.json()["yaw"], second.json()["yaw"]);
}

TEST_F(Cli, HumanOutputSaysWhatHolds) {
  const RunResult run = Exec(
      {"place", "--scene", Path("scene.json"), "--object", "mug", "--where", "next to the banana"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("025_mug placed at"));
  EXPECT_THAT(run.out, HasSubstr("holds next to 011_banana"));
}

TEST_F(Cli, UnknownReferenceIsBadInputWithAnErrorObject) {
  const RunResult run = Exec({"place", "--scene", Path("scene.json"), "--object", "011_banana",
                              "--where", "on top of the pineapple", "--json"});
  EXPECT_EQ(run.exit_code, 2);
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["error"]["code"], "unknown_reference");
  EXPECT_THAT(d["error"]["message"].get<std::string>(), HasSubstr("not in the scene"));
  EXPECT_THAT(run.err, HasSubstr("pineapple"));
}

TEST_F(Cli, AmbiguousReferenceListsTheCandidates) {
  const RunResult run = Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug",
                              "--where", "next to the apple", "--json"});
  EXPECT_EQ(run.exit_code, 2);
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["error"]["code"], "ambiguous_reference");
  EXPECT_EQ(d["candidates"], nlohmann::json::array({"apple_1", "apple_2"}));
}

TEST_F(Cli, InfeasibleIsExitThreeWithTheReason) {
  const RunResult run = Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug",
                              "--where", "on top of the banana", "--json"});
  EXPECT_EQ(run.exit_code, 3);
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["error"]["code"], "infeasible");
  EXPECT_THAT(d["error"]["message"].get<std::string>(), HasSubstr("011_banana is not a support"));
  EXPECT_EQ(d["blocking"], nlohmann::json::array({0}));
}

TEST_F(Cli, BadSceneFilesAreExitTwoNamingTheField) {
  const std::string bad =
      Write("bad.json", R"({"version": 1, "table": {"size": [0.9, -1]}, "objects": []})");
  const RunResult run =
      Exec({"place", "--scene", bad, "--object", "025_mug", "--where", "anywhere", "--json"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.json()["error"]["field"], "table.size[1]");
  const RunResult missing =
      Exec({"place", "--scene", Path("nope.json"), "--object", "025_mug", "--where", "anywhere"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nope.json"));
  const RunResult object = Exec(
      {"place", "--scene", Path("scene.json"), "--object", "pineapple", "--where", "anywhere"});
  EXPECT_EQ(object.exit_code, 2);
  EXPECT_THAT(object.err, HasSubstr("unknown object 'pineapple'"));
}

TEST_F(Cli, UsageErrorsAreExitOne) {
  EXPECT_EQ(Exec({}).exit_code, 1);
  EXPECT_EQ(Exec({"place", "--object", "025_mug", "--where", "anywhere"}).exit_code, 1);
  EXPECT_EQ(Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug"}).exit_code, 1);
  EXPECT_EQ(Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug", "--where",
                  "anywhere", "--constraints", Path("c.json")})
                .exit_code,
            1);
  EXPECT_EQ(Exec({"levitate"}).exit_code, 1);
}

TEST_F(Cli, OutSceneHoldsThePlacedObject) {
  const RunResult run = Exec({"place", "--scene", Path("scene.json"), "--object", "017_orange",
                              "--where", "on the plate", "--out-scene", Path("after.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const placewise::scene::Scene after = placewise::scene::ReadSceneFile(Path("after.json"));
  const placewise::scene::Object* orange = after.Find("017_orange");
  ASSERT_NE(orange, nullptr);
  EXPECT_EQ(after.RestingOn(*orange).id, "029_plate");
}

TEST_F(Cli, RenderWritesAPng) {
  const RunResult placed =
      Exec({"place", "--scene", Path("scene.json"), "--object", "025_mug", "--where",
            "behind the plate", "--json", "--render", Path("place.png")});
  ASSERT_EQ(placed.exit_code, 0) << placed.err;
  Write("result.json", placed.out);
  const RunResult render =
      Exec({"render", Path("scene.json"), "--result", Path("result.json"), "-o", Path("out.png")});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  for (const char* name : {"place.png", "out.png"}) {
    std::ifstream png(Path(name), std::ios::binary);
    char signature[8] = {};
    png.read(signature, 8);
    EXPECT_EQ(std::string(signature + 1, 3), "PNG") << name;
  }
  EXPECT_EQ(Exec({"render", Path("scene.json"), "-o", Path("missing_dir/x.png")}).exit_code, 2);
}

TEST_F(Cli, SceneCheckReportsOkOrTheField) {
  const RunResult ok = Exec({"scene", "check", Path("scene.json"), "--json"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(ok.json()["ok"].get<bool>());
  EXPECT_EQ(ok.json()["objects"].size(), 4u);
  const std::string bad = Write("dup.json", R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "a", "class": "013_apple", "position": [0, 0, 0]},
                  {"id": "a", "class": "013_apple", "position": [0.2, 0, 0]}]})");
  const RunResult dup = Exec({"scene", "check", bad});
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_THAT(dup.err, HasSubstr("objects[1].id"));
  EXPECT_THAT(dup.err, HasSubstr("duplicate id"));
}

TEST_F(Cli, CatalogListsEveryClassWithItsFlags) {
  const RunResult run = Exec({"catalog", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = run.json();
  EXPECT_EQ(d.size(), 29u);
  bool saw_plate = false;
  for (const nlohmann::json& c : d) {
    if (c["class"] != "029_plate") continue;
    saw_plate = true;
    EXPECT_TRUE(c["support"].get<bool>());
    EXPECT_FALSE(c["container"].get<bool>());
    EXPECT_EQ(c["categories"], nlohmann::json::array({"dish"}));
  }
  EXPECT_TRUE(saw_plate);
  EXPECT_THAT(Exec({"catalog"}).out, HasSubstr("010_potted_meat_can"));
}

// ---- plan and session ------------------------------------------------------------------------

std::vector<nlohmann::json> JsonLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST_F(Cli, PlanAnswersWithTheContractFieldsAndWritesEverythingAsked) {
  const RunResult run =
      Exec({"plan", "--scene", Path("scene.json"), "Place the banana on the plate", "--json",
            "--out-scene", Path("after.json"), "--transcript", Path("t.jsonl"), "--render",
            Path("shot")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = run.json();
  for (const char* key : {"command", "final_answer", "refused", "steps", "scene"}) {
    EXPECT_TRUE(d.contains(key)) << key;
  }
  EXPECT_EQ(d["refused"], false);
  ASSERT_GE(d["steps"].size(), 3u);
  for (const auto& step : d["steps"]) {
    for (const char* key : {"thought", "action", "action_input", "observation"}) {
      EXPECT_TRUE(step.contains(key)) << key;
    }
  }
  EXPECT_EQ(d["scene"]["version"], 1);
  // The written scene is the final one, and valid.
  const placewise::scene::Scene after = placewise::scene::ReadSceneFile(Path("after.json"));
  const auto* banana = after.Find("011_banana");
  ASSERT_NE(banana, nullptr);
  EXPECT_EQ(after.RestingOn(*banana).id, "029_plate");
  // One start, a line per step, one end.
  const std::vector<nlohmann::json> lines = JsonLines(Path("t.jsonl"));
  ASSERT_EQ(lines.size(), d["steps"].size() + 2);
  EXPECT_EQ(lines.front()["type"], "start");
  EXPECT_EQ(lines.front()["planner"], "offline");
  EXPECT_EQ(lines[1]["type"], "step");
  EXPECT_EQ(lines[1]["action"], "get_object_list");
  EXPECT_TRUE(lines[1].contains("model_ms"));
  EXPECT_EQ(lines.back()["type"], "end");
  EXPECT_EQ(lines.back()["status"], "done");
  EXPECT_GT(fs::file_size(Path("shot_before.png")), 1000u);
  EXPECT_GT(fs::file_size(Path("shot_after.png")), 1000u);
}

TEST_F(Cli, PlanPrintsThePlanBoxAsText) {
  const RunResult run =
      Exec({"plan", "--scene", Path("scene.json"), "put the banana on the plate"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Thought: "));
  EXPECT_THAT(run.out, HasSubstr("Action: pick_object\nAction Input: 011_banana\n"));
  EXPECT_THAT(run.out, HasSubstr("Observation: You have picked up 011_banana."));
  EXPECT_THAT(run.out, HasSubstr("Final Answer: "));
}

TEST_F(Cli, PlanRefusalExitsThreeAndKeepsTheScene) {
  const RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--json",
                              "Place the banana in the bowl", "--out-scene", Path("after.json")});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["refused"], true);
  EXPECT_THAT(d["final_answer"].get<std::string>(),
              HasSubstr("I am not able to perform this action."));
  EXPECT_THAT(d["final_answer"].get<std::string>(), HasSubstr("bowl"));
  EXPECT_EQ(placewise::scene::ReadSceneFile(Path("after.json")).objects.size(), 4u);
}

TEST_F(Cli, PlanModelServerDownExitsFourWithTheStepsSoFar) {
  // Port 9 (discard) on the loopback has no listener here: connection refused at once.
  const RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--json", "--llm",
                              "openai:test-model", "--llm-url", "http://127.0.0.1:9/v1",
                              "--transcript", Path("t.jsonl"), "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 4) << run.err;
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["refused"], true);
  EXPECT_EQ(d["error"]["code"], "model_failed");
  EXPECT_THAT(d["error"]["message"].get<std::string>(), HasSubstr("127.0.0.1:9"));
  EXPECT_EQ(d["scene"]["objects"].size(), 4u);
  const std::vector<nlohmann::json> lines = JsonLines(Path("t.jsonl"));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back()["status"], "model_failed");
}

TEST_F(Cli, PlanBadInputIsExitTwoNamingIt) {
  RunResult run =
      Exec({"plan", "--scene", Path("missing.json"), "--json", "make a bowl of fruits"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("missing.json"));
  run =
      Exec({"plan", "--scene", Path("scene.json"), "--llm", "gpt4", "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("openai:MODEL"));
  run = Exec({"plan", "--scene", Path("scene.json"), "--llm", "openai:x", "--replay",
              Path("none.jsonl"), "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("none.jsonl"));
  run = Exec({"plan", "--scene", Path("scene.json"), "--prompt-dir", Path("nowhere"), "x"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("nowhere"));
  run = Exec({"plan", "--scene", Path("scene.json"), "  "});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("empty"));
}

TEST_F(Cli, PromptDirOverridesAndIsChecked) {
  fs::create_directories(Path("prompts"));
  Write("prompts/planner.txt", "no placeholders here");
  const RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--prompt-dir",
                              Path("prompts"), "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("{tools}"));
}

TEST_F(Cli, SessionActsOnTheEvolvingSceneWithUndoAndSave) {
  Write("input.txt",
        "put the banana on the plate\n"
        ":save " +
            Path("one.json") +
            "\n"
            "give me apple_1\n"
            ":undo\n"
            ":save " +
            Path("two.json") +
            "\n"
            ":render " +
            Path("s.png") +
            "\n"
            ":scene\n"
            ":bogus\n"
            ":quit\n"
            "put the banana in front of me\n");
  const RunResult run = Exec({"session", "--scene", Path("scene.json")}, Path("input.txt"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const placewise::scene::Scene one = placewise::scene::ReadSceneFile(Path("one.json"));
  EXPECT_EQ(one.RestingOn(*one.Find("011_banana")).id, "029_plate");
  // After :undo the apple is back where it was, the banana still on the plate.
  const placewise::scene::Scene two = placewise::scene::ReadSceneFile(Path("two.json"));
  EXPECT_EQ(two.RestingOn(*two.Find("011_banana")).id, "029_plate");
  EXPECT_NEAR(two.Find("apple_1")->position.x(), 0.3, 1e-9);
  EXPECT_NEAR(two.Find("apple_1")->position.y(), 0.2, 1e-9);
  EXPECT_TRUE(fs::exists(Path("s.png")));
  EXPECT_THAT(run.out, HasSubstr("holding nothing"));
  EXPECT_THAT(run.out, HasSubstr("unknown command ':bogus'"));
  // Nothing after :quit runs.
  EXPECT_THAT(run.out, ::testing::Not(HasSubstr("in front of me\nThought")));
}

// ---- questions, parse ------------------------------------------------------------------------

TEST_F(Cli, AnAmbiguousCommandExitsFiveWithTheQuestionAndItsCandidates) {
  const RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--json",
                              "put the apple on the plate", "--out-scene", Path("after.json")});
  EXPECT_EQ(run.exit_code, 5) << run.err;
  const nlohmann::json d = run.json();
  EXPECT_EQ(d["status"], "needs_clarification");
  EXPECT_THAT(d["question"].get<std::string>(), HasSubstr("apple_1"));
  EXPECT_EQ(d["candidates"], (nlohmann::json{"apple_1", "apple_2"}));
  // Nothing moved: the scene written is the scene read.
  const placewise::scene::Scene after = placewise::scene::ReadSceneFile(Path("after.json"));
  EXPECT_NEAR(after.Find("apple_1")->position.x(), 0.3, 1e-9);
  EXPECT_NEAR(after.Find("apple_2")->position.y(), -0.2, 1e-9);
  EXPECT_FALSE(after.held);
}

TEST_F(Cli, ARefusalCarriesItsReasonCode) {
  const RunResult run =
      Exec({"plan", "--scene", Path("scene.json"), "--json", "throw the banana at the wall"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(run.json()["reason"], "unsupported_action");
}

TEST_F(Cli, ParseShowsWhatACommandReadsAs) {
  RunResult run = Exec({"parse", "--scene", Path("scene.json"), "--json",
                        "put the banana left of the plate, but don't move apple_1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json d = run.json();
  ASSERT_EQ(d["frames"].size(), 1u) << d.dump();
  EXPECT_EQ(d["frames"][0]["action"], "place");
  EXPECT_EQ(d["frames"][0]["objects"], (nlohmann::json{"011_banana"}));
  EXPECT_EQ(d["frames"][0]["destination"][0]["relation"], "left_of");
  EXPECT_EQ(d["frames"][0]["destination"][0]["reference"], "029_plate");
  EXPECT_EQ(d["keep"], (nlohmann::json{"apple_1"}));

  run = Exec({"parse", "--scene", Path("scene.json"), "--json", "put the apple on the plate"});
  EXPECT_EQ(run.exit_code, 5);
  EXPECT_EQ(run.json()["candidates"], (nlohmann::json{"apple_1", "apple_2"}));

  run = Exec({"parse", "--scene", Path("scene.json"), "--json", "put the knife on the plate"});
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_EQ(run.json()["refusal"]["reason"], "missing_object");
  EXPECT_THAT(run.json()["refusal"]["message"].get<std::string>(), HasSubstr("knife"));

  run = Exec({"parse", "--scene", Path("scene.json"), "put the banana 15 cm in front of the plate"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("place 011_banana"));
}

TEST_F(Cli, InASessionTheNextLineAnswersTheQuestion) {
  Write("input.txt", "put the apple on the plate\n"
                     "apple_2\n"
                     ":save " + Path("after.json") + "\n");
  const RunResult run = Exec({"session", "--scene", Path("scene.json")}, Path("input.txt"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("apple_1 or apple_2"));
  const placewise::scene::Scene after = placewise::scene::ReadSceneFile(Path("after.json"));
  EXPECT_EQ(after.RestingOn(*after.Find("apple_2")).id, "029_plate");
  EXPECT_EQ(after.RestingOn(*after.Find("apple_1")).kind, placewise::scene::Resting::Kind::kTable);
}

// ---- the arm ---------------------------------------------------------------------------------

TEST_F(Cli, PlanWithTheArmWritesItsTrajectoryAndRenderDrawsIt) {
  const RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--json", "--trajectory",
                              Path("t.json"), "put the banana on the plate"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(Path("t.json"));
  const nlohmann::json t = nlohmann::json::parse(in);
  EXPECT_EQ(t["joint_names"].size(), 7u);
  // pick: transit, approach, the gripper closing, lift; place: transport, lower, the gripper
  // opening, retreat.
  ASSERT_EQ(t["motions"].size(), 8u);
  EXPECT_EQ(t["motions"][2]["kind"], "gripper");
  EXPECT_EQ(t["motions"][2]["opening"].size(), 2u);
  EXPECT_EQ(t["motions"][0]["positions"][0].size(), 7u);
  EXPECT_GT(t["duration"].get<double>(), 0.5);
  const RunResult drawn =
      Exec({"render", Path("scene.json"), "--trajectory", Path("t.json"), "-o", Path("path.png")});
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  EXPECT_GT(fs::file_size(Path("path.png")), 1000u);
  // A trajectory for another robot is refused, naming the problem.
  Write("bad.json", R"({"joint_names": ["a"], "motions": []})");
  const RunResult bad =
      Exec({"render", Path("scene.json"), "--trajectory", Path("bad.json"), "-o", Path("bad.png")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("joint_names"));
}

TEST_F(Cli, ArmFlagsAreChecked) {
  RunResult run = Exec({"plan", "--scene", Path("scene.json"), "--robot", Path("none.urdf"),
                        "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("none.urdf"));
  Write("broken.urdf", "<robot name='x'><link name='a'/>");
  run = Exec({"plan", "--scene", Path("scene.json"), "--robot", Path("broken.urdf"),
              "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("broken.urdf"));
  run = Exec({"plan", "--scene", Path("scene.json"), "--arm", "none", "--trajectory",
              Path("t.json"), "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--trajectory needs --arm panda"));
  run = Exec({"plan", "--scene", Path("scene.json"), "--planner", "astar", "x"});
  EXPECT_EQ(run.exit_code, 1);
  run =
      Exec({"plan", "--scene", Path("scene.json"), "--arm", "none", "put the banana on the plate"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST_F(Cli, TheMobileRobotDrivesToWhatAFixedArmCannotReach) {
  // An apple at the far end of a 3 m table.
  Write("long.json", R"({"version": 1, "table": {"size": [3.0, 0.8]},
      "objects": [{"id": "013_apple", "position": [1.3, 0.2, 0.0]}]})");
  // The default robot drives along the table to it; the trajectory has the drive.
  const RunResult mobile = Exec({"plan", "--scene", Path("long.json"), "--json", "--trajectory",
                                 Path("long_t.json"), "move the apple to the middle of the table"});
  EXPECT_EQ(mobile.exit_code, 0) << mobile.err;
  const nlohmann::json robot = mobile.json()["robot"];
  EXPECT_EQ(robot["name"], "mobile_panda");
  EXPECT_GE(robot["base_moves"].get<int>(), 1);
  EXPECT_GT(robot["driven"].get<double>(), 1.0);
  EXPECT_EQ(robot["regrasps"].get<int>(), 0);  // the apple went down as it was held
  EXPECT_GT(robot["stand"]["x"].get<double>(), 0.0);  // over to the apple's end
  std::ifstream in(Path("long_t.json"));
  const nlohmann::json t = nlohmann::json::parse(in);
  EXPECT_EQ(t["mount_joint_names"].size(), 4u);
  int drives = 0;
  for (const auto& m : t["motions"]) drives += m["kind"] == "drive";
  EXPECT_GE(drives, 1);
  // The arm mounted on the table top at the -x end cannot: an observation, then a refusal.
  const RunResult run = Exec({"plan", "--scene", Path("long.json"), "--json", "--fixed-base",
                              "move the apple to the middle of the table"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const nlohmann::json d = run.json();
  bool said = false;
  for (const auto& step : d["steps"]) {
    said = said || (step["observation"].is_string() && step["observation"].get<std::string>().find(
                                                           "out of reach") != std::string::npos);
  }
  EXPECT_TRUE(said) << run.out;
  // Mounted at its other end with --base, the fixed arm reaches it.
  const RunResult near = Exec({"plan", "--scene", Path("long.json"), "--json", "--fixed-base",
                               "--base", "0.75,0,0", "pick up the apple"});
  EXPECT_EQ(near.exit_code, 0) << near.out;
  // A mobile base cannot start over the table.
  const RunResult over =
      Exec({"plan", "--scene", Path("long.json"), "--base", "0,0,0", "pick up the apple"});
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_THAT(over.err, HasSubstr("stands over the table top"));
}

TEST_F(Cli, AFixedArmsBaseStandsOnTheTableAndIsKeptClear) {
  // An object where the mounted base stands (x = -0.40, y = 0) is bad input for a fixed arm,
  // named, with the ways out; the mobile robot stands beside the table and plans it; without an
  // arm there is no base.
  Write("onbase.json", R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "position": [-0.38, 0.02, 0.0]},
                  {"id": "029_plate", "position": [0.1, 0.0, 0.0]}]})");
  RunResult run = Exec({"plan", "--scene", Path("onbase.json"), "--fixed-base",
                        "put the apple on the plate"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("013_apple stands where the robot base is"));
  EXPECT_THAT(run.err, HasSubstr("--arm none"));
  run = Exec({"plan", "--scene", Path("onbase.json"), "put the apple on the plate"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  run =
      Exec({"plan", "--scene", Path("onbase.json"), "--arm", "none", "put the apple on the plate"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  // A placement right in front of the robot goes beside its base, not onto it.
  Write("near.json", R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [-0.1, 0.0, 0.0]},
                  {"id": "013_apple", "position": [0.2, 0.2, 0.0]}]})");
  run = Exec({"plan", "--scene", Path("near.json"), "--json", "--fixed-base",
              "put the apple in front of the plate"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = run.json();
  for (const auto& o : d["scene"]["objects"]) {
    if (o["id"] != "013_apple") continue;
    const double x = o["position"][0].get<double>(), y = o["position"][1].get<double>();
    EXPECT_LT(x, -0.1);                                     // in front of the plate
    EXPECT_GT(std::hypot(x + 0.40, y), 0.085 + 0.03) << o;  // clear of the base cylinder
  }
}

}  // namespace
