// The phrase grammar (--where, place_object): constraints, or a PhraseError / ReferenceError
// (both InputErrors) naming what it cannot read.
#include <placewise/language/location.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)placewise::language::ParsePlacementPhrase(placewise::fuzz::Text(data, size),
                                                    placewise::fuzz::FruitScene(), "014_lemon");
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
