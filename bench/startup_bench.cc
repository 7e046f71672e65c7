// Start-up of the command line, as a user pays it: process wall time of `placewise --help`,
// `placewise place` and `placewise plan --arm none` (p50 and p90 over N runs each, output
// discarded), the shared libraries the binary loads (and how many are VTK's), and the target
// (place and plan p50 <= 80 ms). Side by side, the same commands with the
// point-cloud plug-in preloaded (LD_PRELOAD): the binary as it was, loading PCL and VTK for
// every command. The figure the issue started from was 0.24 s for every command, 135 libraries,
// 29 of them VTK's.
//
//   build/bench/startup_bench [--runs 15]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

double RunMs(const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (status != 0) {
    std::fprintf(stderr, "startup_bench: '%s' failed (%d)\n", command.c_str(), status);
    std::exit(1);
  }
  return ms;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

int CountLines(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  int lines = 0;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) ++lines;
  pclose(pipe);
  return lines;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 15;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(3, std::atoi(argv[i + 1]));
  }
  const std::string binary = PLACEWISE_BINARY;
  const std::string scene = std::string(PLACEWISE_SOURCE_DIR) + "/scenes/fruits.json";
  struct Case {
    const char* name;
    std::string command;
    bool target;
  };
  const std::string plugin = PLACEWISE_CLOUD_PLUGIN;
  const std::vector<Case> cases = {
      {"placewise --help", binary + " --help", false},
      {"placewise place", binary + " place --scene " + scene +
                              " --object 025_mug --where 'to the left of the plate'", true},
      {"placewise plan --arm none", binary + " plan --scene " + scene +
                                        " --arm none 'put the banana in the bowl'", true},
  };
  const int libraries = CountLines("ldd " + binary + " | grep '=>'");
  const int vtk = CountLines("ldd " + binary + " | grep -i vtk");
  std::printf("startup_bench: %s, %d runs each; %d shared libraries (%d of them VTK's)\n",
              binary.c_str(), runs, libraries, vtk);
  const int eager = CountLines("LD_PRELOAD=" + plugin + " ldd " + binary + " | grep '=>'");
  bool met = true;
  std::printf("  %-28s %-28s %s\n", "", "as built (plug-in on demand)",
              "plug-in preloaded (as before)");
  for (const Case& c : cases) {
    std::vector<double> lazy;
    std::vector<double> preloaded;
    const std::string with_plugin = "LD_PRELOAD=" + plugin + " " + c.command;
    RunMs(c.command);  // warm the page cache
    RunMs(with_plugin);
    // Interleaved, so that a busy moment of the machine weighs on both columns alike.
    for (int i = 0; i < runs; ++i) {
      lazy.push_back(RunMs(c.command));
      preloaded.push_back(RunMs(with_plugin));
    }
    const double p50 = Percentile(lazy, 0.5);
    if (c.target) met = met && p50 <= 80.0;
    std::printf("  %-28s p50 %6.1f  p90 %6.1f ms     p50 %6.1f  p90 %6.1f ms%s\n", c.name, p50,
                Percentile(lazy, 0.9), Percentile(preloaded, 0.5), Percentile(preloaded, 0.9),
                c.target ? (p50 <= 80.0 ? "   target p50 <= 80 ms: met"
                                        : "   target p50 <= 80 ms: NOT met")
                         : "");
  }
  std::printf("  libraries loaded: %d as built, %d with the plug-in preloaded\n", libraries, eager);
  std::printf("  before (commit 77c9c24): about 240 ms for every command, 135 libraries, 29 VTK's\n");
  std::printf("  target (place and plan --arm none p50 <= 80 ms): %s\n", met ? "met" : "NOT met");
  return 0;
}
