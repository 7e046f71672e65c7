// A fuzz target without libFuzzer, for the Release build: runs each input file once through
// LLVMFuzzerTestOneInput (after LLVMFuzzerInitialize, when the target has one) and prints its
// time as libFuzzer does, "Executed FILE in 6.25 ms" (to the hundredth), so that bench/fuzz can
// time the fuzzers' corpus on the parsers as users run them, without sanitizers or coverage.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  int unreadable = 0;
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      ++unreadable;
      continue;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
    std::fprintf(stderr, "Executed %s in %.2f ms\n", argv[i], took.count());
  }
  return unreadable == 0 ? 0 : 1;
}
