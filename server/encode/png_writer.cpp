// PNG writing with libpng (see png_writer.hpp).
#include "encode/png_writer.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace litstream::encode {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

struct PngWrite {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWrite() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  *what = message;
  png_longjmp(png, 1);
}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

}  // namespace

std::vector<std::uint8_t> encode_png(const std::uint8_t* rgba, int width, int height,
                                     bool bottom_up) {
  std::vector<png_const_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const int src = bottom_up ? height - 1 - y : y;
    rows[std::size_t(y)] = rgba + std::size_t(src) * std::size_t(width) * 4;
  }
  std::vector<std::uint8_t> out;
  std::string error;
  PngWrite w;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_error, nullptr);
  if (!w.png) throw std::runtime_error("png_create_write_struct failed");
  w.info = png_create_info_struct(w.png);
  if (!w.info) throw std::runtime_error("png_create_info_struct failed");
  // libpng reports errors by longjmp; nothing with a destructor is created after this point.
  if (setjmp(png_jmpbuf(w.png))) throw std::runtime_error("PNG encoding failed: " + error);
  png_set_write_fn(w.png, &out, append_bytes, nullptr);
  // Fast compression: this answers requests; the pictures are smooth and compress well anyway.
  png_set_compression_level(w.png, 3);
  png_set_IHDR(w.png, w.info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(w.png, w.info);
  png_write_image(w.png, const_cast<png_bytepp>(rows.data()));
  png_write_end(w.png, nullptr);
  return out;
}

void write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width, int height,
               bool bottom_up) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encode_png(rgba, width, height, bottom_up);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(file.c_str(), "wb"));
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  if (std::fwrite(bytes.data(), 1, bytes.size(), out.get()) != bytes.size() ||
      std::fflush(out.get()) != 0 || std::ferror(out.get())) {
    throw std::runtime_error(file.string() + ": write error");
  }
}

}  // namespace litstream::encode
