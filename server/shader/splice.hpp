// How a shader's text is put together from pieces: after its #version line the variant's
// #defines, then each included text under "#line 1 k", then "#line 2 0" and the rest. The
// renderer compiles this text, the checker hands it to glslang, and both map the compiler's
// positions (source string, line) back to the piece and its own line.
#pragma once

#include <string>
#include <vector>

namespace litstream::shader {

// A shader source and the name its errors go under (its file, e.g. ".../lighting.glsl").
struct ShaderText {
  std::string name;
  std::string text;
};

// What is spliced into a shader after its #version line, in this order: `defines` as
// "#define NAME 1" lines, then each of `includes` whole. "#line" directives keep the line
// numbers a compiler reports those of each text: the shader's own text is source string 0,
// include k is source string k + 1.
struct ShaderSplice {
  std::vector<std::string> defines;
  std::vector<ShaderText> includes;
};

// The text a compiler gets for `source`.
std::string spliced_source(const std::string& source, const ShaderSplice& splice);

// Where a line of the spliced text comes from: the piece (-1: a line the splice added, i.e. a
// #define or #line; 0: the shader; k >= 1: include k) and its line there, from 1.
struct SplicedLine {
  int source = -1;
  int line = 0;
};
// One entry per line of spliced_source(source, splice), for tests and compilers that report
// lines of the whole text.
std::vector<SplicedLine> spliced_lines(const std::string& source, const ShaderSplice& splice);

// How many lines `text` has (a last line without '\n' counts; "" has none).
int line_count(const std::string& text);

}  // namespace litstream::shader
