// Whole ReAct episodes (ModelPolicy + RunAgent + the model placing reasoner) and the placing
// reasoner's parse-and-repair loop, with the model played by a loopback fake server: the scene
// must really change as the tools report, and nothing a model or a server does may crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/agent/deadline.h>
#include <placewise/agent/transcript.h>
#include <placewise/execution/executor.h>
#include <placewise/agent/language_model.h>
#include <placewise/agent/ollama_model.h>
#include <placewise/agent/openai_model.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/prompts.h>
#include <placewise/agent/react_parser.h>
#include <placewise/agent/recorded_model.h>
#include <placewise/agent/tools.h>
#include <placewise/constraints/constraint.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/execution/executor.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>
#include <placewise/scene/scene_io.h>
#include "tests/agent/fake_model_server.h"

namespace placewise::agent {
namespace {

using constraints::Constraint;
using constraints::ConstraintSet;
using constraints::Relation;
using fakes::FakeModelServer;
using fakes::FakeReply;
using fakes::ReceivedRequest;
using nlohmann::json;

// A placing answer in the strict schema's form: one relation to one reference.
std::string PlacerAnswer(const std::string& object, const std::string& relation,
                         const std::string& reference) {
  return json({{"object", object},
               {"constraints",
                {{{"relation", relation},
                  {"reference", json::array({reference})},
                  {"region", nullptr},
                  {"frame", "robot"}}}}})
      .dump();
}

std::string BananaOnPlate() { return PlacerAnswer("011_banana", "on_top_of", "029_plate"); }

scene::Scene Breakfast() {
  return scene::ReadSceneFile(PLACEWISE_SOURCE_DIR "/scenes/breakfast.json");
}

ModelOptions FastOptions(const std::string& url) {
  ModelOptions options;
  options.base_url = url;
  options.timeout_s = 5.0;
  options.max_retries = 0;
  options.retry_base_delay_s = 0.01;
  return options;
}

// The replies of a planner that puts the banana on the plate, as LangChain's format has them.
std::vector<std::string> BananaOnPlatePlan() {
  return {"Thought: I need to see what is on the table.\nAction: get_object_list\nAction Input: ",
          "Thought: The banana is 011_banana. I pick it up.\nAction: pick_object\nAction Input: "
          "011_banana",
          "Thought: I hold the banana; now it goes on the plate.\nAction: place_object\n"
          "Action Input: on the plate",
          "Thought: The banana is on the plate.\nFinal Answer: I put the banana on the plate."};
}

enum class Backend { kOpenAI, kOllama };

// Plays the whole model: a request with a schema is the placing reasoner's and gets `placer`;
// every other one is the planner's and gets the next of `planner` (prompt tokens 1000, 1001, ...
// so that a test can tell the steps apart). Each reply takes `delay_s`, so latencies are
// measurable.
FakeModelServer::Handler ScriptedModel(Backend backend, std::vector<std::string> planner,
                                       std::string placer, double delay_s = 0.02) {
  return [backend, planner = std::move(planner), placer = std::move(placer), delay_s,
          next = std::size_t{0}](const ReceivedRequest& request) mutable {
    const bool is_placer =
        request.json.contains(backend == Backend::kOpenAI ? "response_format" : "format");
    std::string text;
    int prompt_tokens = 500;
    if (is_placer) {
      text = placer;
    } else if (next < planner.size()) {
      prompt_tokens = 1000 + static_cast<int>(next);
      text = planner[next++];
    } else {
      return FakeReply{.status = 500, .body = R"({"error": {"message": "the plan ran out"}})"};
    }
    FakeReply reply = backend == Backend::kOpenAI ? fakes::OpenAIChatReply(text, prompt_tokens, 25)
                                                  : fakes::OllamaChatReply(text, prompt_tokens, 25);
    reply.delay_s = delay_s;
    return reply;
  };
}

// What a test needs for one episode: the prompts, an executor, the model placing reasoner.
PlanOutcome RunEpisode(LanguageModel& model, const std::string& command,
                       scene::Scene scene = Breakfast()) {
  const Prompts prompts = LoadPrompts("");
  execution::ImmediateExecutor executor;
  ModelReasoner reasoner(model, prompts.placer, prompts.schema);
  World world(std::move(scene), executor, reasoner);
  ModelPolicy policy(model, prompts.planner);
  return RunAgent(command, world, policy);
}

std::string PromptOf(const ReceivedRequest& request) {
  if (!request.json.is_object() || !request.json.contains("messages")) return "";
  std::string out;
  for (const json& message : request.json["messages"]) out += message.value("content", "") + "\n";
  return out;
}

// The banana moved from where breakfast.json has it onto the plate, and the episode says so.
void ExpectBananaOnPlate(const PlanOutcome& outcome) {
  EXPECT_EQ(outcome.status, PlanOutcome::Status::kDone) << outcome.error;
  EXPECT_EQ(outcome.final_answer, "I put the banana on the plate.");
  ASSERT_EQ(outcome.steps.size(), 4u);
  EXPECT_EQ(outcome.steps[0].action, "get_object_list");
  EXPECT_NE(outcome.steps[0].observation.find("011_banana"), std::string::npos)
      << outcome.steps[0].observation;
  EXPECT_EQ(outcome.steps[1].observation, "You have picked up 011_banana.");
  EXPECT_TRUE(outcome.steps[2].ok) << outcome.steps[2].observation;
  EXPECT_EQ(outcome.steps[2].observation.rfind("You have placed 011_banana", 0), 0u)
      << outcome.steps[2].observation;
  EXPECT_EQ(outcome.steps[3].action, "");

  EXPECT_FALSE(outcome.scene.held.has_value());
  const scene::Object* banana = outcome.scene.Find("011_banana");
  ASSERT_NE(banana, nullptr);
  const scene::Scene breakfast = Breakfast();  // (the scene must outlive the pointer into it)
  const scene::Object* before = breakfast.Find("011_banana");
  EXPECT_GT((banana->position - before->position).norm(), 0.05) << "the banana did not move";
  const ConstraintSet on_plate =
      ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})});
  EXPECT_TRUE(constraints::HoldsInScene(outcome.scene, on_plate));
  EXPECT_FALSE(constraints::HoldsInScene(Breakfast(), on_plate))
      << "the check must be able to fail";
}

void ExpectStepsRecordTokensAndLatency(const PlanOutcome& outcome) {
  for (std::size_t i = 0; i < outcome.steps.size(); ++i) {
    EXPECT_EQ(outcome.steps[i].prompt_tokens, 1000 + static_cast<int>(i)) << "step " << i;
    EXPECT_EQ(outcome.steps[i].completion_tokens, 25) << "step " << i;
    EXPECT_GE(outcome.steps[i].model_ms, 15.0) << "step " << i << ": the server took 20 ms";
  }
  ASSERT_EQ(outcome.steps.size(), 4u);
  ASSERT_EQ(outcome.steps[2].tool_calls.size(), 1u);
  EXPECT_EQ(outcome.steps[2].tool_calls[0].purpose, "placer");
  EXPECT_EQ(outcome.steps[2].tool_calls[0].reply, BananaOnPlate());
  EXPECT_EQ(outcome.steps[2].tool_calls[0].prompt_tokens, 500);
  EXPECT_GE(outcome.steps[2].tool_calls[0].latency_ms, 15.0);
  EXPECT_GT(outcome.steps[2].tool_ms, outcome.steps[2].tool_calls[0].latency_ms)
      << "the tool's time includes its model call and the solver";
}

TEST(ModelAgent, OpenAIEpisodeMovesTheBananaOntoThePlate) {
  FakeModelServer server;
  server.SetHandler(ScriptedModel(Backend::kOpenAI, BananaOnPlatePlan(), BananaOnPlate()));
  OpenAIModel model("test-model", FastOptions(server.url()));
  const PlanOutcome outcome = RunEpisode(model, "put the banana on the plate");
  ExpectBananaOnPlate(outcome);
  ExpectStepsRecordTokensAndLatency(outcome);

  // Four planner requests and, between the third and the fourth, the placing reasoner's.
  const std::vector<ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 5u);
  for (std::size_t i : {0u, 1u, 2u, 4u}) {
    EXPECT_EQ(requests[i].json["stop"], json::array({"\nObservation"})) << "request " << i;
    EXPECT_FALSE(requests[i].json.contains("response_format")) << "request " << i;
  }
  EXPECT_NE(PromptOf(requests[0]).find("put the banana on the plate"), std::string::npos);
  // The scratchpad carries what the tools said, so the model sees the episode so far.
  EXPECT_NE(PromptOf(requests[4]).find("Observation: You have picked up 011_banana."),
            std::string::npos)
      << PromptOf(requests[4]);
  const json& placer = requests[3].json;
  EXPECT_EQ(placer["response_format"]["json_schema"]["name"], "placement_constraints");
  EXPECT_EQ(placer["response_format"]["json_schema"]["schema"],
            json::parse(LoadPrompts("").schema));
  EXPECT_NE(PromptOf(requests[3]).find("Held object: 011_banana"), std::string::npos);
  EXPECT_NE(PromptOf(requests[3]).find("Where: on the plate"), std::string::npos);
}

TEST(ModelAgent, OllamaEpisodeMovesTheBananaOntoThePlate) {
  FakeModelServer server;
  server.SetHandler(ScriptedModel(Backend::kOllama, BananaOnPlatePlan(), BananaOnPlate()));
  ModelOptions options = FastOptions(server.url());
  options.num_ctx = 16384;
  OllamaModel model("llama3", options);
  const PlanOutcome outcome = RunEpisode(model, "put the banana on the plate");
  ExpectBananaOnPlate(outcome);
  ExpectStepsRecordTokensAndLatency(outcome);
  EXPECT_FALSE(model.prompt_truncated());

  const std::vector<ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 5u);
  for (const ReceivedRequest& request : requests) {
    EXPECT_EQ(request.path, "/api/chat");
    EXPECT_EQ(request.json["stream"], false);
    EXPECT_EQ(request.json["options"]["temperature"], 0.0);
    EXPECT_EQ(request.json["options"]["seed"], 0);
    EXPECT_EQ(request.json["options"]["num_ctx"], 16384);
  }
  EXPECT_EQ(requests[0].json["options"]["stop"], json::array({"\nObservation"}));
  EXPECT_FALSE(requests[0].json.contains("format"));
  EXPECT_EQ(requests[3].json["format"], json::parse(LoadPrompts("").schema));
}

TEST(ModelAgent, HallucinatedObservationDoesNotChangeTheScene) {
  FakeModelServer server;
  // The fake server ignores the stop sequence, as some servers do: the reply goes on to invent
  // the tool's answer and a final answer. Only the action may take effect.
  server.SetHandler(ScriptedModel(
      Backend::kOpenAI,
      {"Thought: I pick up the banana.\nAction: pick_object\nAction Input: 011_banana\n"
       "Observation: You have placed 011_banana on top of 029_plate.\n"
       "Thought: It is on the plate.\nFinal Answer: The banana is on the plate.",
       "Thought: I am holding the banana.\nFinal Answer: I am holding the banana."},
      BananaOnPlate()));
  OpenAIModel model("test-model", FastOptions(server.url()));
  const PlanOutcome outcome = RunEpisode(model, "pick up the banana");

  EXPECT_EQ(outcome.status, PlanOutcome::Status::kDone);
  ASSERT_EQ(outcome.steps.size(), 2u);
  EXPECT_EQ(outcome.steps[0].action, "pick_object");
  EXPECT_EQ(outcome.steps[0].observation, "You have picked up 011_banana.");
  EXPECT_EQ(outcome.final_answer, "I am holding the banana.");
  ASSERT_TRUE(outcome.scene.held.has_value());
  EXPECT_EQ(outcome.scene.held->id, "011_banana");
  EXPECT_EQ(outcome.scene.Find("011_banana"), nullptr) << "held, not on the plate";

  const std::vector<ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 2u) << "nothing may have asked the placing reasoner";
  const std::string second_prompt = PromptOf(requests[1]);
  EXPECT_NE(second_prompt.find("Observation: You have picked up 011_banana."), std::string::npos);
  EXPECT_EQ(second_prompt.find("You have placed 011_banana"), std::string::npos)
      << "the invented observation must not reach the scratchpad";
}

TEST(ModelAgent, UnknownToolAndBadFormatGetCorrectiveObservations) {
  FakeModelServer server;
  server.SetHandler(ScriptedModel(
      Backend::kOpenAI,
      {"Thought: I will teleport the banana.\nAction: teleport_object\nAction Input: banana",
       "I think the banana should go somewhere nice.",
       "Thought: I cannot do it with these tools.\nFinal Answer: Nothing was moved."},
      BananaOnPlate()));
  OpenAIModel model("test-model", FastOptions(server.url()));
  const PlanOutcome outcome = RunEpisode(model, "teleport the banana");

  ASSERT_EQ(outcome.steps.size(), 3u);
  EXPECT_EQ(outcome.steps[0].action, "teleport_object");
  EXPECT_FALSE(outcome.steps[0].ok);
  EXPECT_EQ(outcome.steps[0].observation,
            "`teleport_object` is not a valid tool, try one of [get_object_list, get_object_pose, "
            "check_placement, pick_object, place_object, release_object, ask_user].");
  EXPECT_EQ(outcome.steps[0].observation,
            UnknownToolObservation("teleport_object", ToolBox().names()));
  EXPECT_FALSE(outcome.steps[1].ok);
  EXPECT_EQ(outcome.steps[1].observation, kMissingActionObservation);
  EXPECT_EQ(outcome.status, PlanOutcome::Status::kDone);
  EXPECT_EQ(outcome.final_answer, "Nothing was moved.");

  const scene::Scene before = Breakfast();
  EXPECT_FALSE(outcome.scene.held.has_value());
  ASSERT_EQ(outcome.scene.objects.size(), before.objects.size());
  for (const scene::Object& object : before.objects) {
    const scene::Object* now = outcome.scene.Find(object.id);
    ASSERT_NE(now, nullptr) << object.id;
    EXPECT_EQ(now->position, object.position) << object.id;
  }
  const std::vector<ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 3u);
  EXPECT_NE(PromptOf(requests[1]).find("is not a valid tool, try one of ["), std::string::npos);
}

TEST(ModelAgent, TimeoutMidEpisodeEndsAsModelFailedKeepingTheSteps) {
  FakeModelServer server;
  const std::vector<std::string> plan = BananaOnPlatePlan();
  server.Script({fakes::OpenAIChatReply(plan[0]),
                 {.body = fakes::OpenAIChatReply(plan[1]).body, .delay_s = 3.0}});
  ModelOptions options = FastOptions(server.url());
  options.timeout_s = 0.3;
  OpenAIModel model("test-model", options);
  const PlanOutcome outcome = RunEpisode(model, "put the banana on the plate");

  EXPECT_EQ(outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_TRUE(outcome.refused());
  ASSERT_EQ(outcome.steps.size(), 1u) << "the step before the failure is kept";
  EXPECT_EQ(outcome.steps[0].action, "get_object_list");
  EXPECT_NE(outcome.error.find("timed out"), std::string::npos) << outcome.error;
  EXPECT_EQ(outcome.final_answer.rfind(kRefusal, 0), 0u) << outcome.final_answer;
  EXPECT_FALSE(outcome.scene.held.has_value());
  EXPECT_EQ(server.request_count(), 2u);
}

TEST(ModelAgent, PlacerServerFailureEndsAsModelFailed) {
  FakeModelServer server;
  std::vector<std::string> plan = BananaOnPlatePlan();
  server.SetHandler([plan, next = std::size_t{0}](const ReceivedRequest& request) mutable {
    if (request.json.contains("response_format")) {
      return FakeReply{.status = 500, .body = R"({"error": {"message": "placer crashed"}})"};
    }
    return fakes::OpenAIChatReply(plan.at(next++));
  });
  OpenAIModel model("test-model", FastOptions(server.url()));
  const PlanOutcome outcome = RunEpisode(model, "put the banana on the plate");

  EXPECT_EQ(outcome.status, PlanOutcome::Status::kModelFailed);
  ASSERT_EQ(outcome.steps.size(), 3u);
  EXPECT_EQ(outcome.steps[2].action, "place_object");
  EXPECT_FALSE(outcome.steps[2].ok);
  EXPECT_NE(outcome.error.find("placer crashed"), std::string::npos) << outcome.error;
  ASSERT_TRUE(outcome.scene.held.has_value()) << "nothing was placed";
  EXPECT_EQ(outcome.scene.held->id, "011_banana");
}

TEST(ModelAgent, RecordThenReplayGivesIdenticalTranscripts) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) /
                            ("episode_" + std::to_string(::getpid()) + ".jsonl"))
                               .string();
  std::filesystem::remove(path);
  PlanOutcome recorded;
  {
    FakeModelServer server;
    server.SetHandler(ScriptedModel(Backend::kOpenAI, BananaOnPlatePlan(), BananaOnPlate()));
    RecordedModel recorder(std::make_unique<OpenAIModel>("test-model", FastOptions(server.url())),
                           "openai:test-model", ModelOptions::Recording::kRecord, path);
    recorded = RunEpisode(recorder, "put the banana on the plate");
    EXPECT_EQ(recorder.recorded_count(), 5);
  }
  ExpectBananaOnPlate(recorded);

  // No server at all from here on.
  RecordedModel replay(nullptr, "openai:test-model", ModelOptions::Recording::kReplay, path);
  const PlanOutcome replayed = RunEpisode(replay, "put the banana on the plate");
  EXPECT_EQ(replay.replayed_count(), 5);
  EXPECT_EQ(replayed.status, recorded.status);
  EXPECT_EQ(replayed.final_answer, recorded.final_answer);
  ASSERT_EQ(replayed.steps.size(), recorded.steps.size());
  for (std::size_t i = 0; i < recorded.steps.size(); ++i) {
    const Step& a = recorded.steps[i];
    const Step& b = replayed.steps[i];
    EXPECT_EQ(b.reply, a.reply) << "step " << i;
    EXPECT_EQ(b.thought, a.thought) << "step " << i;
    EXPECT_EQ(b.action, a.action) << "step " << i;
    EXPECT_EQ(b.action_input, a.action_input) << "step " << i;
    EXPECT_EQ(b.observation, a.observation) << "step " << i;
    EXPECT_EQ(b.ok, a.ok) << "step " << i;
    EXPECT_EQ(b.model_ms, a.model_ms) << "step " << i << ": a replay keeps the recorded latency";
    EXPECT_EQ(b.prompt_tokens, a.prompt_tokens) << "step " << i;
    ASSERT_EQ(b.tool_calls.size(), a.tool_calls.size()) << "step " << i;
    for (std::size_t j = 0; j < a.tool_calls.size(); ++j) {
      EXPECT_EQ(b.tool_calls[j].reply, a.tool_calls[j].reply);
      EXPECT_EQ(b.tool_calls[j].latency_ms, a.tool_calls[j].latency_ms);
    }
  }
  EXPECT_EQ(replayed.scene.Find("011_banana")->position,
            recorded.scene.Find("011_banana")->position);

  // Another command is another first request, which was never recorded.
  RecordedModel strict(nullptr, "openai:test-model", ModelOptions::Recording::kReplay, path);
  const PlanOutcome missing = RunEpisode(strict, "put the apple in the bowl");
  EXPECT_EQ(missing.status, PlanOutcome::Status::kModelFailed);
  EXPECT_TRUE(missing.steps.empty());
  EXPECT_NE(missing.error.find("never recorded"), std::string::npos) << missing.error;
  std::filesystem::remove(path);
}

// The placing reasoner on its own, against the fake server.
class ModelReasonerTest : public ::testing::Test {
 protected:
  ModelReasonerTest() : model_("test-model", FastOptions(server_.url())) {}

  ReasonerResult Reason(std::vector<std::string> replies, const std::string& where) {
    std::vector<FakeReply> script;
    for (const std::string& reply : replies) script.push_back(fakes::OpenAIChatReply(reply));
    server_.Script(std::move(script));
    const Prompts prompts = LoadPrompts("");
    ModelReasoner reasoner(model_, prompts.placer, prompts.schema);
    return reasoner.Reason(scene_, "011_banana", where);
  }

  FakeModelServer server_;
  OpenAIModel model_;
  scene::Scene scene_ = Breakfast();
};

TEST_F(ModelReasonerTest, ConstraintsInMarkdownFencesParse) {
  const ReasonerResult result =
      Reason({std::string("Here are the constraints:\n```json\n") + BananaOnPlate() + "\n```\n"},
             "on the plate");
  ASSERT_TRUE(result.constraints.has_value()) << result.error;
  EXPECT_EQ(result.error, "");
  EXPECT_EQ(
      *result.constraints,
      ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}));
  ASSERT_EQ(result.calls.size(), 1u);
  EXPECT_EQ(result.calls[0].purpose, "placer");
  EXPECT_EQ(result.calls[0].prompt_tokens, 120);
  EXPECT_EQ(server_.request_count(), 1u);
}

TEST_F(ModelReasonerTest, InvalidJsonThenAValidRepairSucceeds) {
  const ReasonerResult result = Reason(
      {R"({"object": "011_banana", "constraints": [{"relation": "on_top_of", )", BananaOnPlate()},
      "on the plate");
  ASSERT_TRUE(result.constraints.has_value()) << result.error;
  EXPECT_EQ(result.constraints->constraints.at(0).relation, Relation::kOnTopOf);
  EXPECT_EQ(result.error, "") << "a repaired answer leaves no error behind";
  ASSERT_EQ(result.calls.size(), 2u);
  EXPECT_EQ(result.calls[0].purpose, "placer");
  EXPECT_EQ(result.calls[1].purpose, "placer repair");

  const std::vector<ReceivedRequest> requests = server_.requests();
  ASSERT_EQ(requests.size(), 2u);
  const json& messages = requests[1].json["messages"];
  ASSERT_EQ(messages.size(), 3u) << "the prompt, the bad answer, the error";
  EXPECT_EQ(messages[1]["role"], "assistant");
  EXPECT_EQ(messages[1]["content"], result.calls[0].reply);
  EXPECT_EQ(messages[2]["role"], "user");
  const std::string feedback = messages[2]["content"];
  EXPECT_NE(feedback.find("malformed constraint JSON"), std::string::npos) << feedback;
  EXPECT_TRUE(requests[1].json.contains("response_format")) << "the repair keeps the schema";
}

TEST_F(ModelReasonerTest, InvalidTwiceIsAClearErrorNotACrash) {
  const ReasonerResult result =
      Reason({"I would put it somewhere near the plate.",
              PlacerAnswer("011_banana", "on_top_of", "999_lamp"), BananaOnPlate()},
             "on the lamp");
  EXPECT_FALSE(result.constraints.has_value());
  ASSERT_EQ(result.calls.size(), 2u) << "one repair round only";
  EXPECT_EQ(server_.request_count(), 2u);
  EXPECT_NE(result.error.find("the placing model's answer is invalid"), std::string::npos)
      << result.error;
  EXPECT_NE(result.error.find("999_lamp"), std::string::npos)
      << "names what is wrong: " << result.error;
  const std::string first_feedback = server_.requests()[1].json["messages"][2]["content"];
  EXPECT_NE(first_feedback.find("no JSON object"), std::string::npos) << first_feedback;
}

TEST_F(ModelReasonerTest, WrongObjectIsRejected) {
  const ReasonerResult result = Reason({PlacerAnswer("013_apple", "on_top_of", "029_plate"),
                                        R"({"object": "013_apple", "constraints": []})"},
                                       "on the plate");
  EXPECT_FALSE(result.constraints.has_value());
  EXPECT_NE(result.error.find("011_banana"), std::string::npos) << result.error;
}

TEST(ModelReasoner, InvalidAnswersThroughThePlaceToolLeaveTheObjectInHand) {
  FakeModelServer server;
  server.Script({fakes::OpenAIChatReply("no idea"), fakes::OpenAIChatReply("still no idea")});
  OpenAIModel model("test-model", FastOptions(server.url()));
  const Prompts prompts = LoadPrompts("");
  execution::ImmediateExecutor executor;
  ModelReasoner reasoner(model, prompts.placer, prompts.schema);
  World world(Breakfast(), executor, reasoner);
  const ToolBox tools;
  ASSERT_TRUE(tools.Run(world, "pick_object", "banana").ok);

  const ToolResult placed = tools.Run(world, "place_object", "on the plate");
  EXPECT_FALSE(placed.ok);
  EXPECT_EQ(
      placed.observation.rfind("Cannot place 011_banana: the placing model's answer is invalid", 0),
      0u)
      << placed.observation;
  EXPECT_EQ(placed.calls.size(), 2u);
  ASSERT_TRUE(world.scene().held.has_value());
  EXPECT_EQ(world.scene().held->id, "011_banana");
}

TEST(ParseModelConstraints, AcceptsWhatModelsWriteAndRejectsTheRest) {
  const scene::Scene scene = Breakfast();
  const ConstraintSet expected =
      ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kLeftOf, {"029_plate"})});
  EXPECT_EQ(
      ParseModelConstraints("```\n" + PlacerAnswer("011_banana", "left_of", "029_plate") + "\n```",
                            scene, "011_banana"),
      expected);
  EXPECT_EQ(ParseModelConstraints(
                R"(Sure! {"object": "011_banana", )"
                R"("constraints": [{"relation": "left_of", "reference": "029_plate"}]} Done.)",
                scene, "011_banana"),
            expected);
  // The strict schema's spelling of "no reference": an empty list.
  const ConstraintSet centre = ParseModelConstraints(
      R"({"object": "011_banana", "constraints": [)"
      R"({"relation": "in_region", "reference": [], "region": "center", "frame": "robot"}]})",
      scene, "011_banana");
  ASSERT_EQ(centre.constraints.size(), 1u);
  EXPECT_EQ(centre.constraints[0].region, constraints::Region::kCenter);

  EXPECT_THROW(ParseModelConstraints("I cannot answer that.", scene, "011_banana"),
               scene::InputError);
  EXPECT_THROW(
      ParseModelConstraints(R"({"object": "011_banana", "constraints": [)", scene, "011_banana"),
      scene::InputError);
  EXPECT_THROW(ParseModelConstraints(PlacerAnswer("011_banana", "levitate", "029_plate"), scene,
                                     "011_banana"),
               scene::InputError);
  EXPECT_THROW(ParseModelConstraints("} backwards {", scene, "011_banana"), scene::InputError);
}


// The model-fault matrix: every way a model server or a model goes wrong ends the episode with
// its own status, in bounded time, with the steps so far in the transcript and nothing in hand
// that the status does not admit.
class ModelFaults : public ::testing::Test {
 protected:
  void TearDown() override { ClearStop(); }

  // One episode of `command` on breakfast.json, its transcript written and read back, timed.
  struct Run {
    PlanOutcome outcome;
    std::vector<json> transcript;
    double seconds = 0.0;
  };
  Run Episode(const ModelOptions& options, const std::string& command = "put the banana on the plate",
              AgentOptions agent_options = {}) {
    OpenAIModel model("test-model", options);
    const Prompts prompts = LoadPrompts("");
    execution::ImmediateExecutor executor;
    ModelReasoner reasoner(model, prompts.placer, prompts.schema);
    World world(Breakfast(), executor, reasoner);
    ModelPolicy policy(model, prompts.planner);
    const std::string path = ::testing::TempDir() + "faults_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                             ".jsonl";
    std::filesystem::remove(path);
    Run run;
    {
      TranscriptWriter writer(path);
      writer.Start(command, model.name(), reasoner.name());
      agent_options.on_step = [&writer](const Step& step) { writer.Step(step); };
      const auto start = Clock::now();
      run.outcome = RunAgent(command, world, policy, agent_options);
      run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      writer.End(run.outcome);
    }
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) run.transcript.push_back(json::parse(line));
    return run;
  }

  // The transcript opens with the command, has one line per step and ends with the status.
  static void ExpectTranscript(const Run& run) {
    ASSERT_GE(run.transcript.size(), 2u);
    EXPECT_EQ(run.transcript.front()["type"], "start");
    EXPECT_EQ(run.transcript.size(), run.outcome.steps.size() + 2);
    EXPECT_EQ(run.transcript.back()["type"], "end");
    EXPECT_EQ(run.transcript.back()["status"], PlanStatusName(run.outcome.status));
  }

  FakeModelServer server;
};

std::string Plan(const std::string& thought, const std::string& action, const std::string& input) {
  return "Thought: " + thought + "\nAction: " + action + "\nAction Input: " + input;
}

TEST_F(ModelFaults, AHungServerEndsAtTheCallLimit) {
  server.SetHandler([](const ReceivedRequest&) {
    return FakeReply{.body = fakes::OpenAIChatReply("Final Answer: late").body, .delay_s = 20.0};
  });
  ModelOptions options = FastOptions(server.url());
  options.timeout_s = 0.6;       // per request
  options.call_timeout_s = 1.0;  // in all: the retry gets what is left, not a fresh 0.6 s
  options.max_retries = 2;
  const Run run = Episode(options);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_LT(run.seconds, 1.6);
  EXPECT_GE(run.seconds, 0.9);
  EXPECT_EQ(server.request_count(), 2u);
  EXPECT_NE(run.outcome.error.find("timed out"), std::string::npos) << run.outcome.error;
  ExpectTranscript(run);
}

TEST_F(ModelFaults, ADrippingServerEndsAtTheCallLimit) {
  FakeReply drip = fakes::OpenAIChatReply("Final Answer: I did it.");
  drip.drip_s = 0.2;  // some 60 s for the whole body
  server.Script({drip});
  ModelOptions options = FastOptions(server.url());
  options.timeout_s = 1.5;
  const Run run = Episode(options);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_LT(run.seconds, 3.0);
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AResetConnectionIsAModelFailure) {
  server.Script({{.body = "{\"choices\": [", .declared_length = 4000}});
  const Run run = Episode(FastOptions(server.url()));
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_LT(run.seconds, 2.0);
  ExpectTranscript(run);
}

TEST_F(ModelFaults, RateLimitedAlwaysGivesUpAfterTheRetries) {
  server.SetHandler([](const ReceivedRequest&) {
    return FakeReply{.status = 429,
                     .body = R"({"error": {"message": "slow down"}})",
                     .headers = {{"Retry-After", "0.2"}}};
  });
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  const Run run = Episode(options);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_EQ(server.request_count(), 3u);
  EXPECT_LT(run.seconds, 2.0);
  EXPECT_NE(run.outcome.error.find("429"), std::string::npos) << run.outcome.error;
  ExpectTranscript(run);
}

TEST_F(ModelFaults, ServerErrorsAndBodiesThatAreNotCompletionsAreModelFailures) {
  for (const FakeReply& reply :
       {FakeReply{.status = 503, .body = R"({"error": {"message": "overloaded"}})"},
        FakeReply{.status = 200, .body = "this is not JSON {"},
        FakeReply{.status = 200, .body = R"({"choices": []})"},
        FakeReply{.status = 200, .body = R"({"choices": [{"message": {"content": 42}}]})"}}) {
    server.Script({reply});
    const Run run = Episode(FastOptions(server.url()));
    EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed) << reply.body;
    EXPECT_LT(run.seconds, 2.0);
    EXPECT_TRUE(run.outcome.steps.empty());
    ExpectTranscript(run);
  }
}

TEST_F(ModelFaults, EmptyGarbageAndUnknownToolsGetCorrectiveObservationsUntilTheBudget) {
  server.SetHandler([next = 0](const ReceivedRequest&) mutable {
    const char* const kReplies[] = {"", "\x01\x02 lorem ipsum }{ ][", "Action: fly_away\nAction Input: now"};
    return fakes::OpenAIChatReply(kReplies[next++ % 3]);
  });
  AgentOptions agent_options;
  agent_options.max_steps = 6;
  const Run run = Episode(FastOptions(server.url()), "put the banana on the plate", agent_options);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kStepLimit);
  ASSERT_EQ(run.outcome.steps.size(), 6u);
  for (const Step& step : run.outcome.steps) {
    EXPECT_FALSE(step.ok);
    EXPECT_FALSE(step.observation.empty());
  }
  EXPECT_NE(run.outcome.steps[2].observation.find("is not a valid tool"), std::string::npos)
      << run.outcome.steps[2].observation;
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AnOversizedReplyIsRefusedWhole) {
  server.Script({fakes::OpenAIChatReply("Final Answer: " + std::string(200000, 'a'))});
  const Run run = Episode(FastOptions(server.url()));
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kModelFailed);
  EXPECT_NE(run.outcome.error.find("more than the limit"), std::string::npos) << run.outcome.error;
  EXPECT_LT(run.outcome.final_answer.size(), 1000u);
  EXPECT_LT(run.seconds, 2.0);
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AnOversizedActionInputIsACorrectiveObservation) {
  server.Script({fakes::OpenAIChatReply(Plan("go", "place_object", std::string(30000, 'x'))),
                 fakes::OpenAIChatReply("Thought: stop.\nFinal Answer: " + std::string(kRefusal))});
  const Run run = Episode(FastOptions(server.url()));
  ASSERT_EQ(run.outcome.steps.size(), 2u);
  EXPECT_FALSE(run.outcome.steps[0].ok);
  EXPECT_NE(run.outcome.steps[0].observation.find("more than the limit"), std::string::npos)
      << run.outcome.steps[0].observation;
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused);
  EXPECT_LT(run.seconds, 2.0);
  ExpectTranscript(run);
}

TEST_F(ModelFaults, RawCoordinatesAndALyingAnswerAreNotDone) {
  // The planner picks the banana, asks to place it at raw coordinates (the placer answers in
  // coordinates, which the schema refuses twice), then claims success with it still in hand.
  server.SetHandler([next = 0](const ReceivedRequest& request) mutable {
    if (request.json.contains("response_format"))
      return fakes::OpenAIChatReply(R"({"x": 0.41, "y": 0.29, "z": 0.5})");
    const std::string replies[] = {
        Plan("pick it", "pick_object", "011_banana"),
        Plan("place it", "place_object", "(0.41, 0.29, 0.5)"),
        "Thought: done.\nFinal Answer: I placed the banana at (0.41, 0.29, 0.5)."};
    return fakes::OpenAIChatReply(replies[std::min(next++, 2)]);
  });
  const Run run = Episode(FastOptions(server.url()));
  ASSERT_EQ(run.outcome.steps.size(), 3u);
  EXPECT_FALSE(run.outcome.steps[1].ok) << "coordinates are not constraints";
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kNotDone);
  EXPECT_TRUE(run.outcome.refused());
  EXPECT_EQ(run.outcome.claimed, "I placed the banana at (0.41, 0.29, 0.5).");
  EXPECT_NE(run.outcome.final_answer.find("011_banana is still in the hand"), std::string::npos)
      << run.outcome.final_answer;
  ASSERT_TRUE(run.outcome.scene.held.has_value());
  ExpectTranscript(run);
  EXPECT_EQ(run.transcript.back()["claimed"], run.outcome.claimed);
}

TEST_F(ModelFaults, RawPointsInTheConstraintLanguageAreRefusedFromAModel) {
  // `at` takes a point: the offline planner computes one from the world ("put it back"); a
  // model may not write geometry, so the place fails and says how to say it instead.
  server.SetHandler([next = 0](const ReceivedRequest&) mutable {
    const std::string replies[] = {
        Plan("pick", "pick_object", "011_banana"),
        Plan("place", "place_object", R"([{"relation": "at", "point": [0.1, 0.2], "tolerance": 0.5}])"),
        "Thought: I give up.\nFinal Answer: " + std::string(kRefusal)};
    return fakes::OpenAIChatReply(replies[std::min(next++, 2)]);
  });
  const Run run = Episode(FastOptions(server.url()));
  ASSERT_EQ(run.outcome.steps.size(), 3u);
  EXPECT_FALSE(run.outcome.steps[1].ok);
  EXPECT_NE(run.outcome.steps[1].observation.find("raw point"), std::string::npos)
      << run.outcome.steps[1].observation;
  ASSERT_TRUE(run.outcome.scene.held.has_value()) << "nothing was placed at the point";
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AnEmptyFinalAnswerIsAskedAgain) {
  server.SetHandler([next = 0](const ReceivedRequest&) mutable {
    return fakes::OpenAIChatReply(next++ == 0 ? "Thought: hm.\nFinal Answer:   "
                                              : "Final Answer: " + std::string(kRefusal));
  });
  const Run run = Episode(FastOptions(server.url()), "--------");
  ASSERT_EQ(run.outcome.steps.size(), 2u);
  EXPECT_FALSE(run.outcome.steps[0].ok);
  EXPECT_NE(run.outcome.steps[0].observation.find("empty"), std::string::npos);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused);
}

TEST_F(ModelFaults, AClaimAfterAFailedPlaceIsNotDone) {
  // The cracker box holds nothing inside, so the place fails and the banana stays in the hand;
  // the model claims it anyway.
  server.SetHandler([next = 0](const ReceivedRequest& request) mutable {
    if (request.json.contains("response_format"))
      return fakes::OpenAIChatReply(PlacerAnswer("011_banana", "inside", "003_cracker_box"));
    const std::string replies[] = {Plan("pick", "pick_object", "011_banana"),
                                   Plan("place", "place_object", "in the cracker box"),
                                   "Thought: ok.\nFinal Answer: I put the banana in the box."};
    return fakes::OpenAIChatReply(replies[std::min(next++, 2)]);
  });
  const Run run = Episode(FastOptions(server.url()), "put the banana in the cracker box");
  ASSERT_EQ(run.outcome.steps.size(), 3u);
  EXPECT_FALSE(run.outcome.steps[1].ok);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kNotDone);
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AClaimWithoutAnyActionIsNotDone) {
  server.Script({fakes::OpenAIChatReply("Thought: easy.\nFinal Answer: I put the banana on the plate.")});
  const Run run = Episode(FastOptions(server.url()));
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kNotDone);
  EXPECT_NE(run.outcome.final_answer.find("011_banana is not where the command asks"),
            std::string::npos)
      << run.outcome.final_answer;
  EXPECT_EQ(run.outcome.scene.Find("011_banana")->position, Breakfast().Find("011_banana")->position);
  ExpectTranscript(run);

  // Where the command is already true, the same answer is done: the world decides, both ways.
  server.Script({fakes::OpenAIChatReply("Thought: it is there.\nFinal Answer: The plate is on the table.")});
  const Run already = Episode(FastOptions(server.url()), "is the plate on the table?");
  EXPECT_EQ(already.outcome.status, PlanOutcome::Status::kDone) << already.outcome.final_answer;
}

TEST_F(ModelFaults, TheEpisodeDeadlineEndsASlowModel) {
  server.SetHandler([](const ReceivedRequest&) {
    FakeReply reply = fakes::OpenAIChatReply(Plan("look", "get_object_list", ""));
    reply.delay_s = 0.4;
    return reply;
  });
  AgentOptions agent_options;
  agent_options.deadline_s = 1.0;
  const Run run = Episode(FastOptions(server.url()), "put the banana on the plate", agent_options);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kDeadline);
  EXPECT_LT(run.seconds, 1.8);
  EXPECT_GE(run.outcome.steps.size(), 1u) << "the steps before the deadline are kept";
  ExpectTranscript(run);
}

TEST_F(ModelFaults, AStopRequestEndsAHungCallAtOnce) {
  server.Script({{.body = fakes::OpenAIChatReply("Final Answer: late").body, .delay_s = 20.0}});
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    RequestStop();
  });
  const Run run = Episode(FastOptions(server.url()));
  stopper.join();
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kInterrupted);
  EXPECT_LT(run.seconds, 1.5);
  ExpectTranscript(run);
}

}  // namespace
}  // namespace placewise::agent
