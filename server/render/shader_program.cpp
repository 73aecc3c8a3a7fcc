// Shader file loading, compiling and linking with readable errors (see shader_program.hpp).
#include "render/shader_program.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace litstream::render {

namespace {

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read shader file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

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

// The first line number in a driver log: "0:12(5): error" (Mesa), "ERROR: 0:12:" (others).
std::string first_line_number(const std::string& log) {
  static const std::regex pattern(R"((?:^|\s|ERROR:\s*)\d+:(\d+)[(:])");
  std::smatch m;
  if (std::regex_search(log, m, pattern)) return m[1].str();
  return "?";
}

// Inserts the defines after the first line (#version must stay first) and resets the line count.
std::string with_defines(const std::string& source, const std::vector<std::string>& defines) {
  if (defines.empty()) return source;
  const std::size_t eol = source.find('\n');
  if (eol == std::string::npos) return source;
  std::string out = source.substr(0, eol + 1);
  for (const auto& d : defines) out += "#define " + d + " 1\n";
  out += "#line 2\n";
  out += source.substr(eol + 1);
  return out;
}

GlShader compile(GLenum type, const std::filesystem::path& file,
                 const std::vector<std::string>& defines) {
  const std::string source = with_defines(read_file(file), defines);
  GlShader shader(glCreateShader(type));
  const char* text = source.c_str();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(shader.get(), 1, &text, &length);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(shader.get(), false);
    throw std::runtime_error(file.string() + ":" + first_line_number(log) +
                             ": shader compile error:\n" + log);
  }
  return shader;
}

}  // namespace

GlProgram load_program(const std::filesystem::path& vertex_file,
                       const std::filesystem::path& fragment_file,
                       const std::vector<std::string>& defines) {
  const GlShader vs = compile(GL_VERTEX_SHADER, vertex_file, defines);
  const GlShader fs = compile(GL_FRAGMENT_SHADER, fragment_file, defines);
  GlProgram program(glCreateProgram());
  glAttachShader(program.get(), vs.get());
  glAttachShader(program.get(), fs.get());
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    throw std::runtime_error(vertex_file.string() + " + " + fragment_file.string() +
                             ": shader link error:\n" + info_log(program.get(), true));
  }
  glDetachShader(program.get(), vs.get());
  glDetachShader(program.get(), fs.get());
  return program;
}

GLint uniform_location(GLuint program, const char* name) {
  const GLint location = glGetUniformLocation(program, name);
  if (location < 0) {
    throw std::runtime_error(std::string("shader program has no active uniform '") + name + "'");
  }
  return location;
}

}  // namespace litstream::render
