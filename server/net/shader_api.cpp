#include "net/shader_api.hpp"

#include <mutex>
#include <nlohmann/json.hpp>

#include "log.hpp"
#include "net/request_auth.hpp"
#include "net/responses.hpp"
#include "params/param_json.hpp"
#include "protocol/client_messages.hpp"
#include "protocol/messages.hpp"
#include "shader/scene_shader.hpp"
#include "stream/render_service.hpp"

namespace litstream::net {

namespace {

using nlohmann::json;
using shader::Diagnostic;
using shader::File;
using Send = std::function<void(Response&&)>;
using Reply = ShaderReply;

json error_body(const std::string& message) { return {{"error", message}, {"path", ""}}; }

protocol::ShaderMessage message_of(const ServerState& state, const stream::ShaderState& s) {
  const shader::LectureShaders* lecture =
      state.shader_checker() ? &state.shader_checker()->lecture() : nullptr;
  const auto file = [&](const std::optional<std::string>& own, File f) {
    return protocol::ShaderFile{own ? *own : lecture ? lecture->text(f) : std::string(), bool(own)};
  };
  return {s.version, file(s.sources.lighting, File::Lighting), file(s.sources.deform, File::Deform),
          s.fallback};
}

json errors_json(const std::vector<Diagnostic>& errors) {
  json list = json::array();
  for (const auto& e : errors)
    list.push_back({{"file", shader::file_key(e.file)},
                    {"line", e.line},
                    {"column", e.column},
                    {"message", e.message}});
  return list;
}

void refused(const Reply& reply, const std::vector<Diagnostic>& errors) {
  reply(http::status::bad_request,
        {{"error", "the shader was not applied: " + shader::summary(errors)},
         {"errors", errors_json(errors)}});
}

// A driver's refusal of one variant, as the student's errors.
std::vector<Diagnostic> driver_diagnostics(std::exception_ptr error, const shader::ShaderSet& set) {
  std::vector<Diagnostic> out;
  const File first = set.edited.empty() ? File::Lighting : *set.edited.begin();
  try {
    std::rethrow_exception(error);
  } catch (const shader::ShaderCompileError& e) {
    const auto stage = e.vertex() ? shader::Stage::Vertex : shader::Stage::Fragment;
    for (const auto& m : shader::driver_errors(e.log())) {
      auto d = shader::map_position(m, stage, set);
      if (m.source < 0) d = {first, 0, 0, "the GL driver: " + m.text};
      if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(std::move(d));
    }
  } catch (const std::exception& e) {  // a link error
    out.push_back({first, 0, 0, std::string("the GL driver: ") + e.what()});
  }
  return out;
}

// The render thread's trials of one PUT: the answer goes once every one has told.
struct Trials {
  std::mutex mutex;  // guards the rest
  std::size_t left = 0;
  std::vector<Diagnostic> errors;
  std::optional<std::string> unavailable;  // the renderer could not try (rebuilt, stopping)
};

void apply(ServerState& state, stream::Room& room, shader::SceneShader next, const Reply& reply) {
  const auto applied = room.set_shader(std::move(next));
  log::info("shader", "room " + room.name() + ": shader version " +
                          std::to_string(applied->version) +
                          (applied->sources.own() ? " (its own)" : " (the lecture's)"));
  reply(http::status::ok, shader_json(state, *applied));
}

// The probe child's verdict on what the checker passed (shader/probe_child.hpp): true when
// the shader may go on to the render thread, else the answer is sent.
bool probe_passes(const ServerState& state, const std::string& who, const shader::SceneShader& next,
                  const shader::ShaderSet& set, const Reply& reply) {
  using Outcome = shader::ProbeVerdict::Outcome;
  const auto probed = state.prober().probe(next);
  const File first = set.edited.empty() ? File::Lighting : *set.edited.begin();
  const std::string took = " (probe " + std::to_string(probed.took.count()) + " ms)";
  switch (probed.outcome) {
    case Outcome::Drawn: {
      const auto costly = shader::too_costly(probed, state.config().shader_cost_factor);
      if (!costly) return true;
      log::info("shader", who + ": refused: " + *costly + took);
      refused(reply, {{first, 0, 0, *costly}});
      return false;
    }
    case Outcome::CompileError:
      refused(reply, driver_diagnostics(std::make_exception_ptr(shader::ShaderCompileError(
                                            probed.file, probed.line, probed.log, probed.vertex)),
                                        set));
      return false;
    case Outcome::LinkError:
      refused(reply,
              driver_diagnostics(std::make_exception_ptr(std::runtime_error(probed.message)), set));
      return false;
    case Outcome::TimedOut:
    case Outcome::Crashed:
      log::warn("shader", who + ": refused: " + probed.message + took);
      refused(reply, {{first, 0, 0, probed.message}});
      return false;
    case Outcome::Unavailable: break;
  }
  log::error("shader", who + ": the shader probe could not run: " + probed.message);
  reply(http::status::service_unavailable,
        error_body("the shader probe could not run: " + probed.message));
  return false;
}

// On the worker: check, probe in a child process (which compiles, links and draws every
// variant), then build on the render thread the variant `room` draws now, then `passed`. The
// other variants are built when a room first draws them (each holds a render thread for up
// to about 60 ms on llvmpipe: building all four for every PUT held the other rooms back).
void check_and_build(ServerState& state, const std::string& who, std::shared_ptr<stream::Room> room,
                     shader::SceneShader next, shader::ShaderSet set, Reply reply,
                     std::function<void()> passed) {
  const auto checked = state.shader_checker()->check(set);
  if (checked.unavailable) {
    log::error("shader", who + ": the checker could not run: " + *checked.unavailable);
    return reply(http::status::service_unavailable,
                 error_body("the shader checker could not run: " + *checked.unavailable));
  }
  if (!checked.errors.empty()) return refused(reply, checked.errors);
  if (!probe_passes(state, who, next, set, reply)) return;
  auto shader = std::make_shared<const shader::SceneShader>(next);
  auto trials = std::make_shared<Trials>();
  const std::vector<std::size_t> variants{stream::RenderService::variant_drawn(*room)};
  trials->left = variants.size();
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const std::size_t v = variants[k];
    auto built = [set, reply, passed, trials](std::exception_ptr error) {
      std::unique_lock lock(trials->mutex);
      if (error) {
        try {
          std::rethrow_exception(error);
        } catch (const shader::ShaderCompileError&) {
          for (auto& d : driver_diagnostics(error, set))
            if (std::find(trials->errors.begin(), trials->errors.end(), d) == trials->errors.end())
              trials->errors.push_back(std::move(d));
        } catch (const std::exception& e) {
          const std::string what = e.what();
          // A refusal of the service comes as "render failed: ..." (RenderService::try_shader).
          if (what.starts_with("render failed") || what.find("shutting down") != what.npos)
            trials->unavailable = what;
          else
            for (auto& d : driver_diagnostics(error, set)) trials->errors.push_back(std::move(d));
        }
      }
      if (--trials->left > 0) return;
      lock.unlock();
      if (trials->unavailable)
        return reply(http::status::service_unavailable,
                     error_body("the shader could not be tried: " + *trials->unavailable));
      if (!trials->errors.empty()) return refused(reply, trials->errors);
      passed();
    };
    if (!state.try_shader(room, shader, v, built)) {
      // The variants queued before this one still answer into `trials`: count this and the
      // rest as not tried.
      std::unique_lock lock(trials->mutex);
      trials->unavailable = "too many frames and shaders are queued; retry shortly";
      const std::size_t untried = variants.size() - k;
      trials->left -= untried;
      if (trials->left > 0) return;
      lock.unlock();
      return reply(http::status::service_unavailable, error_body(*trials->unavailable));
    }
  }
}

}  // namespace

json shader_json(const ServerState& state, const stream::ShaderState& shader) {
  return protocol::shader_document(message_of(state, shader));
}

std::string shader_message(const ServerState& state, const stream::ShaderState& shader) {
  return protocol::wire_text(message_of(state, shader));
}

shader::ShaderSet shader_set(const ServerState& state, const shader::SceneShader& next,
                             const protocol::ShaderRequest& request) {
  const auto& lecture = state.shader_checker()->lecture();
  shader::ShaderSet set;
  set.lighting = next.lighting.value_or(lecture.lighting);
  set.deform = next.deform.value_or(lecture.deform);
  if (request.lighting && *request.lighting) set.edited.insert(File::Lighting);
  if (request.deform && *request.deform) set.edited.insert(File::Deform);
  return set;
}

std::optional<std::string> shaders_unavailable(const ServerState& state) {
  if (state.shader_checker()) return std::nullopt;
  return "rooms cannot have their own shaders: the lecture's shaders could not be read at start "
         "(see the server's log)";
}

void try_shader_set(ServerState& state, std::string who, std::shared_ptr<stream::Room> trial_room,
                    shader::SceneShader next, shader::ShaderSet set, ShaderReply reply,
                    std::function<void()> passed) {
  const bool queued = state.post_shader_check([&state, who, trial_room, next, set, reply, passed] {
    check_and_build(state, who, trial_room, next, set, reply, passed);
  });
  if (!queued)
    reply(http::status::service_unavailable,
          error_body("too many shaders are being checked; retry shortly"));
}

std::string first_error(const nlohmann::json& refusal) {
  const auto errors = refusal.find("errors");
  if (errors == refusal.end() || !errors->is_array() || errors->empty())
    return refusal.value("error", std::string());
  const json& e = errors->front();
  const int line = e.value("line", 0);
  return e.value("file", std::string()) + ".glsl" +
         (line > 0 ? " line " + std::to_string(line) : std::string()) + ": " +
         e.value("message", std::string());
}

void change_shader(ServerState& state, std::shared_ptr<stream::Room> room,
                   const protocol::ShaderRequest& request, ShaderReply reply) {
  if (const auto why = shaders_unavailable(state))
    return reply(http::status::service_unavailable, error_body(*why));
  shader::SceneShader next = room->shader()->sources;
  if (request.lighting) next.lighting = *request.lighting;
  if (request.deform) next.deform = *request.deform;
  shader::ShaderSet set = shader_set(state, next, request);
  if (set.edited.empty()) return apply(state, *room, next, reply);  // back to the lecture's
  // Another own file of the room's (not in this change) was checked when it was applied;
  // errors in it are told as in it, all the same.
  if (next.lighting) set.edited.insert(File::Lighting);
  if (next.deform) set.edited.insert(File::Deform);
  // A refusal stays with the room until the next success (the teacher's tile shows it).
  auto recorded = [room, reply](http::status status, const json& body) {
    if (status == http::status::bad_request) room->shader_refused(first_error(body));
    reply(status, body);
  };
  try_shader_set(state, "room " + room->name(), room, next, std::move(set), recorded,
                 [&state, room, next, recorded] { apply(state, *room, next, recorded); });
}

void handle_shader(ServerState& state, std::shared_ptr<stream::Room> room, const Request& req,
                   Send send, std::string_view client) {
  const auto method = req.method();
  const ReplyTo to = reply_to(req);
  if (method == http::verb::get)
    return send(json_response(to, http::status::ok, shader_json(state, *room->shader())));
  if (method != http::verb::put && method != http::verb::delete_)
    return send(method_not_allowed(req, "GET, PUT, DELETE"));
  if (auto refusal = check_write(state, *room, req, client)) return send(std::move(*refusal));
  auto reply = [send, to](http::status status, const json& body) {
    Response res = json_response(to, status, body);
    if (status == http::status::service_unavailable) res.set(http::field::retry_after, "1");
    send(std::move(res));
  };
  if (method == http::verb::delete_) {
    if (!room->shader()->sources.own())
      return reply(http::status::ok, shader_json(state, *room->shader()));
    return change_shader(state, std::move(room),
                         {std::optional<std::string>(), std::optional<std::string>()}, reply);
  }
  if (media_type(req) != "application/json")
    return send(json_error(to, http::status::unsupported_media_type,
                           "PUT needs Content-Type application/json"));
  protocol::Parsed<protocol::ShaderRequest> parsed = protocol::MessageError{};
  try {
    parsed = protocol::parse_shader_request(params::parse_json_text(req.body()), false);
  } catch (const std::exception& e) {
    return send(json_error(to, http::status::bad_request, e.what()));
  }
  if (const auto* e = std::get_if<protocol::MessageError>(&parsed))
    return send(json_error(to, http::status::bad_request, e->message, e->path));
  change_shader(state, std::move(room), std::get<protocol::ShaderRequest>(parsed), reply);
}

}  // namespace litstream::net
