// PNG files written with libpng: 8-bit RGB pictures and 16-bit grey depth images. (OpenCV's
// image codecs would do, but they load GDAL and a dozen image libraries into every process that
// links them, a tenth of a second at each start of the command line.)
//
//   WritePngFile("rgb.png", width, height, PngFormat::kRgb8, rgb.data());    // row-major
//   WritePngFile("depth.png", width, height, PngFormat::kGray16, depth.data());
#pragma once

#include <string>

namespace placewise::render {

enum class PngFormat {
  kRgb8,   // 3 bytes per pixel, R G B
  kBgr8,   // 3 bytes per pixel, B G R (OpenCV's order)
  kGray16  // one native-endian uint16 per pixel
};

// Throws scene::InputError ("output") naming the path when it cannot be written.
void WritePngFile(const std::string& path, int width, int height, PngFormat format,
                  const void* pixels);

}  // namespace placewise::render
