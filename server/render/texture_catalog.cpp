// Texture names: the built-in procedural ones, then the JPEG files of the textures folder.
#include "render/texture_catalog.hpp"

#include <algorithm>

namespace litstream::render {

std::filesystem::path texture_file(const std::filesystem::path& texture_dir,
                                   std::string_view name) {
  for (const char* ext : {".jpg", ".jpeg"}) {
    auto file = texture_dir / (std::string(name) + ext);
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) return file;
  }
  return {};
}

std::vector<std::string> builtin_texture_names() { return {"checker", "white", "bricks", "earth"}; }

std::vector<std::string> texture_names(const std::filesystem::path& texture_dir) {
  std::vector<std::string> names = builtin_texture_names();
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(texture_dir, ec)) {
    const auto ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".jpg" || ext == ".jpeg")) {
      files.push_back(entry.path().stem().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (auto& f : files) {
    if (std::find(names.begin(), names.end(), f) == names.end()) names.push_back(std::move(f));
  }
  return names;
}

}  // namespace litstream::render
