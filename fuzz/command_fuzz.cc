// The command grammar: it never throws for what a person says (an unknown word, a missing object,
// text too long or not UTF-8 is a note, a question or a refusal), so nothing is caught here.
#include <placewise/language/command.h>
#include "fuzz/fuzz_support.h"

PLACEWISE_FUZZ_WARM_UP("plase pur teh appel in the bwol next to the plate")

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)placewise::language::ParseCommand(placewise::fuzz::Text(data, size),
                                          placewise::fuzz::FruitScene());
  return 0;
}
