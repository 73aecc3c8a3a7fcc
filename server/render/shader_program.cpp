// Shader file loading, compiling and linking with readable errors (see shader_program.hpp).
#include "render/shader_program.hpp"

#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace litstream::render {

namespace {

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  GLsizei written = 0;
  if (is_program) {
    glGetProgramInfoLog(object, length, &written, log.data());
  } else {
    glGetShaderInfoLog(object, length, &written, log.data());
  }
  log.resize(static_cast<std::size_t>(std::max(written, 0)));
  while (!log.empty() && (log.back() == '\n' || log.back() == '\0')) log.pop_back();
  return log;
}

// Where a driver log puts its first error: source string and line, from "0:12(5): error"
// (Mesa) or "ERROR: 0:12:" (others); nullopt when the log has no such position.
struct LogPosition {
  std::size_t source = 0;
  std::string line;
};
std::optional<LogPosition> first_position(const std::string& log) {
  static const std::regex pattern(R"((?:^|\s|ERROR:\s*)(\d+):(\d+)[(:])");
  std::smatch m;
  if (!std::regex_search(log, m, pattern)) return std::nullopt;
  return LogPosition{std::stoul(m[1].str()), m[2].str()};
}

GlShader compile(GLenum type, const ShaderText& shader, const ShaderSplice& splice) {
  const std::string source = spliced_source(shader.text, splice);
  GlShader object(glCreateShader(type));
  const char* text = source.c_str();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(object.get(), 1, &text, &length);
  glCompileShader(object.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(object.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(object.get(), false);
    const auto at = first_position(log);
    const bool in_include = at && at->source >= 1 && at->source <= splice.includes.size();
    const auto& culprit = in_include ? splice.includes[at->source - 1].name : shader.name;
    throw ShaderCompileError(culprit, at ? std::stoi(at->line) : 0, log, type == GL_VERTEX_SHADER);
  }
  return object;
}

}  // namespace

std::string read_shader_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read shader file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

GlProgram link_program(const ShaderText& vertex, const ShaderSplice& vertex_splice,
                       const ShaderText& fragment, const ShaderSplice& fragment_splice) {
  const GlShader vs = compile(GL_VERTEX_SHADER, vertex, vertex_splice);
  const GlShader fs = compile(GL_FRAGMENT_SHADER, fragment, fragment_splice);
  GlProgram program(glCreateProgram());
  glAttachShader(program.get(), vs.get());
  glAttachShader(program.get(), fs.get());
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    throw std::runtime_error(vertex.name + " + " + fragment.name + ": shader link error:\n" +
                             info_log(program.get(), true));
  }
  glDetachShader(program.get(), vs.get());
  glDetachShader(program.get(), fs.get());
  return program;
}

GlProgram load_program(const std::filesystem::path& vertex_file,
                       const std::filesystem::path& fragment_file) {
  return link_program({vertex_file.string(), read_shader_file(vertex_file)}, {},
                      {fragment_file.string(), read_shader_file(fragment_file)}, {});
}

GLint uniform_location(GLuint program, const char* name) {
  const GLint location = glGetUniformLocation(program, name);
  if (location < 0) {
    throw std::runtime_error(std::string("shader program has no active uniform '") + name + "'");
  }
  return location;
}

}  // namespace litstream::render
