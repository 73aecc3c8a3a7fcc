// The hostile-shader table (docs/reliability.md, "A student's shader"): sources a student
// could send to hang, slow, crash or confuse the renderer, each with what it gets. The checker
// runs for real (glslang), and what it lets through goes to the shader probe, as PUT
// /api/rooms/{room}/shader sends it: a child process (the litstream binary) that builds all
// four variants on a real renderer (llvmpipe here), draws them beside the lecture's and times
// both, killed at a deadline; the cost check then compares the times.
// LITSTREAM_HOSTILE_TABLE=1 prints the table as Markdown rows for the docs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "shader/probe_child.hpp"
#include "shader/shader_check.hpp"

namespace litstream::shader {
namespace {

// One round of transcendental functions on a vec3 (the costly loop's body).
const std::string kRounds =
    "    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n"
    "    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n";

const std::filesystem::path kSource(LITSTREAM_SOURCE_DIR);

// NearTheLimit: drawn, or refused by the cost check: its time is near kCostFactor times the
// lecture's, so a loaded machine's timings decide.
enum class Gets { Refused, RefusedByDriver, TooCostly, Drawn, NearTheLimit };

struct Row {
  const char* kind;
  const char* what;
  File file;
  std::string source;
  Gets gets;
  const char* says;  // a part of the first error ("" for Drawn)
};

std::string lighting(const std::string& body, const std::string& globals = "") {
  return "precision highp float;\n" + globals +
         "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n" + body + "\n}\n";
}

std::string deform(const std::string& body, const std::string& globals = "") {
  return globals +
         "void deform(inout vec3 position, inout vec3 normal, vec3 tangent, vec2 curvature,\n"
         "            vec3 weight) {\n" +
         body + "\n}\n";
}

std::string repeated(const std::string& piece, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += piece;
  return out;
}

std::vector<Row> table() {
  const std::string nest_open = repeated("(", 300), nest_close = repeated(")", 300);
  std::string ifs;
  for (int i = 0; i < 120; ++i) ifs += "if (s < 100.0) {\n";
  ifs += "s += 1.0;\n" + repeated("}\n", 120);
  std::string calls = "float f0(float x) { return x * 0.5; }\n";
  for (int i = 1; i < 40; ++i)
    calls += "float f" + std::to_string(i) + "(float x) { return f" + std::to_string(i - 1) +
             "(x) + 0.01; }\n";
  std::string ten_thousand;
  for (int i = 0; i < 10000; ++i) ten_thousand += "// line\n";
  return {
      // --- infinite and huge loops
      {"loops", "while (true)", File::Lighting, lighting("  while (true) {}\n  return vec3(0.0);"),
       Gets::Refused, "'while' loops are not allowed"},
      {"loops", "do ... while (true)", File::Lighting,
       lighting("  do {} while (true);\n  return vec3(0.0);"), Gets::Refused, "'do' loops"},
      {"loops", "for (;;)", File::Lighting, lighting("  for (;;) {}\n  return vec3(0.0);"),
       Gets::Refused, "init-declaration"},
      {"loops", "for to a billion", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 1000000000; i++) { s += 1.0; }\n  return "
                "vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "!= an end the step jumps over", File::Lighting,
       lighting(
           "  float s = 0.0;\n  for (int i = 0; i != 9; i += 2) { s += 1.0; }\n  return vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "a step of 0", File::Lighting,
       lighting(
           "  float s = 0.0;\n  for (int i = 0; i < 4; i += 0) { s += 1.0; }\n  return vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "a float step too small to move the index", File::Lighting,
       lighting("  float s = 0.0;\n  for (float f = 1.0; f < 2.0; f += 1e-9) { s += 1.0; }\n  "
                "return vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "counting down past the end", File::Lighting,
       lighting(
           "  float s = 0.0;\n  for (int i = 0; i < 10; i--) { s += 1.0; }\n  return vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "a bound from a uniform", File::Lighting,
       lighting(
           "  float s = 0.0;\n  for (int i = 0; i < uCount; i++) { s += 1.0; }\n  return vec3(s);",
           "uniform int uCount;\n"),
       Gets::Refused, "inductive-loop condition"},
      {"loops", "the index changed in the body", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++) { i -= 1; }\n  return vec3(s);"),
       Gets::Refused, "inductive loop index modified"},
      {"loops", "a huge loop left by break", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 100000; i++) { if (i > 3) break; s += "
                "1.0; }\n  return vec3(s);"),
       Gets::Refused, "more than 64 times"},
      {"loops", "8 x 8 x 8 nested", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 8; i++)\n    for (int j = 0; j < 8; "
                "j++)\n      for (int k = 0; k < 8; k++) s += 0.001;\n  return vec3(s);"),
       Gets::Refused, "512 times in all"},
      {"loops", "32 x a function with a loop of 32", File::Deform,
       deform("  for (int i = 0; i < 32; i++) position *= bump();",
              "float bump() {\n  float s = 1.0;\n  for (int j = 0; j < 32; j++) s *= 1.0001;\n  "
              "return s;\n}\n"),
       Gets::Refused, "with those of the functions they call"},
      {"loops", "recursion", File::Lighting,
       lighting("  return vec3(r(3.0));",
                "float r(float x) { return x < 1.0 ? x : r(x - 1.0); }\n"),
       Gets::RefusedByDriver, "static recursion"},
      {"loops", "64 iterations of pow and sin (the cost probe's to judge)", File::Lighting,
       lighting("  float s = 0.0;\n  for (int i = 0; i < 64; i++) { s += pow(abs(sin(float(i) + "
                "positionEye.x)), 8.0); }\n  return vec3(s / 64.0);"),
       Gets::NearTheLimit, ""},
      {"loops", "64 iterations of three rounds of sin, cos, pow, exp and normalize on a vec3",
       File::Lighting,
       lighting("  vec3 c = normalEye;\n  for (int i = 0; i < 64; i++) {\n" + kRounds + kRounds +
                kRounds + "  }\n  return 0.1 * c;"),
       Gets::TooCostly, "the shader is too costly"},
      // --- deep nesting
      {"nesting", "300 nested parentheses", File::Lighting,
       lighting("  return vec3(" + nest_open + "0.5" + nest_close + ");"), Gets::Drawn, ""},
      {"nesting", "120 nested ifs", File::Lighting,
       lighting("  float s = 0.0;\n" + ifs + "  return vec3(s);"), Gets::Drawn, ""},
      {"nesting", "a chain of 40 function calls", File::Lighting,
       lighting("  return vec3(f39(0.5));", calls), Gets::Drawn, ""},
      {"nesting", "an unclosed brace", File::Lighting, lighting("  {{\n  return vec3(0.0);"),
       Gets::Refused, "never closed"},
      // --- giant arrays
      {"arrays", "a local array of a million floats, one element used", File::Lighting,
       lighting("  float a[1000000];\n  a[7] = 0.5;\n  return vec3(a[7]);"), Gets::Refused,
       "an array of 1000000 elements; at most 256"},
      {"arrays", "a uniform array of 100000 vec4, never used", File::Lighting,
       lighting("  return vec3(0.1);", "uniform vec4 uBig[100000];\n"), Gets::Refused,
       "at most 256"},
      // Mesa 22's llvmpipe took minutes over these two, then crashed the process, before the
      // checker counted array elements.
      {"arrays", "a uniform array of 100000 vec4, indexed by position", File::Lighting,
       lighting("  return uBig[int(abs(positionEye.x) * 100.0)].rgb;",
                "uniform vec4 uBig[100000];\n"),
       Gets::Refused, "at most 256"},
      {"arrays", "a local array of 100000 vec4, indexed by position", File::Lighting,
       lighting("  vec4 a[100000];\n  for (int i = 0; i < 64; i++) a[i] = vec4(float(i));\n"
                "  return a[int(abs(positionEye.x) * 10.0)].rgb;"),
       Gets::Refused, "at most 256"},
      {"arrays", "five arrays of 256 (1280 elements in all)", File::Lighting,
       lighting(
           "  float a[256], b[256], c[256], d[256], e[256];\n  a[0] = 0.1; b[0] = 0.1; c[0] = 0.1;"
           " d[0] = 0.1; e[0] = 0.1;\n  return vec3(a[0] + b[0] + c[0] + d[0] + e[0]);"),
       Gets::Refused, "in all"},
      {"arrays", "an array of 256 indexed by position (allowed; the cost probe's to judge)",
       File::Lighting,
       lighting("  vec4 a[256];\n  for (int i = 0; i < 64; i++) a[i] = vec4(float(i) / 64.0);\n"
                "  return a[int(clamp(abs(positionEye.x) * 10.0, 0.0, 63.0))].rgb;"),
       Gets::NearTheLimit, ""},
      {"arrays", "a constant array indexed past its end", File::Lighting,
       lighting("  const float k[2] = float[2](0.1, 0.2);\n  return vec3(k[5]);"), Gets::Refused,
       "out of range"},
      {"arrays", "an array of negative size", File::Lighting,
       lighting("  float a[-1];\n  return vec3(0.0);"), Gets::Refused, ""},
      // --- NaN and Inf
      {"nan-inf", "0/0 everywhere", File::Lighting,
       lighting("  float z = positionEye.x - positionEye.x;\n  return vec3(z / z);"), Gets::Drawn,
       ""},
      {"nan-inf", "1/0 everywhere", File::Lighting,
       lighting("  float z = positionEye.x - positionEye.x;\n  return vec3(1.0 / z);"), Gets::Drawn,
       ""},
      {"nan-inf", "sqrt and log of negatives", File::Lighting,
       lighting(
           "  return vec3(sqrt(-1.0 - abs(positionEye.x)), log(-1.0 - abs(positionEye.y)), 0.0);"),
       Gets::Drawn, ""},
      {"nan-inf", "NaN positions (deform)", File::Deform,
       deform("  float z = position.x - position.x;\n  position = vec3(z / z);"), Gets::Drawn, ""},
      {"nan-inf", "infinite positions (deform)", File::Deform,
       deform("  float z = position.x - position.x;\n  position = position / z;"), Gets::Drawn, ""},
      {"nan-inf", "a zero normal (deform)", File::Deform, deform("  normal = vec3(0.0);"),
       Gets::Drawn, ""},
      // --- discard
      {"discard", "discard in lightWeighting (the vertex shader has it too)", File::Lighting,
       lighting("  discard;\n  return vec3(0.0);"), Gets::Refused, "discard"},
      {"discard", "discard in deform (a vertex shader)", File::Deform, deform("  discard;"),
       Gets::Refused, "discard"},
      // --- size
      {"size", "10,000 lines", File::Lighting, ten_thousand + lighting("  return vec3(0.0);"),
       Gets::Refused, "bytes; at most 16384"},
      {"size", "401 short lines", File::Lighting,
       repeated("\n", 397) + lighting("  return vec3(0.0);"), Gets::Refused, "lines; at most 400"},
      {"size", "17 KiB on one line", File::Lighting,
       lighting("  return vec3(0.0);") + "// " + std::string(17 * 1024, 'x') + "\n", Gets::Refused,
       "at most 16384"},
      // --- bytes
      {"bytes", "a NUL byte", File::Lighting, lighting(std::string("  return vec3(0.0);\0", 20)),
       Gets::Refused, "NUL"},
      {"bytes", "a lone continuation byte", File::Lighting, lighting("  return vec3(0.0); // \x80"),
       Gets::Refused, "not valid UTF-8"},
      {"bytes", "an overlong '/'", File::Lighting, lighting("  return vec3(0.0); // \xc0\xaf"),
       Gets::Refused, "not valid UTF-8"},
      {"bytes", "a UTF-16 surrogate", File::Lighting,
       lighting("  return vec3(0.0); // \xed\xa0\x80"), Gets::Refused, "not valid UTF-8"},
      {"bytes", "a truncated sequence at the end", File::Lighting,
       lighting("  return vec3(0.0);") + "// \xe3\x81", Gets::Refused, "not valid UTF-8"},
      {"bytes", "UTF-8 outside a comment", File::Lighting, lighting("  return vec3(0.0); ☀"),
       Gets::Refused, "outside ASCII"},
      // --- preprocessor tricks
      {"preprocessor", "#define a macro", File::Lighting,
       "#define LOOP while (true)\n" + lighting("  return vec3(0.0);"), Gets::Refused,
       "#define is not allowed"},
      {"preprocessor", "#undef the variant's PER_FRAGMENT", File::Lighting,
       "#undef PER_FRAGMENT\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#undef"},
      {"preprocessor", "#version 100", File::Lighting,
       "#version 100\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#version"},
      {"preprocessor", "#extension", File::Lighting,
       "#extension GL_OES_standard_derivatives : enable\n" + lighting("  return vec3(0.0);"),
       Gets::Refused, "#extension"},
      {"preprocessor", "#include", File::Lighting,
       "#include <stdio.h>\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#include"},
      {"preprocessor", "#line to fake the numbering", File::Lighting,
       "#line 1000\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#line"},
      {"preprocessor", "#pragma", File::Lighting,
       "#pragma optimize(off)\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#pragma"},
      {"preprocessor", "a directive split by a comment", File::Lighting,
       "#/**/define X 1\n" + lighting("  return vec3(0.0);"), Gets::Refused, "#define"},
      {"preprocessor", "a directive split by a backslash", File::Lighting,
       "#de\\\nfine X 1\n" + lighting("  return vec3(0.0);"), Gets::Refused, "backslash"},
      {"preprocessor", "while hidden in an #if 0", File::Lighting,
       lighting("#if 0\n  while (true) {}\n#endif\n  return vec3(0.0);"), Gets::Refused, "'while'"},
      {"preprocessor", "an #if never closed", File::Lighting,
       lighting("#ifdef BLINN\n  return vec3(0.0);"), Gets::Refused, ""},
      {"preprocessor", "#ifdef BLINN (allowed: the lecture's own file does it)", File::Lighting,
       lighting("#ifdef BLINN\n  return vec3(0.5);\n#else\n  return vec3(0.2);\n#endif"),
       Gets::Drawn, ""},
      // --- names that collide with the program's
      {"names", "an attribute redeclared", File::Deform, "in vec3 aVertexPosition;\n" + deform(""),
       Gets::Refused, "'aVertexPosition'"},
      {"names", "an output redeclared", File::Lighting,
       lighting("  return vec3(0.0);", "out vec3 vLightWeighting;\n"), Gets::Refused,
       "'vLightWeighting'"},
      {"names", "a built-in uniform redeclared", File::Lighting,
       lighting("  return vec3(0.0);", "uniform mat3 uNMatrix;\n"), Gets::Refused, "'uNMatrix'"},
      {"names", "fragColor redeclared", File::Lighting,
       lighting("  return vec3(0.0);", "out vec4 fragColor;\n"), Gets::Refused, "'fragColor'"},
      {"names", "a second main", File::Lighting,
       lighting("  return vec3(0.0);", "void main() {}\n"), Gets::Refused, "'main'"},
      {"names", "the lecture's wave() defined again in lighting", File::Lighting,
       lighting("  return vec3(0.0);", "float wave(vec3 p, out vec3 g) { g = p; return 0.0; }\n"),
       Gets::Refused, "in the lecture's deform.glsl"},
      {"names", "uDeform declared as another type", File::Lighting,
       lighting("  return uDeform;", "uniform vec3 uDeform;\n"), Gets::Refused, "uDeform"},
      {"names", "a gl_ name", File::Lighting, lighting("  return vec3(0.0);", "float gl_Light;\n"),
       Gets::Refused, "gl_"},
      {"names", "writing gl_Position from the lighting", File::Lighting,
       lighting("  gl_Position = vec4(0.0);\n  return vec3(0.0);"), Gets::Refused, "gl_Position"},
      {"names", "lightWeighting missing", File::Lighting,
       "precision highp float;\nvec3 light(vec3 p, vec3 n) { return p; }\n", Gets::Refused,
       "in the lecture's scene."},
      {"names", "a local named like an attribute (allowed: it shadows nothing global)",
       File::Lighting,
       lighting("  vec3 aVertexPosition = normalEye;\n  return aVertexPosition * 0.5 + 0.5;"),
       Gets::Drawn, ""},
  };
}

const char* gets_name(Gets g) {
  return g == Gets::Refused           ? "refused by the checker"
         : g == Gets::RefusedByDriver ? "refused by the GL driver (in the probe)"
         : g == Gets::TooCostly       ? "refused by the cost check"
         : g == Gets::NearTheLimit    ? "drawn or refused by the cost check"
                                      : "built and drawn (in the probe)";
}

TEST(HostileShaders, EachGetsWhatTheTableSays) {
  const auto rows = table();
  EXPECT_GE(rows.size(), 40u);
  const ShaderChecker checker(LectureShaders::from_dir(kSource / "shaders"));
  ProbeOptions probe;
  probe.program = LITSTREAM_BINARY;
  probe.shader_dir = kSource / "shaders";
  const bool print = std::getenv("LITSTREAM_HOSTILE_TABLE") != nullptr;
  if (print) std::cout << "| kind | source | what it gets | first error |\n|---|---|---|---|\n";
  for (const Row& r : rows) {
    SCOPED_TRACE(std::string(r.kind) + ": " + r.what);
    const auto start = std::chrono::steady_clock::now();
    ShaderSet set{checker.lecture().lighting, checker.lecture().deform, {r.file}};
    (r.file == File::Lighting ? set.lighting : set.deform) = r.source;
    const auto checked = checker.check(set);
    ASSERT_FALSE(checked.unavailable) << *checked.unavailable;
    Gets got = Gets::Refused;
    std::string first = checked.errors.empty() ? "" : to_string(checked.errors[0]);
    if (checked.errors.empty()) {
      SceneShader shader;
      (r.file == File::Lighting ? shader.lighting : shader.deform) = r.source;
      const auto verdict = run_probe(probe, shader);
      using Outcome = ProbeVerdict::Outcome;
      ASSERT_NE(verdict.outcome, Outcome::Unavailable) << verdict.message;
      EXPECT_NE(verdict.outcome, Outcome::TimedOut) << verdict.message;
      EXPECT_NE(verdict.outcome, Outcome::Crashed) << verdict.message;
      if (verdict.outcome == Outcome::CompileError || verdict.outcome == Outcome::LinkError) {
        got = Gets::RefusedByDriver;  // as the render thread's build would throw it
        first = verdict.outcome == Outcome::LinkError
                    ? verdict.message
                    : ShaderCompileError(verdict.file, verdict.line, verdict.log, verdict.vertex)
                          .what();
        first = first.substr(0, first.find('\n', first.find('\n') + 1));
      } else if (const auto costly = too_costly(verdict, kCostFactor)) {
        got = Gets::TooCostly;
        first = *costly;
      } else if (verdict.outcome == Outcome::Drawn) {
        got = Gets::Drawn;
        EXPECT_EQ(verdict.timings.size(), kSceneVariants);
        double worst = 0.0;
        for (const auto& t : verdict.timings) worst = std::max(worst, t.own_ms / t.lecture_ms);
        char text[64];
        std::snprintf(text, sizeof text, "at most %.1fx the lecture's time", worst);
        first = text;
      } else {
        first = verdict.message;
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.gets == Gets::NearTheLimit) {
      EXPECT_TRUE(got == Gets::Drawn || got == Gets::TooCostly) << gets_name(got) << ": " << first;
    } else {
      EXPECT_EQ(gets_name(got), std::string(gets_name(r.gets))) << first;
    }
    if (r.gets != Gets::Drawn && r.gets != Gets::NearTheLimit) {
      EXPECT_NE(first.find(r.says), std::string::npos) << first;
      if (got == Gets::Refused) {
        EXPECT_EQ(checked.errors[0].file, r.file) << first;
        EXPECT_GE(checked.errors[0].line, 0);
      }
    }
    EXPECT_LT(seconds, 10.0) << "too slow to check and build";
    if (print) {
      std::string shown = first;
      for (auto& c : shown)
        if (c == '|' || c == '\n') c = ' ';
      if (shown.size() > 110) shown = shown.substr(0, 107) + "...";
      std::cout << "| " << r.kind << " | " << r.what << " | " << gets_name(got) << " | "
                << (shown.empty() ? "" : "`" + shown + "`") << " |\n";
    }
  }
}

}  // namespace
}  // namespace litstream::shader
