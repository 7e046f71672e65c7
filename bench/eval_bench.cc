// The evaluation's targets, through the placewise binary as a user runs it: the paper suite
// offline (with the arm, and without) in ≤ 10 s, and the spatial evaluation of its 16 simple
// scenes × 10 repeats under pose noise in ≤ 10 s; the success counts beside them.
//
//   build/bench/eval_bench [--runs 3]
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

struct Timed {
  double seconds = 0.0;
  nlohmann::json output;
};

// Runs the binary with `args`, its JSON stdout kept; the wall time of the whole process.
Timed Run(const std::string& args) {
  const std::string out = (std::filesystem::temp_directory_path() / "eval_bench.json").string();
  const std::string command = std::string(PLACEWISE_BINARY) + " " + args + " --json > " + out +
                              " 2> /dev/null";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  Timed t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != 0) {
    std::fprintf(stderr, "eval_bench: '%s' failed (status %d)\n", command.c_str(), status);
    std::exit(1);
  }
  std::ifstream in(out);
  t.output = nlohmann::json::parse(in);
  return t;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string paper = std::string(PLACEWISE_SOURCE_DIR) + "/eval/suites/paper.json";
  const std::string extended = std::string(PLACEWISE_SOURCE_DIR) + "/eval/suites/extended.json";
  struct Case {
    const char* label;
    std::string args;
    bool spatial;
  };
  const std::vector<Case> cases = {
      {"paper suite, offline, with the arm", "eval run --suite " + paper, false},
      {"paper suite, offline, --arm none", "eval run --suite " + paper + " --arm none", false},
      {"extended suite, offline, --arm none", "eval run --suite " + extended + " --arm none", false},
      {"spatial: 16 scenes x 10, sigma 0", "eval spatial --suite " + paper + " --repeat 10", true},
      {"spatial: 16 scenes x 10, sigma 1 cm",
       "eval spatial --suite " + paper + " --repeat 10 --noise 0.01", true},
  };
  std::printf("eval_bench: %d runs each, median process wall (2 cores, Release)\n\n", runs);
  std::printf("%-38s %9s %8s %5s   %s\n", "", "wall", "target", "met", "result");
  for (const Case& c : cases) {
    std::vector<double> walls;
    Timed last;
    for (int r = 0; r < runs; ++r) {
      last = Run(c.args);
      walls.push_back(last.seconds);
    }
    const double wall = Median(walls);
    const bool timed = c.label[0] == 'p' || c.spatial;  // the targets
    std::string result;
    if (c.spatial) {
      int satisfied = 0, collided = 0, samples = 0;
      for (const auto& s : last.output["samples"]) {
        ++samples;
        satisfied += s["satisfied"].get<bool>();
        collided += s["collided"].get<bool>();
      }
      result = std::to_string(satisfied) + "/" + std::to_string(samples) + " satisfied, " +
               std::to_string(collided) + " collisions";
    } else {
      const auto& total = last.output["categories"].back();
      result = std::to_string(total["successes"].get<int>()) + "/" +
               std::to_string(total["runs"].get<int>()) + " succeeded";
    }
    std::printf("%-38s %7.2f s %8s %5s   %s\n", c.label, wall, timed ? "10 s" : "",
                timed ? (wall <= 10.0 ? "yes" : "NO") : "", result.c_str());
  }
  return 0;
}
