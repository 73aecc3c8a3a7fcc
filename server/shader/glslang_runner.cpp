#include "shader/glslang_runner.hpp"

#include <sstream>

#include "shader/child_process.hpp"

namespace litstream::shader {

GlslangRun run_glslang(const std::vector<std::string>& args, const std::filesystem::path& dir,
                       std::chrono::milliseconds deadline) {
  GlslangRun run;
  const std::string missing =
      std::string(kGlslangValidator) +
      " is not installed (Debian's package glslang-tools): the shader checker needs it";
  const std::string program = find_on_path(kGlslangValidator);
  if (program.empty()) {
    run.output = missing;
    return run;
  }
  ChildLimits limits;
  limits.deadline = deadline;
  const ChildRun child = run_child(program, args, dir, "", limits, true);
  run.started = child.started;
  run.timed_out = child.timed_out;
  run.exit_code = child.exit_code;
  run.output = child.output;
  if (!child.started || child.timed_out) return run;
  if (child.exit_code == 127) {
    run.started = false;
    run.output = missing;
  } else if (child.signal != 0) {
    run.output += "\nglslangValidator ended by signal " + std::to_string(child.signal);
  }
  return run;
}

std::string appendix_a_limits(const std::string& default_config) {
  std::istringstream in(default_config);
  std::string out, line;
  while (std::getline(in, line)) {
    for (const char* key : {"nonInductiveForLoops", "whileLoops", "doWhileLoops"})
      if (line.rfind(std::string(key) + " ", 0) == 0) line = std::string(key) + " 0";
    out += line + "\n";
  }
  return out;
}

}  // namespace litstream::shader
