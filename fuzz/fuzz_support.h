// What the fuzz targets share: the input as text, and a scene for the parsers that read against
// one (the shipped fruit scene, built in so that a target needs no file).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include <placewise/scene/scene.h>
#include <placewise/scene/scene_io.h>

namespace placewise::fuzz {

inline std::string_view Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A bowl, a plate and fruit: references for phrases, commands and constraint files.
inline const scene::Scene& FruitScene() {
  static const scene::Scene scene = scene::ParseScene(R"({"version": 1,
    "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
      {"id": "029_plate", "position": [-0.25, -0.15, 0.0]},
      {"id": "011_banana", "position": [-0.2, 0.2, 0.0], "yaw": 1.3},
      {"id": "013_apple", "position": [0.0, -0.2, 0.0]},
      {"id": "017_orange", "position": [0.3, -0.2, 0.0]},
      {"id": "025_mug", "position": [0.3, 0.18, 0.0]}],
    "held": {"id": "014_lemon"}})");
  return scene;
}

}  // namespace placewise::fuzz

// Runs the target once on `text` before the first input, so that what its parser builds once per
// process (the catalog, the lexicon, the typo index, the scene above) is not charged to whichever
// input comes first: the time libFuzzer gives each input is then that input's own.
#define PLACEWISE_FUZZ_WARM_UP(text)                                                     \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);     \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                   \
    const std::string_view warm = text;                                                  \
    (void)placewise::fuzz::FruitScene();                                                 \
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(warm.data()), warm.size()); \
    return 0;                                                                            \
  }
