#include "shader/shader_check.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "shader/glslang_runner.hpp"
#include "shader/scene_shader.hpp"
#include "shader/source_rules.hpp"
#include "shader/splice.hpp"

namespace litstream::shader {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read shader file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::set<std::string> merged(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

// Line `line` (from 1) of `text`, without its newline.
std::string_view line_of(std::string_view text, int line) {
  for (int n = 1; n < line; ++n) {
    const auto eol = text.find('\n');
    if (eol == std::string_view::npos) return {};
    text.remove_prefix(eol + 1);
  }
  return text.substr(0, text.find('\n'));
}

// The column (from 1, in code points) of `token` as a whole word on `line`, or 0.
int column_of(std::string_view line, std::string_view token) {
  if (token.empty()) return 0;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (auto at = line.find(token); at != std::string_view::npos; at = line.find(token, at + 1)) {
    const bool starts = at == 0 || !word(line[at - 1]) || !word(token.front());
    const bool ends =
        at + token.size() >= line.size() || !word(line[at + token.size()]) || !word(token.back());
    if (!starts || !ends) continue;
    int column = 1;
    for (std::size_t i = 0; i < at; ++i)
      if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) ++column;
    return column;
  }
  return 0;
}

// The first 'quoted' token of a compiler message ("'foo' : undeclared identifier", Mesa's
// "`foo' undeclared").
std::string_view quoted_token(std::string_view text) {
  const auto a = text.find_first_of("'`");
  if (a == std::string_view::npos) return {};
  const auto b = text.find('\'', a + 1);
  if (b == std::string_view::npos) return {};
  return text.substr(a + 1, b - a - 1);
}

// The line of `text` where `function` is defined or first named (1 when it is not).
int function_line(const std::string& text, std::string_view function) {
  for (int n = 1; n <= line_count(text); ++n)
    if (column_of(line_of(text, n), function) > 0) return n;
  return 1;
}

std::string_view stage_file(Stage stage) {
  return stage == Stage::Vertex ? "scene.vert" : "scene.frag";
}

// The splice of variant `v` of `stage`, with `set`'s texts.
ShaderSplice splice_of(Stage stage, std::size_t v, const ShaderSet& set) {
  ShaderSplice s;
  s.defines = variant_defines(v);
  s.includes.push_back({"lighting.glsl", set.lighting});
  if (stage == Stage::Vertex) s.includes.push_back({"deform.glsl", set.deform});
  return s;
}

// A folder of its own under the temporary directory, removed when this ends.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "litstream-shader-XXXXXX").string();
    if (::mkdtemp(pattern.data())) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

LectureShaders LectureShaders::from_dir(const fs::path& dir) {
  return {read_text(dir / "scene.vert"), read_text(dir / "scene.frag"),
          read_text(dir / "lighting.glsl"), read_text(dir / "deform.glsl")};
}

std::optional<File> file_of_source(Stage stage, int source) {
  if (source == 1) return File::Lighting;
  if (source == 2 && stage == Stage::Vertex) return File::Deform;
  return std::nullopt;
}

Diagnostic map_position(const CompilerMessage& m, Stage stage, const ShaderSet& set) {
  const auto in = file_of_source(stage, m.source);
  if (m.line == 0 && m.source == 0 && !quoted_token(m.text).empty()) {
    // A position the compiler does not know (a global of glslang's Linker Objects): the first
    // line of a student's file that names the quoted token.
    for (File f : kFiles) {
      if (!set.edited.contains(f)) continue;
      const std::string& text = set.text(f);
      for (int n = 1; n <= line_count(text); ++n)
        if (const int column = column_of(line_of(text, n), quoted_token(m.text)); column > 0)
          return {f, n, column, m.text};
    }
  }
  if (in && set.edited.contains(*in)) {
    const std::string& text = set.text(*in);
    const int line = std::clamp(m.line, 1, std::max(1, line_count(text)));
    const int column =
        m.column > 0 ? m.column : column_of(line_of(text, line), quoted_token(m.text));
    return {*in, line, column, m.text};
  }
  // In the lecture's text: the student's file the lecture calls into is the suspect.
  File to = set.edited.contains(File::Lighting) ? File::Lighting : File::Deform;
  if (set.edited.size() == 2 && stage == Stage::Vertex &&
      (m.text.find("deform") != std::string::npos || (in && *in == File::Lighting)))
    to = File::Deform;
  const std::string where = in ? std::string("the lecture's ") + std::string(file_name(*in))
                               : std::string("the lecture's ") + std::string(stage_file(stage));
  const std::string& text = set.text(to);
  return {to, function_line(text, entry_function(to)), 0,
          "in " + where + " line " + std::to_string(m.line) +
              ", which comes with your code: " + m.text};
}

ShaderChecker::ShaderChecker(LectureShaders lecture, std::chrono::milliseconds deadline)
    : lecture_(std::move(lecture)), deadline_(deadline),
      reserved_(merged(global_names(lecture_.vertex), global_names(lecture_.fragment))) {}

std::vector<Diagnostic> ShaderChecker::check_rules(const ShaderSet& set) const {
  std::vector<Diagnostic> errors;
  for (File f : kFiles) {
    if (!set.edited.contains(f)) continue;
    auto e = check_source_rules(f, set.text(f), reserved_);
    errors.insert(errors.end(), e.begin(), e.end());
  }
  return errors;
}

std::optional<std::string> ShaderChecker::limits_config(std::string& why) const {
  std::lock_guard lock(mutex_);
  if (config_) return config_;
  TempDir dir;
  const GlslangRun run = run_glslang({"-c"}, dir.path(), deadline_);
  if (!run.started || run.timed_out || run.exit_code != 0) {
    why = run.started ? "glslangValidator -c failed: " + run.output.substr(0, 200) : run.output;
    return std::nullopt;
  }
  config_ = appendix_a_limits(run.output);
  return config_;
}

CheckResult ShaderChecker::check(const ShaderSet& set) const {
  CheckResult result;
  result.errors = check_rules(set);
  if (!result.errors.empty()) return result;
  std::string why;
  const auto config = limits_config(why);
  if (!config) {
    result.unavailable = why;
    return result;
  }
  TempDir dir;
  if (dir.path().empty()) {
    result.unavailable = "cannot make a temporary folder for the shader checker";
    return result;
  }
  std::ofstream(dir.path() / "limits.conf") << *config;
  // Every variant, both stages: one run of glslangValidator, one section of output per file.
  std::vector<std::string> args{"limits.conf", "-i"};
  struct Unit {
    std::string name;
    Stage stage;
  };
  std::vector<Unit> units;
  for (std::size_t v = 0; v < kSceneVariants; ++v) {
    for (Stage stage : {Stage::Vertex, Stage::Fragment}) {
      const bool vertex = stage == Stage::Vertex;
      Unit u{std::string(vertex ? "v" : "f") + std::to_string(v) + (vertex ? ".vert" : ".frag"),
             stage};
      std::ofstream(dir.path() / u.name, std::ios::binary)
          << spliced_source(vertex ? lecture_.vertex : lecture_.fragment, splice_of(stage, v, set));
      args.push_back(u.name);
      units.push_back(std::move(u));
    }
  }
  const GlslangRun run = run_glslang(args, dir.path(), deadline_);
  if (!run.started) {
    result.unavailable = run.output;
    return result;
  }
  if (run.timed_out) {
    result.unavailable = "glslangValidator took longer than " + std::to_string(deadline_.count()) +
                         " ms over this source";
    return result;
  }
  // Split the output at the lines naming each file.
  const auto add = [&](const Diagnostic& d) {
    if (std::find(result.errors.begin(), result.errors.end(), d) == result.errors.end())
      result.errors.push_back(d);
  };
  std::size_t found = 0;
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::string header = units[k].name + "\n";
    const auto at = run.output.find(header);
    if (at == std::string::npos) continue;
    ++found;
    std::size_t end = run.output.size();
    for (std::size_t j = k + 1; j < units.size(); ++j)
      if (const auto next = run.output.find(units[j].name + "\n", at); next != std::string::npos)
        end = std::min(end, next);
    const std::string_view section =
        std::string_view(run.output).substr(at + header.size(), end - at - header.size());
    const auto tree_at = section.find("Shader version:");
    const std::string_view messages = section.substr(0, tree_at);
    const auto errors = glslang_errors(messages);
    for (const auto& e : errors) add(map_position(e, units[k].stage, set));
    if (!errors.empty() || tree_at == std::string_view::npos) continue;
    const std::string_view tree = section.substr(tree_at);
    for (const auto& p : loop_problems(tree, kMaxLoopRuns)) {
      Diagnostic d = map_position(p, units[k].stage, set);
      if (d.column == 0) d.column = column_of(line_of(set.text(d.file), d.line), "for");
      add(d);
    }
    for (const auto& p : array_problems(tree, kMaxArrayElements, kMaxArrayTotal))
      add(map_position(p, units[k].stage, set));
  }
  if (found == 0 && run.exit_code != 0)
    result.unavailable = "glslangValidator failed: " + run.output.substr(0, 300);
  else if (run.exit_code != 0 && result.errors.empty())
    result.errors.push_back(
        {*set.edited.begin(), 0, 0,
         "glslang refused the shader without saying where: " + run.output.substr(0, 300)});
  return result;
}

}  // namespace litstream::shader
