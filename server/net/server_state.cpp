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
  return o;
}

stream::RegistryOptions registry_options(const ServeConfig& cfg, stream::RoomStore& store) {
  stream::RegistryOptions o;
  o.auto_create = !cfg.admin_token;
  o.frame_budget = cfg.frame_budget;
  o.on_change = [&store] { store.schedule(); };
  return o;
}

}  // namespace

ServerState::ServerState(ServeConfig cfg)
    : config(std::move(cfg)), table(table_options(config)),
      schema_text(params::json_schema(table).dump()),
      render(render_options(config, table), metrics), store(config.state_dir),
      rooms(
          table, metrics, config.max_rooms, [this] { render.wake(); },
          registry_options(config, store)) {
  for (const auto& saved : store.load()) {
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
    rooms.restore(saved.name, p, saved.version, saved.token);
  }
  store.start([this] {
    std::vector<std::shared_ptr<stream::Room>> list;
    rooms.list(list);
    std::vector<stream::StoredRoom> out;
    out.reserve(list.size());
    for (const auto& r : list) {
      const auto st = r->state();
      out.push_back({r->name(), st->json, st->version, r->token_hash()});
    }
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

ServerState::Access ServerState::write_access(const stream::Room& room,
                                              const std::optional<std::string>& token) const {
  if (!room.is_protected()) return Access::Ok;
  if (!token) return Access::NoToken;
  // Both checks always run: the answer takes as long for the admin as for the room's owner.
  const bool admin = is_admin(*token);
  const bool owner = room.token_matches(*token);
  return admin || owner ? Access::Ok : Access::WrongToken;
}

}  // namespace litstream::net
