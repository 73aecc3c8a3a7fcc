// The checks of a student's shader file that need no compiler: size, lines, bytes (NUL,
// UTF-8, ASCII outside comments), the preprocessor directives allowed, no `while` or `do`,
// balanced brackets, and no global declaration of a name the lecture's fixed code declares
// (its attributes, outputs, uniforms and main). Pure: text in, errors out.
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "shader/diagnostic.hpp"

namespace litstream::shader {

inline constexpr std::size_t kMaxSourceBytes = 16 * 1024;
inline constexpr int kMaxSourceLines = 400;

// The names `text` (a GLSL file) declares at global scope: identifiers outside braces and
// parentheses followed by ';', '(', '[' or '=' (attributes, outputs, uniforms, functions).
std::set<std::string> global_names(std::string_view text);

// Errors of `text` as file `file`, in the order found; at most 20. `reserved`: the names it
// may not declare at global scope (global_names() of scene.vert and scene.frag).
std::vector<Diagnostic> check_source_rules(File file, std::string_view text,
                                           const std::set<std::string>& reserved);

}  // namespace litstream::shader
