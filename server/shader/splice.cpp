#include "shader/splice.hpp"

#include <algorithm>

namespace litstream::shader {

std::string spliced_source(const std::string& source, const ShaderSplice& splice) {
  if (splice.defines.empty() && splice.includes.empty()) return source;
  const std::size_t eol = source.find('\n');  // #version must stay the first line
  if (eol == std::string::npos) return source;
  std::string out = source.substr(0, eol + 1);
  for (const auto& d : splice.defines) out += "#define " + d + " 1\n";
  for (std::size_t k = 0; k < splice.includes.size(); ++k) {
    out += "#line 1 " + std::to_string(k + 1) + "\n";
    out += splice.includes[k].text;
    if (out.back() != '\n') out += '\n';
  }
  out += "#line 2 0\n";
  out += source.substr(eol + 1);
  return out;
}

int line_count(const std::string& text) {
  const auto newlines = std::count(text.begin(), text.end(), '\n');
  return int(newlines) + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

std::vector<SplicedLine> spliced_lines(const std::string& source, const ShaderSplice& splice) {
  std::vector<SplicedLine> out;
  const auto piece = [&](int index, const std::string& text, int first) {
    for (int n = first; n <= line_count(text); ++n) out.push_back({index, n});
  };
  if ((splice.defines.empty() && splice.includes.empty()) ||
      source.find('\n') == std::string::npos) {
    piece(0, source, 1);
    return out;
  }
  out.push_back({0, 1});  // #version
  for (std::size_t d = 0; d < splice.defines.size(); ++d) out.push_back({});
  for (std::size_t k = 0; k < splice.includes.size(); ++k) {
    out.push_back({});  // #line 1 k
    piece(int(k) + 1, splice.includes[k].text, 1);
  }
  out.push_back({});  // #line 2 0
  piece(0, source, 2);
  return out;
}

}  // namespace litstream::shader
