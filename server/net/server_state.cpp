#include "net/server_state.hpp"

#include <algorithm>

#include "log.hpp"
#include "params/param_json.hpp"
#include "params/param_schema.hpp"

namespace litstream::net {

void SessionSet::add(const std::shared_ptr<Closable>& s) {
  std::lock_guard lock(mutex_);
  std::erase_if(sessions_, [](const auto& w) { return w.expired(); });
  sessions_.push_back(s);
}

// Called from a session's destructor: its own entry has expired already. No weak_ptr is
// locked while mutex_ is held, here or in add(): a strong reference made under the lock could
// be the last one when it goes, and the destructor it runs would take mutex_ again (seen: the
// server hung when hundreds of viewers left at once).
void SessionSet::remove(const Closable*) {
  std::lock_guard lock(mutex_);
  std::erase_if(sessions_, [](const auto& w) { return w.expired(); });
}

void SessionSet::shutdown_all() {
  std::vector<std::weak_ptr<Closable>> copy;
  {
    std::lock_guard lock(mutex_);
    copy = sessions_;
  }
  for (const auto& w : copy)  // locked outside mutex_ (see remove())
    if (const auto s = w.lock()) s->shutdown();
}

std::size_t SessionSet::size() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::count_if(sessions_.begin(), sessions_.end(),
                                                [](const auto& w) { return !w.expired(); }));
}

namespace {

params::TableOptions table_options(const ServeConfig& cfg) {
  params::TableOptions o;
  o.textures = stream::RenderService::texture_names(cfg.texture_dir);
  o.max_fps = cfg.max_fps;
  return o;
}

stream::RenderServiceOptions render_options(const ServeConfig& cfg,
                                            const params::ParamTable& table) {
  stream::RenderServiceOptions o;
  o.shader_dir = cfg.shader_dir;
  o.texture_dir = cfg.texture_dir;
  o.textures = table.find("texture")->choices;  // the schema's list, read once
  o.encoder_threads = cfg.encoder_threads;
  o.render_threads = cfg.render_threads;
  return o;
}

stream::RegistryOptions registry_options(const ServeConfig& cfg, stream::RoomStore& store,
                                         const stream::Spotlights& spotlights,
                                         const stream::ClassRenders& renders) {
  stream::RegistryOptions o;
  o.auto_create = !cfg.admin_token;
  o.frame_budget = cfg.frame_budget;
  o.on_change = [&store] { store.schedule(); };
  o.spotlight_for = [&spotlights](std::string_view room) { return spotlights.for_room(room); };
  o.render_for = [&renders](std::string_view room) { return renders.for_room(room); };
  return o;
}

}  // namespace

ServerState::ServerState(ServeConfig cfg)
    : config_(std::move(cfg)), table_(table_options(config_)),
      schema_text_(params::json_schema(table_).dump()),
      render_(render_options(config_, table_), metrics_), store_(config_.state_dir),
      renders_(config_.default_render), proxied_rates_(config_.patch_rate),
      rooms_(
          table_, metrics_, config_.max_rooms, [this] { render_.wake(); },
          registry_options(config_, store_, spotlights_, renders_)) {
  try {
    checker_ = std::make_unique<const shader::ShaderChecker>(
        shader::LectureShaders::from_dir(config_.shader_dir));
  } catch (const std::exception& e) {
    log::warn("shader", std::string("rooms cannot have their own shaders: ") + e.what());
  }
  // The probe child is this very binary (`litstream shader-probe`), found now, not at exec.
  shader::ProbeOptions probe;
  std::error_code ec;
  probe.program = std::filesystem::read_symlink("/proc/self/exe", ec);
  probe.shader_dir = std::filesystem::absolute(config_.shader_dir, ec);
  probe.deadline = config_.shader_probe_timeout;
  prober_ = std::make_unique<shader::Prober>(std::move(probe));
  restore_saved();
  store_.start([this] {
    std::vector<std::shared_ptr<stream::Room>> list;
    rooms_.list(list);
    stream::StoredState out;
    out.rooms.reserve(list.size());
    for (const auto& r : list) {
      const auto st = r->state();
      const auto sh = r->shader();
      out.rooms.push_back({r->name(), st->json, st->version, r->token_hash(), r->locked(),
                           sh->version, sh->sources.lighting, sh->sources.deform});
    }
    out.spotlights = spotlights_.all();
    out.renders = renders_.all();
    return out;
  });
}

ServerState::~ServerState() { store_.stop(); }

std::optional<std::string> ServerState::fall_back_hung(std::chrono::milliseconds limit) {
  std::vector<std::shared_ptr<stream::Room>> list;
  rooms_.list(list);
  const auto now = std::chrono::steady_clock::now();
  std::optional<std::string> hung;
  for (const auto& room : list) {
    const auto since = room->own_frame_since();
    if (!since || now - *since < limit) continue;
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(now - *since).count();
    const std::string why = "a frame with the room's shader has been in the GL driver for " +
                            std::to_string(seconds) +
                            " s: the room draws with the lecture's shader again";
    room->fall_back(why);
    hung = (hung ? *hung + "; " : std::string()) + "room \"" + room->name() + "\": " + why;
  }
  if (hung) store_.stop();  // written now: the process ends next
  return hung;
}

void ServerState::restore_saved() {
  const stream::StoredState saved_state = store_.load();
  for (const auto& saved : saved_state.rooms) {
    params::Params p;
    try {
      p = params::from_json(table_, params::parse_json_text(saved.params_json), params::Params{});
    } catch (const std::exception& e) {
      log::warn("store", "room '" + saved.name + "': saved parameters no longer valid (" +
                             e.what() + "); it starts with the defaults");
    }
    if (!stream::valid_room_name(saved.name)) {
      log::warn("store", "skipped a saved room with an invalid name");
      continue;
    }
    stream::RoomInit init;
    init.version = saved.version;
    init.token = saved.token;
    init.locked = saved.locked;
    init.shader.version = saved.shader_version;  // its own files come back once checked
    rooms_.restore(saved.name, p, std::move(init));
    if (saved.lighting || saved.deform)
      saved_shaders_.push_back({saved.name, {saved.lighting, saved.deform}});
  }
  spotlights_.restore(saved_state.spotlights);
  for (const auto& [klass, room] : spotlights_.all())  // a spotlight on a room that is gone ends
    if (!rooms_.find(room)) spotlights_.clear(klass);
  apply_spotlights();
  renders_.restore(saved_state.renders);
  apply_renders();
}

ServerState::Admit ServerState::try_add_viewer(stream::Room& room) {
  if (!room.try_take_slot(config_.max_viewers_per_room)) {
    metrics_.refuse(stream::Refusal::MaxViewersPerRoom);
    return Admit::RoomFull;
  }
  std::size_t n = viewers_.load();
  do {
    if (n >= config_.max_viewers) {
      room.release_slot();
      metrics_.refuse(stream::Refusal::MaxViewers);
      return Admit::ServerFull;
    }
  } while (!viewers_.compare_exchange_weak(n, n + 1));
  return Admit::Ok;
}

void ServerState::remove_viewer(stream::Room& room) {
  room.release_slot();
  viewers_.fetch_sub(1);
}

bool ServerState::is_admin(std::string_view token) const {
  return config_.admin_token && stream::token_matches(*config_.admin_token, token);
}

ServerState::AccessCheck ServerState::throttled(std::string_view client, bool ok, bool admin) {
  if (ok) {
    auth_throttle_.succeeded(client);
    return {Access::Ok, admin};
  }
  if (auth_throttle_.failed(client))  // once per burst, never with the token
    log::warn("auth", "client " + std::string(client) + ": " +
                          std::to_string(AuthThrottle::kFreeFailures + 1) +
                          " wrong tokens in a row; its further attempts are slowed down");
  return {Access::WrongToken};
}

std::optional<ServerState::AccessCheck> ServerState::too_soon(std::string_view client) {
  const auto wait = auth_throttle_.wait(client);
  if (wait.count() == 0) return std::nullopt;
  metrics_.refuse(stream::Refusal::AuthSlowdown);
  return AccessCheck{Access::Throttled, false, wait};
}

ServerState::AccessCheck ServerState::token_access(const stream::Room& room, std::string_view token,
                                                   std::string_view client) {
  if (auto refused = too_soon(client)) return *refused;
  // Both checks always run: the answer takes as long for the admin as for the room's owner.
  const bool admin = is_admin(token);
  const bool owner = room.token_matches(token);
  return throttled(client, admin || owner, admin);
}

ServerState::AccessCheck ServerState::write_access(const stream::Room& room,
                                                   const std::optional<std::string>& token,
                                                   std::string_view client) {
  const bool locked = room.locked();
  if (!room.is_protected() && !locked) return {};
  if (!token) return {locked ? Access::Locked : Access::NoToken};
  AccessCheck check = token_access(room, *token, client);
  if (check.access == Access::Ok && locked && !check.admin) check.access = Access::Locked;
  return check;
}

ServerState::AccessCheck ServerState::admin_access(const std::optional<std::string>& token,
                                                   std::string_view client) {
  if (!token) return {Access::NoToken};
  if (auto refused = too_soon(client)) return *refused;
  const bool admin = is_admin(*token);
  return throttled(client, admin, admin);
}

std::chrono::milliseconds ServerState::take_proxied_change(
    std::string_view client, std::chrono::steady_clock::time_point now) {
  return proxied_rates_.take(client, now);
}

void ServerState::apply_spotlights() {
  std::vector<std::shared_ptr<stream::Room>> list;
  rooms_.list(list);
  for (const auto& r : list) r->set_spotlight(spotlights_.for_room(r->name()));
}

void ServerState::spotlight(std::string_view klass, std::optional<std::string_view> room) {
  if (room) spotlights_.set(klass, *room);
  else spotlights_.clear(klass);
  apply_spotlights();
  store_.schedule();
}

void ServerState::apply_renders() {
  std::vector<std::shared_ptr<stream::Room>> list;
  rooms_.list(list);
  for (const auto& r : list) r->set_render(renders_.for_room(r->name()));
}

void ServerState::set_render(std::string_view klass, stream::RenderChoice choice) {
  renders_.set(klass, choice);
  apply_renders();
  store_.schedule();
}

stream::RenderChoice ServerState::render_of(std::string_view klass) const {
  return renders_.for_class(klass);
}

double ServerState::uptime_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

std::shared_ptr<stream::Room> ServerState::find_room(std::string_view name) const {
  return rooms_.find(name);
}

stream::RoomRegistry::Lookup ServerState::find_or_create_room(std::string_view name) {
  return rooms_.get_or_create(name);
}

stream::RoomRegistry::Lookup ServerState::create_room(std::string_view name,
                                                      std::optional<stream::TokenHash> token) {
  return rooms_.create(name, std::move(token));
}

stream::RoomRegistry::Status ServerState::create_rooms(
    const std::vector<stream::RoomRegistry::NewRoom>& rooms, std::string* conflict) {
  return rooms_.create_all(rooms, conflict);
}

stream::RoomRegistry::Status ServerState::delete_room(std::string_view name) {
  const auto status = rooms_.remove(name);
  if (status == stream::RoomRegistry::Status::Ok && spotlights_.clear_room(name)) {
    apply_spotlights();
    store_.schedule();
  }
  return status;
}

void ServerState::list_rooms(std::vector<std::shared_ptr<stream::Room>>& out) const {
  rooms_.list(out);
}

std::size_t ServerState::max_rooms() const { return rooms_.max_rooms(); }
double ServerState::frame_budget() const { return rooms_.frame_budget(); }

std::optional<std::string> ServerState::spotlight_of(std::string_view klass) const {
  return spotlights_.of_class(klass);
}

stream::RendererInfo ServerState::renderer_info() const { return render_.info(); }
stream::RendererHealth ServerState::renderer_health() const { return render_.health(); }

bool ServerState::snapshot(std::shared_ptr<stream::Room> room, std::optional<double> t,
                           stream::SnapshotDone done, stream::ImageEncoding encoding) {
  return render_.snapshot(std::move(room), t, std::move(done), encoding);
}

void ServerState::start_rendering(stream::GiveUp give_up) {
  render_.start(rooms_, std::move(give_up));
  recheck_saved_shaders(*this, std::move(saved_shaders_));
}

void ServerState::stop_rendering() { render_.stop(); }

bool ServerState::begin_stopping() { return !stopping_.exchange(true); }

}  // namespace litstream::net
