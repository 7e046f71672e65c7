// Constraint files (docs/constraints.md), checked against a scene: a set or an InputError.
#include <placewise/constraints/constraint.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::constraints::ParseConstraintSet(placewise::fuzz::Text(data, size),
                                                     &placewise::fuzz::FruitScene());
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
