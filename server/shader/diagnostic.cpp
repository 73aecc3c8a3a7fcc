#include "shader/diagnostic.hpp"

namespace litstream::shader {

std::string_view file_key(File file) { return file == File::Lighting ? "lighting" : "deform"; }

std::string_view file_name(File file) {
  return file == File::Lighting ? "lighting.glsl" : "deform.glsl";
}

std::string_view entry_function(File file) {
  return file == File::Lighting ? "lightWeighting" : "deform";
}

std::string to_string(const Diagnostic& d) {
  return std::string(file_key(d.file)) + ":" + std::to_string(d.line) + ":" +
         std::to_string(d.column) + ": " + d.message;
}

std::string summary(const std::vector<Diagnostic>& errors) {
  if (errors.empty()) return "no errors";
  // Line 0: the file as a whole (a probe's refusal: too slow, too costly, a crash).
  std::string out = std::string(file_name(errors[0].file)) +
                    (errors[0].line > 0 ? " line " + std::to_string(errors[0].line) : "") + ": " +
                    errors[0].message;
  if (errors.size() > 1) out += " (and " + std::to_string(errors.size() - 1) + " more)";
  return out;
}

}  // namespace litstream::shader
