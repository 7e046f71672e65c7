#include <placewise/render/png.h>

#include <png.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include <placewise/scene/error.h>

namespace placewise::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void WritePngFile(const std::string& path, int width, int height, PngFormat format,
                  const void* pixels) {
  const auto fail = [&path](const std::string& why) {
    return scene::InputError("output", "cannot write PNG '" + path + "'" + why);
  };
  if (width <= 0 || height <= 0 || !pixels) throw fail(": the image is empty");
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw fail("");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw fail(": out of memory");
  }
  const bool gray = format == PngFormat::kGray16;
  const int bytes_per_pixel = gray ? 2 : 3;
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  const auto* base = static_cast<const std::uint8_t*>(pixels);
  for (int r = 0; r < height; ++r) {
    rows[static_cast<std::size_t>(r)] = const_cast<png_bytep>(
        base + static_cast<std::size_t>(r) * static_cast<std::size_t>(width) * bytes_per_pixel);
  }
  // libpng reports errors by longjmp: nothing with a destructor may be created past this point.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw fail("");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               gray ? 16 : 8, gray ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  if (format == PngFormat::kBgr8) png_set_bgr(png);
  if (gray && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw fail("");
}

}  // namespace placewise::render
