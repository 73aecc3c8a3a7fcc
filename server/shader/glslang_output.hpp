// What glslangValidator prints, read: its error lines, and the loops of the syntax tree it
// dumps with -i (each for loop's trip count, and how many times nested loops run in all,
// through the functions they call too). Pure: text in, positions (source string, line) out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace litstream::shader {

// A position in a spliced shader as a compiler names it: source string (-1: none) and line
// (0: none), and what it says there.
struct CompilerMessage {
  int source = -1;
  int line = 0;
  std::string text;
  int column = 0;  // from 1, where the compiler names one (Mesa does, glslang does not)
  bool operator==(const CompilerMessage&) const = default;
};

// The errors of glslang's output ("ERROR: 1:12: 'x' : undeclared identifier"), without its
// closing lines ("compilation terminated", "N compilation errors").
std::vector<CompilerMessage> glslang_errors(std::string_view output);

// The errors of a GL driver's info log: Mesa's "0:12(5): error: `x' undeclared" (with a
// column) and the "ERROR: 0:12: ..." of others; a log with neither is one message.
std::vector<CompilerMessage> driver_errors(std::string_view log);

// The for loops of a syntax tree (glslangValidator -i) that run more than `limit` times, or
// whose nested loops (their bodies, and the functions called there) run more than `limit`
// times in all, or that the tree does not say enough about to count: one message each, at
// the loop's position. Loops must already have the form of GLSL ES 1.00 Appendix A
// (glslang's limits whileLoops, doWhileLoops, nonInductiveForLoops off), so that their
// start, end and step are constants.
std::vector<CompilerMessage> loop_problems(std::string_view tree, long limit);

// Arrays of a syntax tree with more than `per_array` elements, or more than `total` elements
// in all (each array counted once, by its name): one message each, at the first node that
// shows it (a global's position is the Linker Objects' "?": line 0, and the message quotes its
// name). A driver can take minutes over, or crash on, an array of 100,000 elements indexed
// by a varying value (Mesa 22 llvmpipe did).
std::vector<CompilerMessage> array_problems(std::string_view tree, long per_array, long total);

}  // namespace litstream::shader
