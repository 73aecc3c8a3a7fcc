// Texture → image file bytes (see texture_bytes.hpp).
#include "render/texture_bytes.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "encode/jpeg_encoder.hpp"
#include "encode/png_writer.hpp"
#include "render/texture_catalog.hpp"
#include "render/texture_image.hpp"

namespace litstream::render {

namespace {

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& texture_dir,
                                     std::string_view name) {
  const auto file = texture_file(texture_dir, name);
  std::ifstream in(file, std::ios::binary);
  if (file.empty() || !in)
    throw std::runtime_error("unknown texture \"" + std::string(name) +
                             "\" (not built in, no file)");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::vector<std::uint8_t> texture_jpeg(const std::filesystem::path& texture_dir,
                                       std::string_view name) {
  if (auto builtin = procedural_texture(name)) {
    std::vector<std::uint8_t> out;
    encode::JpegEncoder encoder;
    encoder.encode(builtin->rgba.data(), builtin->width, builtin->height, kEmbeddedJpegQuality,
                   false, out);
    return out;
  }
  return file_bytes(texture_dir, name);  // as it is: re-encoding would only lose quality
}

TextureBytes texture_exact(const std::filesystem::path& texture_dir, std::string_view name) {
  if (auto builtin = procedural_texture(name))
    return {"image/png",
            encode::encode_png(builtin->rgba.data(), builtin->width, builtin->height, false)};
  return {"image/jpeg", file_bytes(texture_dir, name)};
}

}  // namespace litstream::render
