// Loads a GLSL ES 3.00 vertex + fragment shader pair from files and links them; errors name
// the file, the line and carry the driver's info log.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "render/gl_handles.hpp"

namespace litstream::render {

// `defines` become "#define NAME 1" lines after the #version line, followed by "#line 2", so
// reported line numbers stay those of the file. Throws std::runtime_error
// "FILE:LINE: shader compile error ..." (or a link error naming both files) with the driver's
// info log; also when a file cannot be read.
GlProgram load_program(const std::filesystem::path& vertex_file,
                       const std::filesystem::path& fragment_file,
                       const std::vector<std::string>& defines = {});

// Uniform location; throws naming the program's files when the uniform is not active.
GLint uniform_location(GLuint program, const char* name);

}  // namespace litstream::render
