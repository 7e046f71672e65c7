// Point clouds (PCD, ASCII, binary or binary_compressed, and PLY) through placewise's own
// readers (not PCL's), as `scene import --cloud` reads them: a cloud or an InputError. The bytes
// go to a file (the readers read files), PCD or PLY by the input's first byte, so one corpus
// holds both.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <placewise/perception/cloud.h>
#include <placewise/scene/error.h>
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string stem = "/tmp/placewise_cloud_fuzz_" + std::to_string(getpid());
  const std::string path = stem + (size > 0 && data[0] == 'p' ? ".ply" : ".pcd");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)placewise::perception::ReadPointCloud(path);
  } catch (const placewise::scene::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
