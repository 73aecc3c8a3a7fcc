// libFuzzer target: the shader checker's parts that read untrusted text, without glslang (a
// child process per input would be too slow): the text rules of a student's file, glslang's
// and a driver's error lines, the syntax tree's loops, and the mapping of compiler positions
// back to the student's file. Any input must give errors inside the file (a line from 0 to
// its line count, a column from 0), and no crash, hang or exception.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "shader/glslang_output.hpp"
#include "shader/shader_check.hpp"
#include "shader/source_rules.hpp"
#include "shader/splice.hpp"

using namespace litstream::shader;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::set<std::string> reserved{"aVertexPosition", "uMVMatrix", "main"};
  const std::string text(reinterpret_cast<const char*>(data), size);
  const int lines = line_count(text);
  for (const auto& d : check_source_rules(File::Lighting, text, reserved))
    if (d.line < 0 || d.line > lines + 1 || d.column < 0) __builtin_trap();
  // The same bytes as compiler output and as a syntax tree.
  auto messages = glslang_errors(text);
  const auto driver = driver_errors(text);
  messages.insert(messages.end(), driver.begin(), driver.end());
  const auto loops = loop_problems(text, 64);
  messages.insert(messages.end(), loops.begin(), loops.end());
  // ... mapped back into a student's file that is the input itself.
  const ShaderSet set{text,
                      "void deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {}\n",
                      {File::Lighting}};
  for (const auto& m : messages) {
    for (Stage stage : {Stage::Vertex, Stage::Fragment}) {
      const Diagnostic d = map_position(m, stage, set);
      const int in = line_count(set.text(d.file));
      if (d.line < 0 || d.line > std::max(1, in) || d.column < 0) __builtin_trap();
    }
  }
  // The splice's line trace matches the spliced text, whatever the pieces are.
  const ShaderSplice splice{{"BLINN"}, {{"lighting.glsl", text}}};
  const std::string shader = "#version 300 es\nvoid main() {}\n";
  if (spliced_lines(shader, splice).size() !=
      std::size_t(line_count(spliced_source(shader, splice))))
    __builtin_trap();
  return 0;
}
