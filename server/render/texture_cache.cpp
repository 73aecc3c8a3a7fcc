// Texture upload with mipmaps, cached by name (see texture_cache.hpp).
#include "render/texture_cache.hpp"

#include <stdexcept>

#include "log.hpp"
#include "render/render_errors.hpp"
#include "render/texture_catalog.hpp"
#include "render/texture_image.hpp"

namespace litstream::render {

namespace {

TextureImage load_image(const std::filesystem::path& dir, std::string_view name) {
  if (auto builtin = procedural_texture(name)) return std::move(*builtin);
  if (const auto file = texture_file(dir, name); !file.empty()) return load_jpeg_texture(file);
  throw std::runtime_error("unknown texture \"" + std::string(name) + "\" (not built in, no " +
                           (dir / (std::string(name) + ".jpg")).string() + ")");
}

// The message without the texture folder: it reaches clients ("render failed: ..."), which
// need the file's name, not the server's folders.
std::string without_folder(std::string message, const std::filesystem::path& dir) {
  const std::string folder = (dir / "").string();
  if (dir.empty()) return message;
  for (auto at = message.find(folder); at != std::string::npos; at = message.find(folder, at))
    message.erase(at, folder.size());
  return message;
}

}  // namespace

TextureCache::FileStamp TextureCache::stamp(std::string_view name) const {
  FileStamp s;
  s.path = texture_file(dir_, name);
  if (s.path.empty()) return s;
  std::error_code ec;
  s.size = std::filesystem::file_size(s.path, ec);
  s.modified = std::filesystem::last_write_time(s.path, ec);
  return s;
}

GLuint TextureCache::get(std::string_view name) {
  if (auto it = textures_.find(name); it != textures_.end()) return it->second.get();
  // A failed file is decoded again only once it changed: a room showing a broken texture at
  // 30 fps costs a stat per frame, not a decode.
  if (auto failed = failures_.find(name); failed != failures_.end()) {
    if (failed->second.stamp == stamp(name)) throw FrameInputError(failed->second.message);
    failures_.erase(failed);
  }
  TextureImage image;
  try {
    image = load_image(dir_, name);
  } catch (const std::exception& e) {
    std::string message = without_folder(e.what(), dir_);
    failures_.insert_or_assign(std::string(name), Failure{stamp(name), message});
    throw FrameInputError(message);
  }
  GlTexture texture = make_texture();
  glBindTexture(GL_TEXTURE_2D, texture.get());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               image.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  // Bilinear in the nearest mipmap level, the filter of the WebGL lessons the lecture's code
  // follows. Trilinear (blending two levels) cost llvmpipe about a third of a 640x480 frame.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  log::info("render", "texture \"" + std::string(name) + "\" " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + " uploaded");
  const GLuint id = texture.get();
  textures_.emplace(std::string(name), std::move(texture));
  return id;
}

}  // namespace litstream::render
