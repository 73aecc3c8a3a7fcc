// The splice and the line mapping: every line of a spliced shader is traced to its piece and
// its line there, and a compiler's position goes back to the student's own line.
#include <gtest/gtest.h>

#include <sstream>

#include "shader/shader_check.hpp"
#include "shader/splice.hpp"

namespace litstream::shader {
namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ShaderSplice, EveryLineIsTracedToItsPieceAndLine) {
  const std::string shader = "#version 300 es\nprecision highp float;\nvoid main() {}\n";
  const ShaderSplice splice{{"PER_FRAGMENT", "BLINN"},
                            {{"lighting.glsl", "float a;\nfloat b;\n"},
                             {"deform.glsl", "float c;"},  // no newline at its end
                             {"empty.glsl", ""}}};
  const auto text = split(spliced_source(shader, splice));
  const auto lines = spliced_lines(shader, splice);
  ASSERT_EQ(lines.size(), text.size());
  const std::vector<std::vector<std::string>> pieces = {
      split(shader), split(splice.includes[0].text), split(splice.includes[1].text), {}};
  int added = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (lines[i].source < 0) {
      ++added;
      EXPECT_EQ(text[i][0], '#') << i;  // a #define or a #line
      continue;
    }
    EXPECT_EQ(text[i], pieces[lines[i].source][lines[i].line - 1]) << "spliced line " << i + 1;
  }
  EXPECT_EQ(added, 2 + 3 + 1);  // two defines, three "#line 1 k", one "#line 2 0"
  EXPECT_EQ(text[3], "#line 1 1");
  EXPECT_EQ(text[6], "#line 1 2");
  EXPECT_EQ(text[8], "#line 1 3");
  EXPECT_EQ(text[9], "#line 2 0");
  EXPECT_EQ(spliced_source(shader, {}), shader) << "nothing to splice: the text as it is";
}

TEST(ShaderSplice, LineCount) {
  EXPECT_EQ(line_count(""), 0);
  EXPECT_EQ(line_count("a"), 1);
  EXPECT_EQ(line_count("a\n"), 1);
  EXPECT_EQ(line_count("a\nb"), 2);
  EXPECT_EQ(line_count("\n\n\n"), 3);
}

// A compiler's (stage, source string, line) goes to the student's file and line.
TEST(ShaderLineMap, CompilerPositionsGoToTheStudentsLines) {
  ShaderSet set{"precision highp float;\nvec3 lightWeighting(vec3 p, vec3 n) {\n  return foo;\n}\n",
                "void deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {}\n",
                {File::Lighting}};
  struct Row {
    CompilerMessage message;
    Stage stage;
    Diagnostic expected;
  };
  const Row rows[] = {
      // In the student's lighting, both stages: its own line, the quoted token's column.
      {{1, 3, "'foo' : undeclared identifier"},
       Stage::Vertex,
       {File::Lighting, 3, 10, "'foo' : undeclared identifier"}},
      {{1, 3, "'foo' : undeclared identifier"},
       Stage::Fragment,
       {File::Lighting, 3, 10, "'foo' : undeclared identifier"}},
      // A token that is not on the line: no column.
      {{1, 2, "'bar' : no such thing"},
       Stage::Vertex,
       {File::Lighting, 2, 0, "'bar' : no such thing"}},
      // Past the file's end (an error found at its end): its last line.
      {{1, 9, "'' : syntax error"}, Stage::Vertex, {File::Lighting, 4, 0, "'' : syntax error"}},
      // In scene.vert, the lecture's: to the student's lightWeighting, saying where it is.
      {{0, 40, "'lightWeighting' : no matching overloaded function found"},
       Stage::Vertex,
       {File::Lighting, 2, 0,
        "in the lecture's scene.vert line 40, which comes with your code: 'lightWeighting' : no "
        "matching overloaded function found"}},
      {{0, 17, "'x' : odd"},
       Stage::Fragment,
       {File::Lighting, 2, 0,
        "in the lecture's scene.frag line 17, which comes with your code: 'x' : odd"}},
      // In deform.glsl, which the student did not edit: the lecture's text, told as such.
      {{2, 8, "'wave' : redefinition"},
       Stage::Vertex,
       {File::Lighting, 2, 0,
        "in the lecture's deform.glsl line 8, which comes with your code: 'wave' : redefinition"}},
  };
  for (const auto& r : rows) {
    EXPECT_EQ(map_position(r.message, r.stage, set), r.expected)
        << to_string(map_position(r.message, r.stage, set));
  }
  // Both edited: deform's own errors stay in deform; scene.vert's naming deform go there.
  set.edited = {File::Lighting, File::Deform};
  EXPECT_EQ(map_position({2, 1, "'t' : odd"}, Stage::Vertex, set).file, File::Deform);
  EXPECT_EQ(map_position({0, 28, "'deform' : no matching overloaded function found"}, Stage::Vertex,
                         set)
                .file,
            File::Deform);
  EXPECT_EQ(map_position({0, 28, "'deform' : no matching overloaded function found"}, Stage::Vertex,
                         set)
                .line,
            1);
}

}  // namespace
}  // namespace litstream::shader
