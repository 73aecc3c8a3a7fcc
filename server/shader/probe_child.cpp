#include "shader/probe_child.hpp"

#include <string.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "log.hpp"
#include "shader/child_process.hpp"

namespace litstream::shader {

namespace {

using nlohmann::json;
using Outcome = ProbeVerdict::Outcome;

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Drawn: return "drawn";
    case Outcome::CompileError: return "compile";
    case Outcome::LinkError: return "link";
    case Outcome::TimedOut: return "timeout";
    case Outcome::Crashed: return "crashed";
    case Outcome::Unavailable: break;
  }
  return "unavailable";
}

std::optional<Outcome> outcome_of(const std::string& name) {
  for (Outcome o : {Outcome::Drawn, Outcome::CompileError, Outcome::LinkError, Outcome::TimedOut,
                    Outcome::Crashed, Outcome::Unavailable})
    if (name == outcome_name(o)) return o;
  return std::nullopt;
}

json optional_text(const std::optional<std::string>& t) { return t ? json(*t) : json(nullptr); }

std::string seconds(std::chrono::milliseconds ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", double(ms.count()) / 1000.0);
  return text;
}

}  // namespace

std::string variant_name(std::size_t variant) {
  return std::string(variant & 2 ? "per-fragment" : "per-vertex") +
         (variant & 1 ? " Blinn" : " Phong");
}

std::string probe_input(const SceneShader& shader) {
  return json{{"lighting", optional_text(shader.lighting)},
              {"deform", optional_text(shader.deform)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

SceneShader parse_probe_input(const std::string& text) {
  const json in = json::parse(text);
  SceneShader shader;
  if (in.at("lighting").is_string()) shader.lighting = in["lighting"].get<std::string>();
  if (in.at("deform").is_string()) shader.deform = in["deform"].get<std::string>();
  return shader;
}

std::string probe_step_line(const std::string& step) { return json{{"step", step}}.dump() + "\n"; }

std::string probe_verdict_line(const ProbeVerdict& v) {
  json out{{"verdict", outcome_name(v.outcome)}, {"variant", v.variant}, {"cpu_cost", v.cpu_cost}};
  if (v.outcome == Outcome::CompileError)
    out.update({{"file", v.file}, {"line", v.line}, {"log", v.log}, {"vertex", v.vertex}});
  if (!v.message.empty()) out["message"] = v.message;
  json timings = json::array();
  for (const auto& t : v.timings)
    timings.push_back({{"variant", t.variant}, {"lecture_ms", t.lecture_ms}, {"own_ms", t.own_ms}});
  out["timings"] = timings;
  return out.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

ProbeVerdict parse_probe_output(const std::string& output) {
  ProbeVerdict v;
  v.outcome = Outcome::Crashed;
  v.message = "the probe gave no verdict";
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object()) continue;  // a driver's own line on stdout
    if (j.contains("step") && j["step"].is_string()) v.step = j["step"].get<std::string>();
    if (!j.contains("verdict") || !j["verdict"].is_string()) continue;
    const auto outcome = outcome_of(j["verdict"].get<std::string>());
    if (!outcome) continue;
    v.outcome = *outcome;
    v.variant = j.value("variant", std::size_t(0));
    v.cpu_cost = j.value("cpu_cost", false);
    v.file = j.value("file", std::string());
    v.line = j.value("line", 0);
    v.log = j.value("log", std::string());
    v.vertex = j.value("vertex", false);
    v.message = j.value("message", std::string());
    v.timings.clear();
    if (j.contains("timings") && j["timings"].is_array())
      for (const auto& t : j["timings"])
        v.timings.push_back({t.value("variant", std::size_t(0)), t.value("lecture_ms", 0.0),
                             t.value("own_ms", 0.0)});
  }
  return v;
}

namespace {

ChildLimits limits_of(const ProbeOptions& options) {
  ChildLimits limits;
  limits.memory_bytes = options.memory_bytes;
  limits.cpu_seconds = options.cpu_seconds;
  limits.deadline = options.deadline;
  return limits;
}

std::unique_ptr<Child> start_child(const ProbeOptions& options, std::string& why) {
  return Child::spawn(options.program.string(),
                      {"shader-probe", "--shaders", options.shader_dir.string()},
                      options.shader_dir, limits_of(options), false, why);
}

ProbeVerdict verdict_of(const ProbeOptions& options, const ChildRun& run) {
  ProbeVerdict v;
  if (!run.started) {
    v.message = "the shader probe could not start: " + run.output;
    return v;
  }
  if (run.exit_code == 127 || run.exit_code == 126) {
    v.message = "the shader probe could not start: " + options.program.string() + " did not run";
    return v;
  }
  v = parse_probe_output(run.output);
  v.took = run.took;
  const std::string during = v.step.empty() ? "" : " (it was " + v.step + ")";
  if (run.timed_out && run.at_deadline.starved(options.deadline)) {
    // The server's own work kept it from running: no verdict on the shader (a 503, retried).
    v.outcome = Outcome::Unavailable;
    v.message =
        "the server was too busy to try the shader in time: in its " + seconds(options.deadline) +
        " s the probe ran " +
        seconds(std::chrono::duration_cast<std::chrono::milliseconds>(run.at_deadline.ran)) +
        " s and waited " +
        seconds(std::chrono::duration_cast<std::chrono::milliseconds>(run.at_deadline.waited)) +
        " s for a CPU" + during + "; retry shortly";
    return v;
  }
  if (run.timed_out) {
    v.outcome = Outcome::TimedOut;
    v.message = "the shader took longer than " + seconds(options.deadline) +
                " s to compile and draw a " + std::to_string(kProbeSize) + "x" +
                std::to_string(kProbeSize) + " probe" + during;
  } else if (run.signal != 0 || run.exit_code != 0) {
    v.outcome = Outcome::Crashed;
    const std::string how = run.signal != 0 ? std::string("signal ") + std::to_string(run.signal) +
                                                  ", " + ::strsignal(run.signal)
                                            : "exit status " + std::to_string(run.exit_code);
    v.message = "the shader crashed the GL driver in the probe process (" + how + ")" +
                (v.step.empty() ? "" : " while " + v.step);
    if (options.memory_bytes != 0)
      v.message += "; it may also have used more than " +
                   std::to_string(options.memory_bytes >> 20) + " MiB, the probe's limit";
  }
  // Before the shader: the child's start, its renderer or the lecture's programs failed, not
  // the student's code (no step at all: it died before its first line, e.g. too little memory
  // for a sanitizer's shadow).
  if ((v.outcome == Outcome::TimedOut || v.outcome == Outcome::Crashed) &&
      (v.step.empty() || v.step == kStepRenderer || v.step == kStepLecture)) {
    v.outcome = Outcome::Unavailable;
    const auto last = run.errors.find_last_not_of('\n');
    const auto line = last == std::string::npos ? std::string() : run.errors.substr(0, last + 1);
    v.message = "the probe process failed before it got the shader: " + v.message +
                (line.empty() ? "" : " (its log: " + line.substr(line.rfind('\n') + 1) + ")");
  }
  return v;
}

// Waits until `child` is ready for the shader, so that its start does not count against the
// deadline; then hands the shader over and reads its verdict.
ProbeVerdict probe_with(Child& child, const ProbeOptions& options, const SceneShader& shader) {
  if (!child.read_until(probe_step_line(kStepReady), options.ready_limit) && child.running()) {
    const ChildRun run = child.finish("", std::chrono::milliseconds(0));  // killed, reaped
    ProbeVerdict v = parse_probe_output(run.output);
    v.outcome = Outcome::Unavailable;
    v.message = "the probe process was not ready for the shader within " +
                seconds(options.ready_limit) + " s" +
                (v.step.empty() ? "" : " (it was " + v.step + ")") +
                ": the server is too busy or its renderer is failing; retry shortly";
    return v;
  }
  return verdict_of(options, child.finish(probe_input(shader), options.deadline));
}

}  // namespace

ProbeVerdict run_probe(const ProbeOptions& options, const SceneShader& shader) {
  std::string why;
  auto child = start_child(options, why);
  if (!child) return verdict_of(options, ChildRun{false, false, -1, 0, why, {}, {}});
  return probe_with(*child, options, shader);
}

Prober::Prober(ProbeOptions options) : options_(std::move(options)) {}
Prober::~Prober() = default;

ProbeVerdict Prober::probe(const SceneShader& shader) {
  std::lock_guard lock(mutex_);
  std::string why;
  // One that ended while it waited (killed from outside) is of no use: a new one, cold.
  if (!next_ || !next_->running()) next_ = start_child(options_, why);
  auto child = std::move(next_);
  if (!child) return verdict_of(options_, ChildRun{false, false, -1, 0, why, {}, {}});
  auto verdict = probe_with(*child, options_, shader);
  child.reset();
  if (verdict.outcome == Outcome::Unavailable && options_.memory_bytes != 0) {
    log::warn("shader", "the shader probe failed under its " +
                            std::to_string(options_.memory_bytes >> 20) +
                            " MiB address-space limit (" + verdict.message +
                            "); probing without that limit from now on");
    options_.memory_bytes = 0;
    verdict = run_probe(options_, shader);
  }
  next_ = start_child(options_, why);  // after: it would take CPU from this one
  return verdict;
}

std::optional<std::string> too_costly(const ProbeVerdict& verdict, double factor) {
  if (factor <= 0 || verdict.outcome != Outcome::Drawn) return std::nullopt;
  const ProbeTiming* worst = nullptr;
  double worst_ratio = 0.0;
  for (const auto& t : verdict.timings) {
    const double ratio = t.own_ms / std::max(t.lecture_ms, 1e-3);
    if (!worst || ratio > worst_ratio) {
      worst = &t;
      worst_ratio = ratio;
    }
  }
  if (!worst || worst_ratio <= factor) return std::nullopt;
  char text[400];
  std::snprintf(text, sizeof text,
                "the shader is too costly: a %dx%d frame took %.2f ms%s with it against %.2f ms "
                "with the lecture's (%s shading), %.1fx; at most %gx is allowed",
                kProbeSize, kProbeSize, worst->own_ms, verdict.cpu_cost ? " of CPU" : "",
                worst->lecture_ms, variant_name(worst->variant).c_str(), worst_ratio, factor);
  return std::string(text);
}

}  // namespace litstream::shader
