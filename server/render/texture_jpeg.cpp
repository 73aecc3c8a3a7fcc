// Texture → JPEG bytes (see texture_jpeg.hpp).
#include "render/texture_jpeg.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "encode/jpeg_encoder.hpp"
#include "render/texture_catalog.hpp"
#include "render/texture_image.hpp"

namespace litstream::render {

std::vector<std::uint8_t> texture_jpeg(const std::filesystem::path& texture_dir,
                                       std::string_view name) {
  std::vector<std::uint8_t> out;
  if (auto builtin = procedural_texture(name)) {
    encode::JpegEncoder encoder;
    encoder.encode(builtin->rgba.data(), builtin->width, builtin->height, kEmbeddedJpegQuality,
                   false, out);
    return out;
  }
  // A file goes as it is: re-encoding would only lose quality.
  const auto file = texture_file(texture_dir, name);
  std::ifstream in(file, std::ios::binary);
  if (file.empty() || !in)
    throw std::runtime_error("unknown texture \"" + std::string(name) +
                             "\" (not built in, no file)");
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return out;
}

}  // namespace litstream::render
