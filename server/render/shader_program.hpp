// Loads a GLSL ES 3.00 vertex + fragment shader pair from files and links them; errors name
// the file, the line and carry the driver's info log.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "render/gl_handles.hpp"

namespace litstream::render {

// What is spliced into both shaders of a program, after their #version line, in this order:
// `defines` as "#define NAME 1" lines, then each file of `includes` (e.g. lighting.glsl) whole.
// "#line" directives keep the line numbers the driver reports those of each file: the
// shader's own text is source string 0, include k is source string k + 1.
struct ShaderSplice {
  std::vector<std::string> defines;
  std::vector<std::filesystem::path> includes;
};

// The text the driver compiles for `file` (also what tests and the browser can compare with).
std::string spliced_source(const std::filesystem::path& file, const ShaderSplice& splice);

// Throws std::runtime_error "FILE:LINE: shader compile error ..." naming the file the error
// is in (the shader or an include), or a link error naming both files, with the driver's
// info log; also when a file cannot be read.
GlProgram load_program(const std::filesystem::path& vertex_file,
                       const std::filesystem::path& fragment_file, const ShaderSplice& splice = {});

// Uniform location; throws when the uniform is not active (for uniforms every variant uses).
GLint uniform_location(GLuint program, const char* name);

}  // namespace litstream::render
