// What the render side and the rest share about a room's own shader, without GL: its texts,
// the program variants the renderer builds of them, and the error a driver's compile gives.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace litstream::shader {

// A room's own lighting.glsl and deform.glsl texts, in place of the lecture's (nullopt: the
// lecture's file), checked before they get to a renderer (shader_check.hpp).
struct SceneShader {
  std::optional<std::string> lighting;
  std::optional<std::string> deform;
  bool own() const { return lighting || deform; }
  bool operator==(const SceneShader&) const = default;
};

// The scene program's variants, by index (per_fragment * 2 + blinn), and their #defines.
inline constexpr std::size_t kSceneVariants = 4;
std::vector<std::string> variant_defines(std::size_t variant);

// A driver's compile error: which text it is in (the shader's or an include's name), the
// line there (0: the log names none), the whole log, and the stage.
class ShaderCompileError : public std::runtime_error {
 public:
  ShaderCompileError(std::string file, int line, std::string log, bool vertex);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& log() const { return log_; }
  bool vertex() const { return vertex_; }  // else the fragment shader

 private:
  std::string file_;
  int line_;
  std::string log_;
  bool vertex_;
};

}  // namespace litstream::shader
