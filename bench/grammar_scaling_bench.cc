// The two grammars at their limits, side by side in one process: ParsePlacementPhrase (a
// `--where` phrase) and ParseCommand on texts that grow by repeating one pattern — clauses,
// lists, nested descriptions, negations, unknown words, typos, runs of "&" — from 12 to 100
// words (the limit, docs/limits.md). For each it prints the time of one parse at each length and
// the growth from 50 to 100 words: about 2 is linear, 4 quadratic. Target: every parse at 100
// words within 10 ms (Release; the fuzzers' 100 ms per input under ASan, about ten times slower).
//
//   build/bench/grammar_scaling_bench [--repeats 5]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <placewise/language/command.h>
#include <placewise/language/location.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include "fuzz/fuzz_support.h"

namespace {

using namespace placewise;
using Clock = std::chrono::steady_clock;

struct Family {
  const char* name;
  std::string head;     // said once
  std::string pattern;  // repeated until the text has the words asked for
};

// `head`, then `pattern` again and again, cut at `words` words.
std::string Grow(const Family& f, int words) {
  std::string text = f.head;
  while (static_cast<int>(scene::CountWords(text)) < words)
    text += (text.empty() ? "" : " ") + f.pattern;
  // Cut to exactly `words` words.
  int n = 0;
  bool in = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool space = text[i] == ' ';
    if (!space && !in && ++n > words) return text.substr(0, i - 1);
    in = !space;
  }
  return text;
}

template <typename F>
double BestMs(int repeats, F&& parse) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    parse();
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--repeats") repeats = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::vector<int> lengths = {12, 25, 50, 100};
  const std::vector<Family> phrases = {
      {"clauses", "", "to the left of the bowl and"},
      {"list", "near", "the bowl, the plate, the apple,"},
      {"between", "between", "the bowl and the plate and"},
      {"negations", "", "not"},
      {"distances", "", "10 cm"},
      {"unknown words", "near the", "zork"},
      {"typos", "", "nxet ot teh bwol"},
      {"runs of &", "near the bowl", "& &"},
      {"articles", "near", "the"},
  };
  const std::vector<Family> commands = {
      {"clauses", "", "put the apple in the bowl and"},
      {"descriptions", "put the apple next to the bowl", "that is next to the plate"},
      {"list", "put", "the apple, the orange, the banana,"},
      {"unknown words", "put the apple", "zork"},
      {"typos", "", "plase pur teh appel in teh bwol"},
      {"questions", "", "where is the apple and"},
      {"runs of &", "put the apple", "& &"},
  };
  // The lexicon and the typo index are built once per process, before any figure.
  (void)language::ParseCommand("plase pur teh appel in the bwol", fuzz::FruitScene());

  double worst = 0.0;
  auto table = [&](const char* title, const std::vector<Family>& families, auto parse) {
    std::printf("\n%s: one parse (ms, best of %d)\n%-16s", title, repeats, "");
    for (int n : lengths) std::printf(" %7d w", n);
    std::printf("  100 w / 50 w\n");
    for (const Family& f : families) {
      std::vector<double> ms;
      for (int n : lengths) {
        const std::string text = Grow(f, n);
        ms.push_back(BestMs(repeats, [&] { parse(text); }));
      }
      worst = std::max(worst, ms.back());
      std::printf("%-16s", f.name);
      for (double m : ms) std::printf(" %9.2f", m);
      std::printf("  %12.1f\n", ms[3] / std::max(ms[2], 1e-6));
    }
  };
  table("ParsePlacementPhrase (--where)", phrases, [](const std::string& text) {
    try {
      (void)language::ParsePlacementPhrase(text, fuzz::FruitScene(), "014_lemon");
    } catch (const scene::InputError&) {
    }
  });
  table("ParseCommand", commands,
        [](const std::string& text) { (void)language::ParseCommand(text, fuzz::FruitScene()); });
  std::printf("\nslowest parse at 100 words: %.2f ms (target <= 10 ms): %s\n", worst,
              worst <= 10.0 ? "met" : "NOT met");
  return 0;
}
