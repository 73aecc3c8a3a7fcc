// GL textures by name, each uploaded once with mipmaps on first use and kept: built-in
// procedural textures, else <texture_dir>/<name>.jpg (or .jpeg).
#pragma once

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

  // The texture's GL name; throws std::runtime_error for an unknown name or a bad file.
  GLuint get(std::string_view name);

 private:
  std::filesystem::path dir_;
  std::map<std::string, GlTexture, std::less<>> textures_;
};

}  // namespace litstream::render
