// Constraint files (docs/constraints.md), checked against a scene: a set or an InputError.
#include <placewise/constraints/constraint.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP(R"({"object": "014_lemon",
    "constraints": [{"relation": "left_of", "reference": "024_bowl"}]})")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::constraints::ParseConstraintSet(placewise::fuzz::Text(data, size),
                                                     &placewise::fuzz::FruitScene());
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
