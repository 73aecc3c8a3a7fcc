// Everything the sessions of one server share: configuration, the parameter table, rooms,
// the render service, metrics, the viewer limit and the live sessions (to close on shutdown).
// No Beast here: serve_command.cpp and tests may include it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "net/auth_throttle.hpp"
#include "net/client_address.hpp"
#include "net/client_rates.hpp"
#include "net/origin_policy.hpp"
#include "net/process_cpu.hpp"
#include "net/saved_shaders.hpp"
#include "net/shader_jobs.hpp"
#include "params/param_table.hpp"
#include "shader/probe_child.hpp"
#include "shader/shader_check.hpp"
#include "stream/class_renders.hpp"
#include "stream/metrics.hpp"
#include "stream/render_service.hpp"
#include "stream/room_registry.hpp"
#include "stream/room_store.hpp"
#include "stream/spotlights.hpp"
#include "stream/token.hpp"
#include "ws/ping_tracker.hpp"

namespace litstream::net {

struct ServeConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  int io_threads = 2;
  int encoder_threads = 2;
  int render_threads = 0;  // 0: the render service picks
  std::filesystem::path web_root;
  std::filesystem::path shader_dir;
  std::filesystem::path texture_dir;
  std::size_t max_rooms = 16;
  std::size_t max_viewers = 200;                 // WebSocket + MJPEG viewers, all rooms together
  int max_fps = params::TableOptions{}.max_fps;  // top of the stream.fps range (bench raises it)
  std::size_t max_viewers_per_room = 0;          // 0: only the total applies
  double frame_budget = 0.0;                     // rendered fps, all rooms together; 0: none
  stream::RenderChoice default_render = stream::RenderChoice::Server;  // --default-render
  std::optional<stream::TokenHash> admin_token;  // set: admin mode (hash only, never the token)
  std::filesystem::path state_dir;               // empty: no persistence
  int http_idle_timeout_s = 30;
  std::size_t body_limit = 64 * 1024;
  std::size_t header_limit = 8 * 1024;
  std::size_t ws_message_limit = 64 * 1024;
  OriginPolicy origins;  // pages of other origins allowed to change state (--allow-origin)
  double patch_rate =
      100;  // per connection: WebSocket messages, or REST changes, a second (0: none)
  // Peers that may name the client (--trusted-proxy): the auth throttle, --patch-rate and the
  // log then count that client, not the proxy.
  TrustedProxies trusted_proxies;
  // between pings to a WebSocket viewer; 3 missed pongs in a row close it (ws/ping_tracker.hpp)
  std::chrono::milliseconds ping_interval = ws::PingTracker::kInterval;
  // A room's new shader (shader/probe_child.hpp): refused when it draws more than this many
  // times slower than the lecture's (0: no cost check), or when its probe takes longer.
  double shader_cost_factor = shader::kCostFactor;
  std::chrono::milliseconds shader_probe_timeout{5000};
};

// A session that can be told to end (server shutdown).
class Closable {
 public:
  virtual ~Closable() = default;
  virtual void shutdown() = 0;  // thread safe; posts to the session's strand
};

class SessionSet {
 public:
  void add(const std::shared_ptr<Closable>& s);
  void remove(const Closable* s);  // from s's destructor
  void shutdown_all();
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<Closable>> sessions_;
};

// What the sessions and handlers of one server may do with what they share: read the
// configuration and the parameter table, count, find and change rooms, admit viewers, check
// tokens, set spotlights, ask for pictures, and register to be closed at shutdown. Thread safe.
// The parts themselves are private; serve() (server.cpp), the owner, also starts and stops them.
class ServerState {
 public:
  explicit ServerState(ServeConfig cfg);
  ~ServerState();  // flushes the room store
  ServerState(const ServerState&) = delete;
  ServerState& operator=(const ServerState&) = delete;

  // Fixed for the server's life.
  const ServeConfig& config() const { return config_; }
  const params::ParamTable& table() const { return table_; }
  const std::string& schema_text() const { return schema_text_; }  // GET /api/schema's body
  bool admin_mode() const { return config_.admin_token.has_value(); }
  double uptime_s() const;
  // Shutdown has begun: new requests and viewers are refused.
  bool stopping() const { return stopping_.load(); }

  // The server's counters (GET /metrics); sessions and handlers add to them.
  stream::Metrics& metrics() { return metrics_; }

  // Rooms (see RoomRegistry for the statuses).
  std::shared_ptr<stream::Room> find_room(std::string_view name) const;
  // The room; created when it does not exist yet, rooms are made on first use and there is space.
  stream::RoomRegistry::Lookup find_or_create_room(std::string_view name);
  stream::RoomRegistry::Lookup create_room(std::string_view name,
                                           std::optional<stream::TokenHash> token);
  // Several new rooms, all or none (a class).
  stream::RoomRegistry::Status create_rooms(const std::vector<stream::RoomRegistry::NewRoom>& rooms,
                                            std::string* conflict = nullptr);
  // Deletes a room (its viewers are told) and ends the spotlights on it.
  stream::RoomRegistry::Status delete_room(std::string_view name);
  void list_rooms(std::vector<std::shared_ptr<stream::Room>>& out) const;  // in name order
  std::size_t max_rooms() const;
  double frame_budget() const;  // rendered fps, all rooms together; 0: none

  enum class Admit { Ok, ServerFull, RoomFull };
  // A viewer slot in `room` and in the server; every Ok is undone by one remove_viewer(room).
  Admit try_add_viewer(stream::Room& room);
  void remove_viewer(stream::Room& room);

  // The answer to "may this caller do it?". Every check of a token goes through the auth
  // throttle of the caller's address (`client`): a wrong token counts as a failure, and a
  // caller slowed down gets Throttled without its token being looked at.
  enum class Access { Ok, NoToken, WrongToken, Throttled, Locked };
  struct AccessCheck {
    Access access = Access::Ok;
    bool admin = false;                        // the token was the admin's
    std::chrono::milliseconds retry_after{0};  // Throttled: when to try again
  };
  // May this token (nullopt: none given) change `room`'s parameters? Open, unlocked rooms:
  // anyone; protected rooms: its token or the admin's; locked rooms: the admin only.
  AccessCheck write_access(const stream::Room& room, const std::optional<std::string>& token,
                           std::string_view client);
  // Is `token` the room's or the admin's (a WebSocket auth message)? The lock is not asked.
  AccessCheck token_access(const stream::Room& room, std::string_view token,
                           std::string_view client);
  // Is `token` (nullopt: none given) the admin's? NoToken outside admin mode too.
  AccessCheck admin_access(const std::optional<std::string>& token, std::string_view client);

  // --patch-rate for a REST change of a client that a trusted proxy named, counted per client
  // whatever connection it came on (the connection's own limit serves every other request):
  // zero when it may go ahead, else how long until one may.
  std::chrono::milliseconds take_proxied_change(std::string_view client,
                                                std::chrono::steady_clock::time_point now);

  // Sets or ends a spotlight (class "" : the whole server) and tells every room it changes.
  void spotlight(std::string_view klass, std::optional<std::string_view> room);
  std::optional<std::string> spotlight_of(std::string_view klass) const;
  // The render setting of class `klass` ("" : the whole server), saved; every room it changes
  // tells its viewers. render_of: what the class's rooms follow (see ClassRenders).
  void set_render(std::string_view klass, stream::RenderChoice choice);
  stream::RenderChoice render_of(std::string_view klass) const;
  // The cores this process kept busy lately (GET /api/class/load).
  ProcessCpu::Sample cpu_busy() { return cpu_.sample(); }

  // The renderer, as GET /api/health and /api/renderer report it.
  stream::RendererInfo renderer_info() const;
  stream::RendererHealth renderer_health() const;
  // One frame of `room` at animation time `t` (now when nullopt); false when too many are
  // queued (`done` is then never called). See RenderService::snapshot.
  bool snapshot(std::shared_ptr<stream::Room> room, std::optional<double> t,
                stream::SnapshotDone done,
                stream::ImageEncoding encoding = stream::ImageEncoding::Jpeg);

  // Rooms' own shaders (net/shader_api.cpp): the checker (null when the lecture's shaders
  // could not be read at start), its worker thread (false: too many checks queued), and a
  // program variant built on the first render thread (see RenderService::try_shader).
  const shader::ShaderChecker* shader_checker() const { return checker_.get(); }
  // The probe child (this binary, the lecture's shaders, the deadline), one warm ahead.
  shader::Prober& prober() const { return *prober_; }
  bool post_shader_check(std::function<void()> job) { return shader_jobs_.post(std::move(job)); }
  bool try_shader(std::shared_ptr<stream::Room> room,
                  std::shared_ptr<const shader::SceneShader> shader, std::size_t variant,
                  std::function<void(std::exception_ptr)> built) {
    return render_.try_shader(std::move(room), std::move(shader), variant, std::move(built));
  }

  // The stuck-frame monitor (serve() calls it every second): every room whose frame with its
  // own shader has been in the renderer longer than `limit` goes back to the lecture's shader
  // and the rooms are saved now (--state-dir), so that a restart does not bring the shader
  // back. What hung, when anything did: the caller then exits, as no thread inside a driver
  // can be stopped or joined.
  std::optional<std::string> fall_back_hung(std::chrono::milliseconds limit);

  // Sessions to be closed at shutdown: every add is undone by a remove in the destructor.
  void add_session(const std::shared_ptr<Closable>& session) { sessions_.add(session); }
  void remove_session(const Closable* session) { sessions_.remove(session); }

 private:
  // The owner: starts and stops rendering, begins the shutdown and waits for the sessions.
  friend int serve(const ServeConfig& config);
  void start_rendering(stream::GiveUp give_up);
  void stop_rendering();
  bool begin_stopping();  // true for the first call only
  void close_sessions() { sessions_.shutdown_all(); }
  std::size_t open_sessions() const { return sessions_.size(); }

  bool is_admin(std::string_view token) const;
  // Throttled when `client` must still wait (its token is then not looked at); else the try
  // is under way and its outcome goes to throttled().
  std::optional<AccessCheck> too_soon(std::string_view client);
  // The throttle's part of a token check: Throttled, or the verdict (`ok`) counted.
  AccessCheck throttled(std::string_view client, bool ok, bool admin);
  void apply_spotlights();  // every room's spotlight from `spotlights_`
  void apply_renders();     // every room's render setting from `renders_`
  void restore_saved();     // the rooms, spotlights and render settings of --state-dir

  const ServeConfig config_;
  const params::ParamTable table_;
  const std::string schema_text_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  stream::Metrics metrics_;
  stream::RenderService render_;
  stream::RoomStore store_;        // before rooms_: the registry's change callback schedules saves
  stream::Spotlights spotlights_;  // before rooms_: a new room asks for its spotlight
  stream::ClassRenders renders_;   // before rooms_: a new room asks for its render setting
  ProcessCpu cpu_;
  AuthThrottle auth_throttle_;
  ClientRates proxied_rates_;
  stream::RoomRegistry rooms_;
  std::unique_ptr<const shader::ShaderChecker> checker_;
  std::unique_ptr<shader::Prober> prober_;
  ShaderJobs shader_jobs_;  // after rooms_ and render_: its jobs use them, and it ends first
  std::vector<SavedShader> saved_shaders_;  // restored, checked again once rendering starts
  SessionSet sessions_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::size_t> viewers_{0};
};

}  // namespace litstream::net
