// Compiles and links GLSL ES 3.00 vertex + fragment shaders, from files or from text with
// other texts spliced in (lighting.glsl, deform.glsl or a room's own); errors name the file,
// the line and carry the driver's info log.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl_handles.hpp"
#include "shader/scene_shader.hpp"
#include "shader/splice.hpp"

namespace litstream::render {

// The texts and how they are spliced: shader/splice.hpp (the checker splices the same way).
using shader::ShaderSplice;
using shader::ShaderText;
using shader::spliced_source;

using shader::ShaderCompileError;  // shader/scene_shader.hpp

// The text of a shader file; throws std::runtime_error naming a file that cannot be read.
std::string read_shader_file(const std::filesystem::path& file);

// Throws ShaderCompileError ("FILE:LINE: shader compile error ...") for a compile error, or
// std::runtime_error for a link error naming both shaders, with the driver's info log.
GlProgram link_program(const ShaderText& vertex, const ShaderSplice& vertex_splice,
                       const ShaderText& fragment, const ShaderSplice& fragment_splice);
// The same for two files as they are (also std::runtime_error when one cannot be read).
GlProgram load_program(const std::filesystem::path& vertex_file,
                       const std::filesystem::path& fragment_file);

// Uniform location; throws when the uniform is not active (for uniforms every variant uses).
GLint uniform_location(GLuint program, const char* name);

}  // namespace litstream::render
