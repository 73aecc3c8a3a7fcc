// The names of the textures a scene may use: built-in procedural ones and the *.jpg files of
// the textures folder (by file stem). Needs no GL, so the parameter table can be built first.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace litstream::render {

std::vector<std::string> builtin_texture_names();
std::vector<std::string> texture_names(const std::filesystem::path& texture_dir);

// <texture_dir>/<name>.jpg or .jpeg, whichever is a file; empty when neither is.
std::filesystem::path texture_file(const std::filesystem::path& texture_dir, std::string_view name);

}  // namespace litstream::render
