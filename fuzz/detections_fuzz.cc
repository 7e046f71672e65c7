// Detection files (docs/detections.md): a frame or an InputError.
#include <placewise/perception/detections.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP(R"({"version": 1, "table": {"size": [0.9, 0.6]}, "detections": []})")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::perception::ParseDetections(placewise::fuzz::Text(data, size));
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
