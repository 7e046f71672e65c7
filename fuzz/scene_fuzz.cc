// Scene files (docs/scene-format.md): ParseScene either returns a scene or throws InputError.
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "024_bowl", "position": [0, 0, 0]}]})")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::scene::ParseScene(placewise::fuzz::Text(data, size));
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
