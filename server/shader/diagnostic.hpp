// One error in a student's shader source, at the student's own position, and the names of the
// two files a room may replace.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace litstream::shader {

// The files of a room's shader, as the API names them.
enum class File { Lighting, Deform };
inline constexpr File kFiles[] = {File::Lighting, File::Deform};
std::string_view file_key(File file);   // "lighting", "deform"
std::string_view file_name(File file);  // "lighting.glsl", "deform.glsl"
// The function of the file that the lecture's code calls: "lightWeighting", "deform".
std::string_view entry_function(File file);

struct Diagnostic {
  File file = File::Lighting;
  int line = 0;    // from 1 in the student's text; 0: the file as a whole
  int column = 0;  // from 1; 0: the compiler names no column
  std::string message;
  bool operator==(const Diagnostic&) const = default;
};

// "lighting:12:5: message" (tests and logs).
std::string to_string(const Diagnostic& d);
std::string summary(const std::vector<Diagnostic>& errors);  // the first one, and how many more

}  // namespace litstream::shader
