// The phrase grammar (--where, place_object): constraints, or a PhraseError / ReferenceError
// (both InputErrors) naming what it cannot read.
#include <placewise/language/location.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP("to the left of the bowl, near the plate")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::language::ParsePlacementPhrase(placewise::fuzz::Text(data, size),
                                                    placewise::fuzz::FruitScene(), "014_lemon");
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
