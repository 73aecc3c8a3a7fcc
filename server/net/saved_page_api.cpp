#include "net/saved_page_api.hpp"

#include <chrono>
#include <ctime>

#include "log.hpp"
#include "net/responses.hpp"
#include "net/saved_page.hpp"
#include "net/shader_api.hpp"
#include "stream/scene_export.hpp"

namespace litstream::net {

namespace {

// "2026-12-20 08:30 UTC"
std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &tm);
  return text;
}

}  // namespace

Response handle_saved_page(ServerState& state, stream::Room& room, const Request& req,
                           std::optional<double> frozen_time) {
  // One snapshot: the parameters, the time and the shader of the same moment.
  const stream::RenderJob job = room.snapshot_job(frozen_time);
  const auto shader = job.shader ? job.shader : room.shader();
  SavedRoom saved;
  saved.room = room.name();
  saved.saved_utc = utc_now();
  saved.time = job.time;
  saved.frozen_time = frozen_time;
  saved.params_version = job.state->version;
  try {
    saved.params = nlohmann::json::parse(job.state->json);
    saved.schema = nlohmann::json::parse(state.schema_text());
    // The page reads the parameters' uniforms and textures from it; its "$schema"/"$id" are
    // addresses, which a file meant to need no network should not even name.
    saved.schema.erase("$schema");
    saved.schema.erase("$id");
    saved.shader = shader_json(state, *shader);
    saved.scene_glb = stream::scene_glb(job.state->params, job.time, state.config().texture_dir);
    const auto& texture = job.state->params.texture;
    stream::TextureFile file = stream::texture_file(state.config().texture_dir, texture);
    saved.texture_name = texture;
    saved.texture_type = file.media_type;
    saved.texture_bytes = std::move(file.bytes);
    Response res =
        body_response(reply_to(req), http::status::ok, "text/html; charset=utf-8",
                      saved_page_html(state.config().web_root, state.config().shader_dir, saved));
    res.set(http::field::content_disposition,
            "attachment; filename=\"" + saved_page_filename(room.name(), shader->version) + "\"");
    res.set("X-Litstream-Version", std::to_string(job.state->version));
    return res;
  } catch (const std::exception& e) {
    log::error("api", "room " + room.name() + ": the saved page could not be made: " + e.what());
    return json_error(reply_to(req), http::status::service_unavailable,
                      std::string("the saved page could not be made: ") + e.what());
  }
}

}  // namespace litstream::net
