// Suite files (docs/suites.md): a suite or an InputError.
#include <placewise/eval/scenario.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP(R"({"version": 1, "name": "x", "scenarios": []})")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::eval::ParseSuite(placewise::fuzz::Text(data, size));
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
