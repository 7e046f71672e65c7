// Detection files (docs/detections.md): a frame or an InputError.
#include <placewise/perception/detections.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::perception::ParseDetections(placewise::fuzz::Text(data, size));
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
