// The CLI under hostile input and misbehaving model servers: every run ends in bounded time with
// an exit code of the contract, one JSON document with --json, no library's internal message,
// and the transcript so far kept (issue: reliability).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/agent/fake_model_server.h"
#include "tests/cli/cli_fixture.h"

namespace placewise::testing {
namespace {

using agent::fakes::FakeModelServer;
using agent::fakes::FakeReply;
using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kScene = R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
  {"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
  {"id": "013_apple", "position": [-0.2, -0.15, 0.0]},
  {"id": "017_orange", "position": [0.3, -0.2, 0.0]}]})";

// No library's own words reach a user.
void ExpectNoInternalMessage(const RunResult& run) {
  for (const char* internal : {"json.exception", "type_error", "std::", "max_size", "what()",
                               "terminate called", "basic_string"}) {
    EXPECT_THAT(run.out, Not(HasSubstr(internal)));
    EXPECT_THAT(run.err, Not(HasSubstr(internal)));
  }
}

class ReliabilityCli : public CliFixture {
 protected:
  ReliabilityCli() : CliFixture("placewise_reliability_") {}

  // A bad-input error as --json has it: exit 2, one document, `code`, a message with `words`.
  json ExpectBadInput(const RunResult& run, const std::string& words,
                      const std::string& code = "bad_input") {
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    ExpectNoInternalMessage(run);
    const json out = json::parse(run.out, nullptr, false);
    EXPECT_TRUE(out.is_object()) << run.out;
    if (!out.is_object()) return out;
    EXPECT_EQ(out["error"]["code"], code) << run.out;
    EXPECT_THAT(out["error"]["message"].get<std::string>(), HasSubstr(words));
    EXPECT_LT(run.out.size(), 2000u) << "echoed values are cut";
    return out;
  }

  // Starts placewise in the background (stdout and stderr to files) and returns its pid.
  pid_t Spawn(const std::vector<std::string>& args) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::freopen(Path("out.txt").c_str(), "w", stdout);
      std::freopen(Path("err.txt").c_str(), "w", stderr);
      std::vector<char*> argv{const_cast<char*>(PLACEWISE_BINARY)};
      for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
      argv.push_back(nullptr);
      ::execv(PLACEWISE_BINARY, argv.data());
      ::_exit(127);
    }
    return pid;
  }
  std::string Read(const std::string& name) {
    std::ifstream in(Path(name));
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
};

TEST_F(ReliabilityCli, InvalidUtf8InASceneIsBadInputNamingTheByte) {
  const std::string scene = Write(
      "bad.json", "{\"version\":1,\"table\":{\"size\":[0.9,0.6]},\"objects\":[{\"id\":\"\xff\"}]}");
  const RunResult run = Exec({"scene", "check", scene, "--json"});
  ExpectBadInput(run, "invalid UTF-8 at byte 58 (0xff)");
}

TEST_F(ReliabilityCli, ArgumentsThatAreNotUtf8AreBadInput) {
  const std::string scene = Write("scene.json", kScene);
  ExpectBadInput(Exec({"plan", "--scene", scene, "--json", "put the \xc3\x28 apple away"}),
                 "is not UTF-8");
  ExpectBadInput(Exec({"place", "--scene", scene, "--object", "013_apple", "--where",
                       "left of the \xed\xa0\x80 bowl", "--json"}),
                 "is not UTF-8");
}

TEST_F(ReliabilityCli, UsageErrorsHonourJson) {
  const RunResult run = Exec({"plan", "--json", ""});
  EXPECT_EQ(run.exit_code, 1);
  const json out = json::parse(run.out, nullptr, false);
  ASSERT_TRUE(out.is_object()) << run.out;
  EXPECT_EQ(out["error"]["code"], "usage");
  EXPECT_THAT(out["error"]["message"].get<std::string>(), HasSubstr("--scene"));
  // Without --json the usage text stays on stderr and stdout stays empty.
  const RunResult plain = Exec({"plan", ""});
  EXPECT_EQ(plain.exit_code, 1);
  EXPECT_TRUE(plain.out.empty());
}

TEST_F(ReliabilityCli, DeepNestingFailsFastWithoutEchoingTheValue) {
  const std::string deep = "{\"version\":1,\"table\":{\"size\":[0.9,0.6]},\"objects\":" +
                           std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto start = Clock::now();
  const RunResult run = Exec({"scene", "check", Write("deep.json", deep), "--json"});
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0);
  ExpectBadInput(run, "more than 64 levels deep");
}

TEST_F(ReliabilityCli, ATableOfAThousandKilometresIsBadInputNamingTheField) {
  const std::string scene =
      Write("big.json", R"({"version": 1, "table": {"size": [1e9, 0.6]}, "objects": []})");
  const json out = ExpectBadInput(
      Exec({"place", "--scene", scene, "--object", "013_apple", "--where", "in the center",
            "--json"}),
      "at most 20 m");
  EXPECT_EQ(out["error"]["field"], "table.size[0]");
}

TEST_F(ReliabilityCli, ANulInsideAKeyIsNamedNotCutShort) {
  const std::string scene = Write(
      "nul.json", R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [], "x\u0000y": 1})");
  ExpectBadInput(Exec({"scene", "check", scene, "--json"}), "NUL character");
}

TEST_F(ReliabilityCli, AnEmptyOrNegativeWhereIsABadLocationNotAUsageError) {
  const std::string scene = Write("scene.json", kScene);
  for (const std::string where : {"", "   "}) {
    ExpectBadInput(Exec({"place", "--scene", scene, "--object", "013_apple", "--where", where,
                         "--json"}),
                   "the location is empty", "not_understood");
  }
  ExpectBadInput(Exec({"place", "--scene", scene, "--object", "013_apple", "--where=-1", "--json"}),
                 "could not understand \"-1\": a distance is never negative", "not_understood");
}

TEST_F(ReliabilityCli, InputLimitsFailFast) {
  const std::string scene = Write("scene.json", kScene);
  std::string command;
  while (command.size() < 3000) command += "put the apple in the bowl and ";
  ExpectBadInput(Exec({"plan", "--scene", scene, "--json", command}),
                 "more than the limit of 2000");
  std::string wordy = "put the apple";
  for (int i = 0; i < 120; ++i) wordy += " x";
  ExpectBadInput(Exec({"parse", "--scene", scene, "--json", wordy}),
                 "123 words, more than the limit of 100");
  // Fewer than 100 words between spaces, but "+" is "and" to the grammar.
  std::string plus = "put the apple";
  for (int i = 0; i < 60; ++i) plus += " +pear";
  ExpectBadInput(Exec({"parse", "--scene", scene, "--json", plus}), "reads as 123 words");

  json many = {{"object", "013_apple"}, {"constraints", json::array()}};
  for (int i = 0; i < 100; ++i) many["constraints"].push_back({{"relation", "near"}, {"reference", "024_bowl"}});
  ExpectBadInput(Exec({"place", "--scene", scene, "--object", "013_apple", "--constraints",
                       Write("many.json", many.dump()), "--json"}),
                 "at most 64 constraints");

  json refs = {{"object", "013_apple"},
               {"constraints", {{{"relation", "near"}, {"reference", json::array()}}}}};
  for (int i = 0; i < 20; ++i) refs["constraints"][0]["reference"].push_back("024_bowl");
  ExpectBadInput(Exec({"place", "--scene", scene, "--object", "013_apple", "--constraints",
                       Write("refs.json", refs.dump()), "--json"}),
                 "at most 16 objects");

  json crowded = json::parse(kScene);
  for (int i = 0; i < 600; ++i) crowded["objects"].push_back({{"id", "o" + std::to_string(i)}});
  ExpectBadInput(Exec({"scene", "check", Write("crowded.json", crowded.dump()), "--json"}),
                 "at most 500 objects");
}

TEST_F(ReliabilityCli, AHungServerEndsWithinTheDefaultCallLimit) {
  FakeModelServer server;
  server.SetHandler([](const agent::fakes::ReceivedRequest&) {
    return FakeReply{.body = "{}", .delay_s = 300.0};
  });
  const std::string transcript = Path("t.jsonl");
  const auto start = Clock::now();
  const RunResult run = Exec({"plan", "--scene", Write("scene.json", kScene), "--json", "--llm",
                              "openai:test", "--llm-url", server.url(), "--transcript", transcript,
                              "put the apple in the bowl"});
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(run.exit_code, 4) << run.err;
  EXPECT_LT(seconds, 25.0) << "the default limit per model call is 20 s";
  EXPECT_GE(seconds, 19.0);
  const json out = run.json();
  EXPECT_EQ(out["status"], "model_failed");
  EXPECT_EQ(out["scene"]["objects"].size(), 3u) << "the scene survives";
  ExpectNoInternalMessage(run);
  std::ifstream in(transcript);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  EXPECT_EQ(json::parse(last)["type"], "end");
}

TEST_F(ReliabilityCli, SigtermWritesTheTranscriptEndAndTheJsonSoFar) {
  FakeModelServer server;
  server.SetHandler([next = 0](const agent::fakes::ReceivedRequest&) mutable {
    if (next++ == 0) {
      return agent::fakes::OpenAIChatReply(
          "Thought: look first.\nAction: get_object_list\nAction Input: ");
    }
    return FakeReply{.body = "{}", .delay_s = 300.0};  // then hangs
  });
  const std::string transcript = Path("t.jsonl");
  const pid_t pid = Spawn({"plan", "--scene", Write("scene.json", kScene), "--json", "--llm",
                           "openai:test", "--llm-url", server.url(), "--transcript", transcript,
                           "put the apple in the bowl"});
  while (server.request_count() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto start = Clock::now();
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 3.0);
  ASSERT_TRUE(WIFEXITED(status)) << "it exits, not killed by the signal";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const json out = json::parse(Read("out.txt"));
  EXPECT_EQ(out["status"], "interrupted");
  ASSERT_EQ(out["steps"].size(), 1u) << "the step before the signal is kept";
  EXPECT_EQ(out["steps"][0]["action"], "get_object_list");
  std::ifstream in(transcript);
  std::vector<json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines.back()["type"], "end");
  EXPECT_EQ(lines.back()["status"], "interrupted");
}

TEST_F(ReliabilityCli, ALyingModelIsNotDone) {
  FakeModelServer server;
  server.SetHandler([](const agent::fakes::ReceivedRequest&) {
    return agent::fakes::OpenAIChatReply("Thought: easy.\nFinal Answer: I put the apple in the bowl.");
  });
  const RunResult run = Exec({"plan", "--scene", Write("scene.json", kScene), "--json", "--llm",
                              "openai:test", "--llm-url", server.url(),
                              "put the apple in the bowl"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const json out = run.json();
  EXPECT_EQ(out["status"], "not_done");
  EXPECT_EQ(out["refused"], true);
  EXPECT_EQ(out["claimed"], "I put the apple in the bowl.");
  EXPECT_THAT(out["final_answer"].get<std::string>(), HasSubstr("013_apple is not where"));
}

}  // namespace
}  // namespace placewise::testing
