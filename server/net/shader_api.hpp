// GET, PUT and DELETE /api/rooms/{room}/shader (and /api/shader): a room's own lighting.glsl
// and deform.glsl. PUT checks the new source (shader/shader_check.hpp, on a worker thread),
// builds every program variant on the first render thread between frames, and only then
// applies it; any error answers 400 with each error at the student's own line, and nothing
// changes. The same write rules as the parameters (token, lock, --patch-rate, origin).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "net/http_types.hpp"
#include "net/server_state.hpp"
#include "protocol/client_messages.hpp"

namespace litstream::net {

// The shader document of `room` (GET's body, and the "shader" WebSocket message's keys).
nlohmann::json shader_json(const ServerState& state, const stream::ShaderState& shader);
// The "shader" WebSocket message of `shader`, as text.
std::string shader_message(const ServerState& state, const stream::ShaderState& shader);

// A change of `room`'s shader, from a PUT or a "shader" WebSocket message (the caller has
// checked that it may change the room): checked, tried, then applied; `reply` gets the
// answer's status and body (PUT's), at once or later on another thread.
using ShaderReply = std::function<void(http::status, const nlohmann::json&)>;
void change_shader(ServerState& state, std::shared_ptr<stream::Room> room,
                   const protocol::ShaderRequest& request, ShaderReply reply);

// The files the checker reads for `next`, the sources a change makes; the non-null files of
// `request` are the sender's own (errors are told at their lines).
shader::ShaderSet shader_set(const ServerState& state, const shader::SceneShader& next,
                             const protocol::ShaderRequest& request);
// Why no room may have its own shader on this server (the lecture's files were not read at
// start), else nullopt.
std::optional<std::string> shaders_unavailable(const ServerState& state);
// Tries `next` once, on the shader worker: the checker, the probe child, then every program
// variant built on the first render thread (`trial_room` only carries the trial there). Then
// `passed` (on the render thread), or `reply` with the refusal: 400 with the line-mapped
// errors, or 503. `who` names the change in the log ("room x", "class y").
void try_shader_set(ServerState& state, std::string who, std::shared_ptr<stream::Room> trial_room,
                    shader::SceneShader next, shader::ShaderSet set, ShaderReply reply,
                    std::function<void()> passed);
// The first error of a refused change's 400 body: "lighting.glsl line 4: …".
std::string first_error(const nlohmann::json& refusal);

void handle_shader(ServerState& state, std::shared_ptr<stream::Room> room, const Request& req,
                   std::function<void(Response&&)> send, std::string_view client);

}  // namespace litstream::net
