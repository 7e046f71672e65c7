// placewise's own mesh readers (PLY, ASCII or binary, and OBJ): a mesh or an InputError.
#include <placewise/scene/error.h>
#include <placewise/scene/mesh_io.h>
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = placewise::fuzz::Text(data, size);
  try {
    (void)placewise::scene::ParsePly(bytes, "fuzz.ply");
  } catch (const placewise::scene::InputError&) {
  }
  try {
    (void)placewise::scene::ParseObj(bytes, "fuzz.obj");
  } catch (const placewise::scene::InputError&) {
  }
  return 0;
}
