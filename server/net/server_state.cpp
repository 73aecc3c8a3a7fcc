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
                                         const stream::Spotlights& spotlights) {
  stream::RegistryOptions o;
  o.auto_create = !cfg.admin_token;
  o.frame_budget = cfg.frame_budget;
  o.on_change = [&store] { store.schedule(); };
  o.spotlight_for = [&spotlights](std::string_view room) { return spotlights.for_room(room); };
  return o;
}

}  // namespace

ServerState::ServerState(ServeConfig cfg)
    : config(std::move(cfg)), table(table_options(config)),
      schema_text(params::json_schema(table).dump()),
      render(render_options(config, table), metrics), store(config.state_dir),
      rooms(
          table, metrics, config.max_rooms, [this] { render.wake(); },
          registry_options(config, store, spotlights)) {
  const stream::StoredState saved_state = store.load();
  for (const auto& saved : saved_state.rooms) {
    params::Params p;
    try {
      p = params::from_json(table, params::parse_json_text(saved.params_json), params::Params{});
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
    rooms.restore(saved.name, p, std::move(init));
  }
  spotlights.restore(saved_state.spotlights);
  for (const auto& [klass, room] : spotlights.all())  // a spotlight on a room that is gone ends
    if (!rooms.find(room)) spotlights.clear(klass);
  apply_spotlights();
  store.start([this] {
    std::vector<std::shared_ptr<stream::Room>> list;
    rooms.list(list);
    stream::StoredState out;
    out.rooms.reserve(list.size());
    for (const auto& r : list) {
      const auto st = r->state();
      out.rooms.push_back({r->name(), st->json, st->version, r->token_hash(), r->locked()});
    }
    out.spotlights = spotlights.all();
    return out;
  });
}

ServerState::~ServerState() { store.stop(); }

ServerState::Admit ServerState::try_add_viewer(stream::Room& room) {
  if (!room.try_take_slot(config.max_viewers_per_room)) {
    metrics.refuse(stream::Refusal::MaxViewersPerRoom);
    return Admit::RoomFull;
  }
  std::size_t n = viewers_.load();
  do {
    if (n >= config.max_viewers) {
      room.release_slot();
      metrics.refuse(stream::Refusal::MaxViewers);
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
  return config.admin_token && stream::token_matches(*config.admin_token, token);
}

ServerState::AccessCheck ServerState::throttled(std::string_view client, bool ok, bool admin) {
  if (ok) {
    auth_throttle.succeeded(client);
    return {Access::Ok, admin};
  }
  if (auth_throttle.failed(client))  // once per burst, never with the token
    log::warn("auth", "client " + std::string(client) + ": " +
                          std::to_string(AuthThrottle::kFreeFailures + 1) +
                          " wrong tokens in a row; its further attempts are slowed down");
  return {Access::WrongToken};
}

std::optional<ServerState::AccessCheck> ServerState::too_soon(std::string_view client) {
  const auto wait = auth_throttle.wait(client);
  if (wait.count() == 0) return std::nullopt;
  metrics.refuse(stream::Refusal::AuthSlowdown);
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

void ServerState::apply_spotlights() {
  std::vector<std::shared_ptr<stream::Room>> list;
  rooms.list(list);
  for (const auto& r : list) r->set_spotlight(spotlights.for_room(r->name()));
}

void ServerState::spotlight(std::string_view klass, std::optional<std::string_view> room) {
  if (room) spotlights.set(klass, *room);
  else spotlights.clear(klass);
  apply_spotlights();
  store.schedule();
}

void ServerState::room_deleted(std::string_view room) {
  if (!spotlights.clear_room(room)) return;
  apply_spotlights();
  store.schedule();
}

}  // namespace litstream::net
