#include "shader/scene_shader.hpp"

#include <utility>

namespace litstream::shader {

std::vector<std::string> variant_defines(std::size_t variant) {
  std::vector<std::string> defines;
  if (variant & 2) defines.emplace_back("PER_FRAGMENT");
  if (variant & 1) defines.emplace_back("BLINN");
  return defines;
}

ShaderCompileError::ShaderCompileError(std::string file, int line, std::string log, bool vertex)
    : std::runtime_error(file + ":" + (line > 0 ? std::to_string(line) : "?") +
                         ": shader compile error:\n" + log),
      file_(std::move(file)), line_(line), log_(std::move(log)), vertex_(vertex) {}

}  // namespace litstream::shader
