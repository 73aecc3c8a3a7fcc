// The shader checker's table: each source, which file it is, and what the student is told
// (nothing, or an error at a line whose message says why). glslangValidator runs for real.
#include <gtest/gtest.h>

#include <filesystem>

#include "shader/glslang_output.hpp"
#include "shader/shader_check.hpp"
#include "shader/source_rules.hpp"

namespace litstream::shader {
namespace {

const std::filesystem::path kShaders = std::filesystem::path(LITSTREAM_SOURCE_DIR) / "shaders";

const ShaderChecker& checker() {
  static const ShaderChecker c(LectureShaders::from_dir(kShaders));
  return c;
}

// A lighting file whose lightWeighting() body is `body` (after "precision highp float;").
std::string lighting(const std::string& body, const std::string& globals = "") {
  return "precision highp float;\n" + globals +
         "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n" + body + "\n}\n";
}

CheckResult check_lighting(const std::string& text) {
  return checker().check({text, checker().lecture().deform, {File::Lighting}});
}

CheckResult check_deform(const std::string& text) {
  return checker().check({checker().lecture().lighting, text, {File::Deform}});
}

std::string all(const CheckResult& r) {
  std::string out = r.unavailable ? "unavailable: " + *r.unavailable + "\n" : "";
  for (const auto& e : r.errors) out += to_string(e) + "\n";
  return out;
}

TEST(ShaderCheck, TheLecturesOwnFilesPass) {
  const auto& l = checker().lecture();
  const auto r = checker().check({l.lighting, l.deform, {File::Lighting, File::Deform}});
  EXPECT_TRUE(r.ok()) << all(r);
}

struct Row {
  const char* what;
  File file;
  std::string source;
  int line;             // of the first error; -1: no error
  const char* message;  // a part of the first error's message
};

TEST(ShaderCheck, Table) {
  const Row rows[] = {
      {"ambient only", File::Lighting, lighting("  return vec3(0.2);"), -1, ""},
      {"a constant loop", File::Lighting,
       lighting("  vec3 s = vec3(0.0);\n  for (int i = 0; i < 8; i++) { s += vec3(0.01); }\n  "
                "return s;"),
       -1, ""},
      {"nested loops of 8 x 8 = 64", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++) {\n    for (int j = 0; j < 8; "
                "j++) { s += 0.001; }\n  }\n  return vec3(s);"),
       -1, ""},
      {"nested loops of 8 x 9 = 72", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++) {\n    for (int j = 0; j < 9; "
                "j++) { s += 0.001; }\n  }\n  return vec3(s);"),
       4, "72 times in all"},
      {"a loop of 65", File::Lighting,
       lighting(
           "  float s = 0.0;\n  for (int i = 0; i < 65; i++) { s += 0.001; }\n  return vec3(s);"),
       4, "more than 64 times"},
      {"a loop that never ends (!= with a step past the end)", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i != 7; i += 2) { s += 0.001; }\n  return "
                "vec3(s);"),
       4, "more than 64 times"},
      {"a float loop of 0.5 steps to 16 (33 runs)", File::Lighting,
       lighting("  float s = 0.0;\n  for (float f = 0.0; f <= 16.0; f += 0.5) { s += 0.001; }\n  "
                "return vec3(s);"),
       -1, ""},
      {"a loop through a function called in a loop: 8 x 16", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++) { s += f(); }\n  return vec3(s);",
                "float f() {\n  float s = 0.0;\n  for (int j = 0; j < 16; j++) { s += 0.001; }\n  "
                "return s;\n}\n"),
       9, "with those of the functions they call"},
      {"while", File::Lighting,
       lighting("  float s = 0.0;\n  while (s < 1.0) { s += 0.1; }\n  return vec3(s);"), 4,
       "'while' loops are not allowed"},
      {"do", File::Lighting,
       lighting("  float s = 0.0;\n  do { s += 0.1; } while (s < 1.0);\n  return vec3(s);"), 4,
       "'do' loops are not allowed"},
      {"a loop bound by a uniform", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < n; i++) { s += 0.1; }\n  return vec3(s);",
                "uniform int n;\n"),
       5, "inductive-loop condition"},
      {"a loop whose index changes in its body", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++) { i = 0; }\n  return vec3(s);"), 4,
       "inductive loop index modified"},
      {"for (;;)", File::Lighting, lighting("  for (;;) { }\n  return vec3(0.0);"), 3,
       "init-declaration"},
      {"#define", File::Lighting, "#define X 1\n" + lighting("  return vec3(X);"), 1,
       "#define is not allowed"},
      {"#version", File::Lighting, "#version 300 es\n" + lighting("  return vec3(0.0);"), 1,
       "#version is not allowed"},
      {"#extension", File::Lighting,
       "#extension GL_EXT_shader_texture_lod : enable\n" + lighting("  return vec3(0.0);"), 1,
       "#extension is not allowed"},
      {"#include", File::Lighting, "#include \"x.glsl\"\n" + lighting("  return vec3(0.0);"), 1,
       "#include is not allowed"},
      {"#ifdef BLINN is fine", File::Lighting,
       lighting("#ifdef BLINN\n  return vec3(1.0);\n#else\n  return vec3(0.5);\n#endif"), -1, ""},
      {"#line", File::Lighting, lighting("#line 100\n  return vec3(0.0);"), 3,
       "#line is not allowed"},
      {"a directive after a comment (a comment is white space)", File::Lighting,
       "/* x */ #define X 1\n" + lighting("  return vec3(0.0);"), 1, "#define is not allowed"},
      {"a '#' in the middle of a line", File::Lighting, lighting("  return vec3(0.0); # define X"),
       3, "'#' is only allowed"},
      {"a directive on a line continued by a backslash", File::Lighting,
       "#def\\\nine X 1\n" + lighting("  return vec3(0.0);"), 1, "a backslash is not allowed"},
      {"redeclaring an attribute", File::Lighting,
       lighting("  return vec3(0.0);", "in vec3 aVertexPosition;\n"), 2,
       "'aVertexPosition' is declared by the lecture's"},
      {"redeclaring an output", File::Lighting,
       lighting("  return vec3(0.0);", "out vec3 vLightWeighting;\n"), 2, "'vLightWeighting'"},
      {"redeclaring a built-in uniform", File::Deform,
       "uniform mat4 uMVMatrix;\nvoid deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) "
       "{}\n",
       1, "'uMVMatrix'"},
      {"a second main", File::Deform,
       "void main() {}\nvoid deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {}\n", 1,
       "'main'"},
      {"a local named like an attribute is fine", File::Lighting,
       lighting("  vec3 aVertexPosition = positionEye;\n  return aVertexPosition * 0.0;"), -1, ""},
      {"a syntax error, at the student's line", File::Lighting,
       lighting("  vec3 x = ;\n  return x;"), 3, "syntax error"},
      {"an undeclared name, with its column", File::Lighting, lighting("  return foo;"), 3,
       "'foo'"},
      {"the function renamed: told at scene.vert's call, in the student's file", File::Lighting,
       "precision highp float;\nvec3 light(vec3 p, vec3 n) { return p; }\n", 1,
       "in the lecture's scene."},
      {"deform without normal moves", File::Deform,
       "void deform(inout vec3 position, inout vec3 normal, vec3 tangent, vec2 curvature, vec3 "
       "weight) {\n"
       "  position *= 1.1;\n}\n",
       -1, ""},
      {"deform of the wrong signature", File::Deform, "void deform(inout vec3 position) {}\n", 1,
       "deform"},
      {"an unclosed brace (the outer one is told)", File::Lighting,
       lighting("  if (true) {\n  return vec3(0.0);"), 2, "'{' is never closed"},
      {"a brace that closes nothing", File::Lighting, lighting("  return vec3(0.0);\n}"), 5,
       "closes nothing"},
      {"an unclosed comment", File::Lighting, lighting("  return vec3(0.0); /* no end"), 3,
       "never closed"},
      {"Japanese in a comment is fine", File::Lighting,
       "// 環境光だけ\n" + lighting("  return vec3(0.2); // アンビエント"), -1, ""},
      {"Japanese in code", File::Lighting, lighting("  return vec3(0.2) * 光;"), 3,
       "outside ASCII"},
  };
  for (const auto& r : rows) {
    const auto result =
        r.file == File::Lighting ? check_lighting(r.source) : check_deform(r.source);
    ASSERT_FALSE(result.unavailable) << r.what << ": " << *result.unavailable;
    if (r.line < 0) {
      EXPECT_TRUE(result.errors.empty()) << r.what << ":\n" << all(result);
      continue;
    }
    ASSERT_FALSE(result.errors.empty()) << r.what << ": accepted";
    const auto& e = result.errors.front();
    EXPECT_EQ(e.file, r.file) << r.what << ": " << all(result);
    EXPECT_EQ(e.line, r.line) << r.what << ": " << all(result);
    EXPECT_NE(e.message.find(r.message), std::string::npos) << r.what << ": " << all(result);
  }
}

TEST(ShaderCheck, ColumnsAreTheStudents) {
  const auto r = check_lighting(
      lighting("  float s = 0.0;\n  while (s < 1.0) { s += 0.1; }\n  return vec3(s);"));
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0].column, 3);  // "  while"
  const auto u = check_lighting(lighting("  return foo;"));
  ASSERT_FALSE(u.errors.empty());
  EXPECT_EQ(u.errors[0].column, 10) << all(u);  // "  return foo;"
  const auto d = check_lighting("\n\n#define X\n" + lighting("  return vec3(0.0);"));
  ASSERT_FALSE(d.errors.empty());
  EXPECT_EQ(d.errors[0].line, 3);
  EXPECT_EQ(d.errors[0].column, 1);
}

TEST(ShaderCheck, SizesAndBytes) {
  const auto reserved = std::set<std::string>{};
  const std::string big(kMaxSourceBytes + 1, ' ');
  auto e = check_source_rules(File::Lighting, big, reserved);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 0);
  EXPECT_NE(e[0].message.find("at most 16384"), std::string::npos);
  std::string lines;
  for (int i = 0; i < 401; ++i) lines += "\n";
  e = check_source_rules(File::Deform, lines, reserved);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("401 lines; at most 400"), std::string::npos);
  EXPECT_TRUE(check_source_rules(File::Deform, lines.substr(1), reserved).empty()) << "400 is fine";
  e = check_source_rules(File::Lighting, std::string("float a;\nfloat\0b;", 17), reserved);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 2);
  EXPECT_EQ(e[0].column, 6);
  EXPECT_NE(e[0].message.find("NUL"), std::string::npos);
  for (const std::string bad : {"\xff", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80",
                                "\xf4\x90\x80\x80", "\xe3\x81", "\x80"}) {
    e = check_source_rules(File::Lighting, "// " + bad + "\n", reserved);
    ASSERT_EQ(e.size(), 1u) << bad.size();
    EXPECT_NE(e[0].message.find("not valid UTF-8"), std::string::npos);
    EXPECT_EQ(e[0].column, 4);
  }
}

TEST(ShaderCheck, GlobalNamesOfTheLecturesShaders) {
  const auto& l = checker().lecture();
  const auto vert = global_names(l.vertex);
  for (const char* name :
       {"aVertexPosition", "aVertexNormal", "aTextureCoordinates", "aTangent", "aCurvature",
        "aWeight", "uMVMatrix", "uPMatrix", "uNMatrix", "vTextureCoordinates", "vLightWeighting",
        "vPositionEye", "vNormalEye", "main"})
    EXPECT_TRUE(vert.contains(name)) << name;
  const auto frag = global_names(l.fragment);
  for (const char* name : {"uSampler", "fragColor", "main"})
    EXPECT_TRUE(frag.contains(name)) << name;
  EXPECT_FALSE(vert.contains("location"));
  EXPECT_FALSE(vert.contains("position")) << "a local of main";
}

TEST(GlslangOutput, ErrorLines) {
  const auto e = glslang_errors(
      "v0.vert\nERROR: 1:12: 'foo' : undeclared identifier \nERROR: 0:3: '' : compilation "
      "terminated \nERROR: 2 compilation errors.  No code generated.\nERROR: odd\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], (CompilerMessage{1, 12, "'foo' : undeclared identifier"}));
  EXPECT_EQ(e[1], (CompilerMessage{-1, 0, "odd"}));
}

TEST(GlslangOutput, LoopsOfATree) {
  // glslangValidator -i of for (int i = 0; i < 8; i++) { for (int j = 10; j > 2; j -= 3) {} }
  // (8 x 3 = 24), in a function at source string 1.
  const char* tree =
      "1:5  Function Definition: f( ( global void)\n"
      "1:6    Sequence\n"
      "1:7      Sequence\n"
      "1:7        Sequence\n"
      "1:7          move second child to first child ( temp mediump int)\n"
      "1:7            'i' ( temp mediump int)\n"
      "1:7            Constant:\n"
      "1:7              0 (const int)\n"
      "1:7        Loop with condition tested first\n"
      "1:7          Loop Condition\n"
      "1:7          Compare Less Than ( temp bool)\n"
      "1:7            'i' ( temp mediump int)\n"
      "1:7            Constant:\n"
      "1:7              8 (const int)\n"
      "1:7          Loop Body\n"
      "1:8          Sequence\n"
      "1:8            Sequence\n"
      "1:8              Sequence\n"
      "1:8                move second child to first child ( temp mediump int)\n"
      "1:8                  'j' ( temp mediump int)\n"
      "1:8                  Constant:\n"
      "1:8                    10 (const int)\n"
      "1:8              Loop with condition tested first\n"
      "1:8                Loop Condition\n"
      "1:8                Compare Greater Than ( temp bool)\n"
      "1:8                  'j' ( temp mediump int)\n"
      "1:8                  Constant:\n"
      "1:8                    2 (const int)\n"
      "1:8                Loop Body\n"
      "1:8                Sequence\n"
      "1:8                Loop Terminal Expression\n"
      "1:8                subtract second child into first child ( temp mediump int)\n"
      "1:8                  'j' ( temp mediump int)\n"
      "1:8                  Constant:\n"
      "1:8                    3 (const int)\n"
      "1:7          Loop Terminal Expression\n"
      "1:7          Post-Increment ( temp mediump int)\n"
      "1:7            'i' ( temp mediump int)\n"
      "0:?   Linker Objects\n";
  EXPECT_TRUE(loop_problems(tree, 24).empty());
  const auto p = loop_problems(tree, 23);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].source, 1);
  EXPECT_EQ(p[0].line, 7);
  EXPECT_NE(p[0].text.find("24 times in all"), std::string::npos) << p[0].text;
  const auto both = loop_problems(tree, 2);
  ASSERT_EQ(both.size(), 2u) << "each loop alone runs more than twice";
  EXPECT_EQ(both[0].line, 8);
  EXPECT_NE(both[0].text.find("more than 2 times"), std::string::npos);
  EXPECT_EQ(both[1].line, 7);
  // A loop whose form the tree does not show is refused, not guessed.
  EXPECT_EQ(loop_problems("0:3  Loop with condition tested first\n0:3    Loop Body\n", 64).size(),
            1u);
}

}  // namespace
}  // namespace litstream::shader
