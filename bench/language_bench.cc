// The language targets, side by side in one process:
//  1. parsing: ParseCommand over every command of the shipped suites (paper, extended, dev, dev2,
//     paraphrase and blind2 to blind4), each on its own scene — per command, target ≤ 2 ms;
//  2. the command line as a user runs it: `placewise plan --arm none --json` on a sample of the
//     same commands, process wall time (start, scene, parse, the ReAct loop, every solve, exit)
//     — p50 target ≤ 500 ms.
// Both print the figure and the target. Sessions parse each command with the discourse of the
// ones before, as `session` does.
//
//   build/bench/language_bench [--repeats 5] [--cli 40] [--only TEXT]
// --only times the commands that contain TEXT, many times, and skips the command line (for a
// profiler).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <placewise/eval/scenario.h>
#include <placewise/language/command.h>
#include <placewise/scene/scene_io.h>
#include "tests/support/stats.h"

namespace {

using namespace placewise;
using placewise::testing::Percentile;
using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::string ShellQuote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Case {
  std::string suite;
  const eval::Scenario* scenario;
};

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  int cli_runs = 40;
  std::string only;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--repeats") repeats = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--cli") cli_runs = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--only") only = argv[i + 1];
  }
  std::vector<eval::Suite> suites;
  for (const char* name : {"paper", "extended", "dev", "dev2", "blind2", "blind3", "blind4", "paraphrase"}) {
    const std::string path = std::string(PLACEWISE_SOURCE_DIR) + "/eval/suites/" + name + ".json";
    if (!std::filesystem::exists(path)) continue;
    suites.push_back(eval::ReadSuiteFile(path));
  }
  std::vector<Case> cases;
  for (const eval::Suite& suite : suites)
    for (const eval::Scenario& s : suite.scenarios) cases.push_back({suite.name, &s});

  // 1. Parsing, every command, `repeats` times each; the figure per command is its fastest run
  // (the others measure the machine).
  std::vector<double> per_command;
  std::vector<double> first_runs;  // each command's first parse: the lexicon's typo memo cold for its words
  std::vector<std::pair<double, std::string>> slowest;
  std::size_t commands = 0, questions = 0, refusals = 0;
  for (const Case& c : cases) {
    language::Discourse discourse;
    for (const std::string& command : c.scenario->commands) {
      if (!only.empty() && (c.suite == "paraphrase" || command.find(only) == std::string::npos))
        continue;
      double best = 1e300;
      language::CommandParse parse;
      for (int r = 0; r < repeats; ++r) {
        const auto start = Clock::now();
        parse = language::ParseCommand(command, c.scenario->scene, discourse);
        const double ms = Ms(Clock::now() - start);
        if (r == 0) first_runs.push_back(ms);
        best = std::min(best, ms);
      }
      per_command.push_back(best);
      // The blind suite's sentences are not printed (DEVELOPERS.md): its times count, its words
      // stay unread.
      if (c.suite != "paraphrase") slowest.push_back({best, c.suite + ": " + command});
      ++commands;
      questions += parse.question.has_value();
      refusals += parse.refusal != language::Refusal::kNone;
      for (const language::Frame& f : parse.frames)
        for (const std::string& id : f.objects) discourse.Mention(id);
    }
  }
  const double parse_max = *std::max_element(per_command.begin(), per_command.end());
  std::printf("language_bench: %zu commands of %zu scenarios (%zu suites), %d repeats each\n",
              commands, cases.size(), suites.size(), repeats);
  std::printf("  parse per command   p50 %.3f ms  p90 %.3f ms  p99 %.3f ms  max %.3f ms   "
              "target <= 2 ms: %s\n",
              Percentile(per_command, 0.5), Percentile(per_command, 0.9),
              Percentile(per_command, 0.99), parse_max, parse_max <= 2.0 ? "met" : "NOT met");
  std::printf("  first parse         p50 %.3f ms  p90 %.3f ms  p99 %.3f ms  max %.3f ms   "
              "(each command's first run, before the typo memo knows its words)\n",
              Percentile(first_runs, 0.5), Percentile(first_runs, 0.9),
              Percentile(first_runs, 0.99), *std::max_element(first_runs.begin(), first_runs.end()));
  std::printf("  (%zu read as questions, %zu as refusals)\n", questions, refusals);
  std::sort(slowest.rbegin(), slowest.rend());
  for (std::size_t i = 0; i < slowest.size() && i < 5; ++i)
    std::printf("    %.3f ms  %s\n", slowest[i].first, slowest[i].second.c_str());

  if (!only.empty()) return 0;
  // 2. The command line: single-command scenarios, every k-th so the sample spans the suites.
  std::vector<const Case*> single;
  for (const Case& c : cases)
    if (c.scenario->commands.size() == 1) single.push_back(&c);
  const std::size_t step = std::max<std::size_t>(1, single.size() / static_cast<std::size_t>(cli_runs));
  const std::string scene_path = (std::filesystem::temp_directory_path() /
                                  ("placewise_language_bench_" + std::to_string(::getpid()) + ".json"))
                                     .string();
  std::vector<double> wall;
  for (std::size_t i = 0; i < single.size() && static_cast<int>(wall.size()) < cli_runs; i += step) {
    const eval::Scenario& s = *single[i]->scenario;
    std::ofstream(scene_path) << scene::WriteScene(s.scene);
    const std::string cli = ShellQuote(PLACEWISE_BINARY) + " plan --arm none --json --scene " +
                            ShellQuote(scene_path) + " " + ShellQuote(s.commands.front()) +
                            " >/dev/null 2>&1";
    const auto start = Clock::now();
    const int rc = std::system(cli.c_str());
    wall.push_back(Ms(Clock::now() - start));
    // 0 done, 3 refused, 5 a question: all answers. Anything else is a failure of the tool.
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    if (code != 0 && code != 3 && code != 5) {
      std::fprintf(stderr, "language_bench: `%s` exited %d\n", cli.c_str(), code);
      return 1;
    }
  }
  std::filesystem::remove(scene_path);
  const double p50 = Percentile(wall, 0.5);
  std::printf("  plan --arm none     p50 %.0f ms  p90 %.0f ms  max %.0f ms over %zu commands   "
              "target p50 <= 500 ms: %s\n",
              p50, Percentile(wall, 0.9), *std::max_element(wall.begin(), wall.end()), wall.size(),
              p50 <= 500.0 ? "met" : "NOT met");
  return 0;
}
