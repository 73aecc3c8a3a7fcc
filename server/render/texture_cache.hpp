// GL textures by name, each uploaded once with mipmaps on first use and kept: built-in
// procedural textures, else <texture_dir>/<name>.jpg (or .jpeg). A file that fails to load
// is remembered and not decoded again until it changes on disk (size or modification time).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "render/gl_handles.hpp"

namespace litstream::render {

class TextureCache {
 public:
  explicit TextureCache(std::filesystem::path texture_dir) : dir_(std::move(texture_dir)) {}

  // The texture's GL name; throws FrameInputError (render_errors.hpp) for an unknown name or
  // a file that cannot be read or decoded.
  GLuint get(std::string_view name);

 private:
  // What a texture's file looked like when it failed: a change means "try again".
  struct FileStamp {
    std::filesystem::path path;  // empty: no file found
    std::uintmax_t size = 0;
    std::filesystem::file_time_type modified{};
    bool operator==(const FileStamp&) const = default;
  };
  struct Failure {
    FileStamp stamp;
    std::string message;
  };
  FileStamp stamp(std::string_view name) const;

  std::filesystem::path dir_;
  std::map<std::string, GlTexture, std::less<>> textures_;
  std::map<std::string, Failure, std::less<>> failures_;
};

}  // namespace litstream::render
