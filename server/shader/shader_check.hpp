// The checker of a room's shader before anything compiles it on a render thread: the text
// rules (source_rules.hpp), then glslang's front end over every variant the renderer builds,
// spliced exactly as the renderer splices them, with GLSL ES 1.00 Appendix A's loop limits and
// at most kMaxLoopRuns runs of any nest of loops. Every error is at the student's own line of
// the student's own file: positions in the spliced program are mapped back (map_position).
#pragma once

#include <chrono>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "shader/diagnostic.hpp"
#include "shader/glslang_output.hpp"

namespace litstream::shader {

inline constexpr long kMaxLoopRuns = 64;
inline constexpr long kMaxArrayElements = 256;  // one array
inline constexpr long kMaxArrayTotal = 1024;    // every array of the program together

// The lecture's texts a room's files are spliced into or stand in for.
struct LectureShaders {
  std::string vertex;                                                       // scene.vert
  std::string fragment;                                                     // scene.frag
  std::string lighting;                                                     // lighting.glsl
  std::string deform;                                                       // deform.glsl
  static LectureShaders from_dir(const std::filesystem::path& shader_dir);  // throws
  const std::string& text(File file) const { return file == File::Lighting ? lighting : deform; }
};

// A room's two files as they would be compiled, and which of them are the student's own
// (errors are told in those; the others are the lecture's).
struct ShaderSet {
  std::string lighting;
  std::string deform;
  std::set<File> edited;
  const std::string& text(File file) const { return file == File::Lighting ? lighting : deform; }
};

enum class Stage { Vertex, Fragment };
// The file of a compiler's source string in a spliced scene shader (vertex: 1 lighting,
// 2 deform; fragment: 1 lighting), or nullopt for the shader's own text (0) or anything else.
std::optional<File> file_of_source(Stage stage, int source);
// A compiler's message at (source, line) of a spliced scene shader, as an error in one of the
// student's files: at its line (clamped to the file) and, where the message quotes a token
// found on that line, its column. A message in the lecture's own text (scene.*, or a file the
// student did not edit) goes to the student's file that the lecture's code calls, at the
// line that defines the called function, saying where it really is.
Diagnostic map_position(const CompilerMessage& message, Stage stage, const ShaderSet& set);

struct CheckResult {
  std::vector<Diagnostic> errors;
  // The checker itself could not run (glslangValidator missing, too slow): nothing is known.
  std::optional<std::string> unavailable;
  bool ok() const { return errors.empty() && !unavailable; }
};

class ShaderChecker {
 public:
  explicit ShaderChecker(LectureShaders lecture,
                         std::chrono::milliseconds deadline = std::chrono::seconds(5));
  const LectureShaders& lecture() const { return lecture_; }
  // Thread safe; runs glslangValidator once (twice the first time, for its configuration).
  CheckResult check(const ShaderSet& set) const;
  // Only the text rules (no compiler): for tests and the fuzz target.
  std::vector<Diagnostic> check_rules(const ShaderSet& set) const;

 private:
  std::optional<std::string> limits_config(std::string& why) const;

  const LectureShaders lecture_;
  const std::chrono::milliseconds deadline_;
  const std::set<std::string> reserved_;  // what scene.vert and scene.frag declare
  mutable std::mutex mutex_;              // guards config_
  mutable std::optional<std::string> config_;
};

}  // namespace litstream::shader
