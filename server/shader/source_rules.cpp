#include "shader/source_rules.hpp"

#include <cctype>
#include <cstdint>
#include <optional>

#include "shader/splice.hpp"

namespace litstream::shader {

namespace {

constexpr std::size_t kMaxErrors = 20;

// Where a byte of the text is: line and column (from 1, columns in UTF-8 code points).
struct Position {
  int line = 1;
  int column = 1;
};

// The first byte at which `text` is not UTF-8 (overlong forms, surrogates and code points
// over U+10FFFF are not), or nullopt.
std::optional<std::size_t> invalid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xE  ? 3
                      : (c >> 3) == 0x1E ? 4
                                         : 0;
    if (len == 0 || i + len > text.size()) return i;
    std::uint32_t cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
    for (std::size_t k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d >> 6) != 0x2) return i;
      cp = (cp << 6) | (d & 0x3F);
    }
    const std::uint32_t min[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += len;
  }
  return std::nullopt;
}

Position position_of(std::string_view text, std::size_t at) {
  Position p;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      p.line++;
      p.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      p.column++;
    }
  }
  return p;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// One token of the code (comments removed): an identifier, a number, or one punctuation byte.
struct Token {
  std::string text;
  std::size_t at = 0;       // byte offset in the file
  bool line_start = false;  // the first token of its line
};

// The code of `text` as tokens; comments are skipped. Problems of the text itself (non-ASCII
// outside a comment, a backslash, an unterminated comment) go to `errors`.
std::vector<Token> tokens(std::string_view text, File file, std::vector<Diagnostic>& errors) {
  std::vector<Token> out;
  const auto error = [&](std::size_t at, std::string message) {
    const Position p = position_of(text, at);
    if (errors.size() < kMaxErrors) errors.push_back({file, p.line, p.column, std::move(message)});
  };
  bool line_start = true;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      line_start = true;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
    } else if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string_view::npos) {
        error(i, "this comment is never closed (no */)");
        return out;
      }
      // A block comment that spans lines leaves the next token at a line start, as a newline.
      if (text.substr(i, end - i).find('\n') != std::string_view::npos) line_start = true;
      i = end + 2;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      error(i,
            "a character outside ASCII outside a comment (GLSL ES source is ASCII; UTF-8 is "
            "fine in comments)");
      while (i < text.size() && static_cast<unsigned char>(text[i]) >= 0x80) ++i;
    } else if (c == '\\') {
      error(i, "a backslash is not allowed (no line continuation)");
      ++i;
    } else if (ident_start(c) || std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t j = i + 1;
      while (j < text.size() && (ident_char(text[j]) || text[j] == '.')) {
        if (text[j] == '.' && ident_start(c)) break;  // a member access, not a number
        ++j;
      }
      out.push_back({std::string(text.substr(i, j - i)), i, line_start});
      line_start = false;
      i = j;
    } else {
      out.push_back({std::string(1, c), i, line_start});
      line_start = false;
      ++i;
    }
  }
  return out;
}

const std::set<std::string>& allowed_directives() {
  static const std::set<std::string> allowed{"if", "ifdef", "ifndef", "elif", "else", "endif"};
  return allowed;
}

}  // namespace

std::set<std::string> global_names(std::string_view text) {
  std::vector<Diagnostic> ignored;
  const auto list = tokens(text, File::Lighting, ignored);
  std::set<std::string> names;
  int braces = 0, parens = 0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string& t = list[k].text;
    if (t == "#") {  // a directive: skip its line
      while (k + 1 < list.size() && !list[k + 1].line_start) ++k;
      continue;
    }
    if (t == "precision") {  // "precision highp float;" declares nothing
      while (k + 1 < list.size() && list[k].text != ";") ++k;
      continue;
    }
    if (t == "{") ++braces;
    else if (t == "}") --braces;
    else if (t == "(") ++parens;
    else if (t == ")") --parens;
    else if (braces == 0 && parens == 0 && ident_start(t[0]) && k + 1 < list.size()) {
      const std::string& next = list[k + 1].text;
      if ((next == ";" || next == "(" || next == "[" || next == "=") && t != "layout")
        names.insert(t);
    }
  }
  return names;
}

std::vector<Diagnostic> check_source_rules(File file, std::string_view text,
                                           const std::set<std::string>& reserved) {
  std::vector<Diagnostic> errors;
  const auto whole = [&](std::string message) {
    errors.push_back({file, 0, 0, std::move(message)});
    return errors;
  };
  if (text.size() > kMaxSourceBytes)
    return whole("the file is " + std::to_string(text.size()) + " bytes; at most " +
                 std::to_string(kMaxSourceBytes) + " (16 KiB)");
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const Position p = position_of(text, nul);
    errors.push_back({file, p.line, p.column, "a NUL byte is not allowed in shader source"});
    return errors;
  }
  if (const auto bad = invalid_utf8(text)) {
    const Position p = position_of(text, *bad);
    errors.push_back({file, p.line, p.column, "the text is not valid UTF-8 here"});
    return errors;
  }
  const int lines = line_count(std::string(text));
  if (lines > kMaxSourceLines)
    return whole("the file has " + std::to_string(lines) + " lines; at most " +
                 std::to_string(kMaxSourceLines));

  const auto list = tokens(text, file, errors);
  const auto error = [&](const Token& t, std::string message) {
    const Position p = position_of(text, t.at);
    if (errors.size() < kMaxErrors) errors.push_back({file, p.line, p.column, std::move(message)});
  };
  std::vector<const Token*> open;  // brackets not yet closed
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Token& t = list[k];
    if (t.text == "#" && t.line_start) {
      const bool named = k + 1 < list.size() && !list[k + 1].line_start;
      const std::string name = named ? list[k + 1].text : "";
      if (!allowed_directives().contains(name))
        error(t, "#" + name +
                     " is not allowed: only #if, #ifdef, #ifndef, #elif, #else and "
                     "#endif (the renderer writes #version and the variant's #defines itself)");
      while (k + 1 < list.size() && !list[k + 1].line_start) ++k;  // the rest of the directive
      continue;
    }
    if (t.text == "#") {
      error(t,
            "'#' is only allowed at the start of a line, in #if, #ifdef, #ifndef, #elif, #else "
            "or #endif");
    } else if (t.text == "while" || t.text == "do") {
      error(t, "'" + t.text +
                   "' loops are not allowed: use a for loop with constant bounds, e.g. "
                   "for (int i = 0; i < 8; i++) (GLSL ES 1.00, Appendix A)");
    } else if (t.text == "{" || t.text == "(" || t.text == "[") {
      open.push_back(&t);
    } else if (t.text == "}" || t.text == ")" || t.text == "]") {
      const char want = t.text == "}" ? '{' : t.text == ")" ? '(' : '[';
      if (open.empty() || open.back()->text[0] != want) {
        error(t, "'" + t.text + "' closes nothing" +
                     (open.empty() ? std::string() : ": '" + open.back()->text + "' is open"));
        return errors;  // the rest of the nesting cannot be told
      }
      open.pop_back();
    } else if (ident_start(t.text[0]) && reserved.contains(t.text) && open.empty()) {
      error(t, "'" + t.text +
                   "' is declared by the lecture's scene.vert or scene.frag (an "
                   "attribute, output, uniform or main): your file may not declare it again");
    }
  }
  for (const Token* t : open) error(*t, "'" + t->text + "' is never closed");
  return errors;
}

}  // namespace litstream::shader
