// Texture upload with mipmaps, cached by name (see texture_cache.hpp).
#include "render/texture_cache.hpp"

#include <stdexcept>

#include "log.hpp"
#include "render/texture_image.hpp"

namespace litstream::render {

namespace {

TextureImage load_image(const std::filesystem::path& dir, std::string_view name) {
  if (auto builtin = procedural_texture(name)) return std::move(*builtin);
  for (const char* ext : {".jpg", ".jpeg"}) {
    const auto file = dir / (std::string(name) + ext);
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) return load_jpeg_texture(file);
  }
  throw std::runtime_error("unknown texture \"" + std::string(name) + "\" (not built in, no " +
                           (dir / (std::string(name) + ".jpg")).string() + ")");
}

}  // namespace

GLuint TextureCache::get(std::string_view name) {
  if (auto it = textures_.find(name); it != textures_.end()) return it->second.get();
  const TextureImage image = load_image(dir_, name);
  GlTexture texture = make_texture();
  glBindTexture(GL_TEXTURE_2D, texture.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, image.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  log::info("render", "texture \"" + std::string(name) + "\" " + std::to_string(image.width) +
                          "x" + std::to_string(image.height) + " uploaded");
  const GLuint id = texture.get();
  textures_.emplace(std::string(name), std::move(texture));
  return id;
}

}  // namespace litstream::render
