#include "stream/room_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "log.hpp"

namespace litstream::stream {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr auto kDebounce = std::chrono::milliseconds(200);
constexpr int kFormat = 1;

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// The object `key` of the state file (class name → string; none when absent), or
// std::runtime_error saying what is wrong; `what` names its values.
std::map<std::string, std::string> class_strings(const json& doc, const std::string& key,
                                                 const std::string& what) {
  std::map<std::string, std::string> out;
  if (!doc.contains(key)) return out;
  const auto& map = doc[key];
  if (!map.is_object()) throw std::runtime_error("\"" + key + "\" is not an object");
  for (const auto& [klass, value] : map.items()) {
    if (!value.is_string())
      throw std::runtime_error("\"" + key + "\" of '" + klass + "' is not " + what);
    out[klass] = value.get<std::string>();
  }
  return out;
}

// Throws std::runtime_error with the reason when the document is not a valid state file.
StoredState parse(const std::string& text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("not JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("rooms") || !doc["rooms"].is_array())
    throw std::runtime_error("no \"rooms\" array");
  if (doc.value("format", 0) != kFormat)
    throw std::runtime_error("unknown format " + doc.value("format", json()).dump());
  StoredState out;
  for (const auto& r : doc["rooms"]) {
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string() || !r.contains("params") ||
        !r["params"].is_object() || !r.contains("version") || !r["version"].is_number_unsigned())
      throw std::runtime_error("a room entry lacks name, params or version: " +
                               r.dump().substr(0, 120));
    StoredRoom s;
    s.name = r["name"].get<std::string>();
    s.params_json = r["params"].dump();
    s.version = r["version"].get<std::uint64_t>();
    if (r.contains("token")) {
      const auto& t = r["token"];
      TokenHash h;
      if (!t.is_object() || !t.contains("salt") || !t["salt"].is_string() ||
          !t.contains("sha256") || !t["sha256"].is_string() ||
          !from_hex(t["salt"].get<std::string>(), h.salt) ||
          !from_hex(t["sha256"].get<std::string>(), h.hash))
        throw std::runtime_error("room '" + s.name + "' has a malformed token hash");
      s.token = h;
    }
    if (r.contains("locked")) {
      if (!r["locked"].is_boolean())
        throw std::runtime_error("room '" + s.name + "' has a \"locked\" that is not true/false");
      s.locked = r["locked"].get<bool>();
    }
    if (r.contains("shader")) {  // absent in files from before the shader lab
      const auto& sh = r["shader"];
      const auto text = [&](const char* key) -> std::optional<std::string> {
        if (!sh.contains(key)) return std::nullopt;
        if (!sh[key].is_string())
          throw std::runtime_error("room '" + s.name + "' has a shader \"" + key +
                                   "\" that is not a string");
        return sh[key].get<std::string>();
      };
      if (!sh.is_object() || !sh.contains("version") || !sh["version"].is_number_unsigned())
        throw std::runtime_error("room '" + s.name + "' has a malformed \"shader\"");
      s.shader_version = sh["version"].get<std::uint64_t>();
      s.lighting = text("lighting");
      s.deform = text("deform");
    }
    out.rooms.push_back(std::move(s));
  }
  // Both absent in older files: from before the teacher's page, and the class render switch.
  out.spotlights = class_strings(doc, "spotlights", "a room name");
  out.renders = class_strings(doc, "renders", "a render setting");
  return out;
}

bool write_all(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

RoomStore::RoomStore(fs::path dir)
    : dir_(std::move(dir)), file_(dir_.empty() ? fs::path() : dir_ / "rooms.json") {}

RoomStore::~RoomStore() { stop(); }

StoredState RoomStore::load() {
  if (!enabled()) return {};
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    log::error("store", "cannot create the state folder " + dir_.string() + ": " + ec.message());
  if (!fs::exists(file_, ec)) {
    log::info("store", "no saved rooms in " + file_.string() + " yet");
    return {};
  }
  std::ifstream in(file_, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  try {
    if (!in) throw std::runtime_error("cannot read the file");
    auto state = parse(text.str());
    log::info("store",
              "loaded " + std::to_string(state.rooms.size()) + " rooms from " + file_.string());
    return state;
  } catch (const std::exception& e) {
    const fs::path aside = file_.string() + ".corrupt-" + utc_stamp();
    fs::rename(file_, aside, ec);
    log::error("store", "the state file " + file_.string() + " is corrupt (" + e.what() +
                            "); moved it to " + (ec ? "nowhere: " + ec.message() : aside.string()) +
                            " and starting without saved rooms");
    return {};
  }
}

void RoomStore::start(Snapshot snapshot) {
  if (!enabled()) return;
  snapshot_ = std::move(snapshot);
  thread_ = std::thread([this] { run(); });
}

void RoomStore::schedule() {
  if (!enabled()) return;
  {
    std::lock_guard lock(mutex_);
    dirty_ = true;
  }
  cv_.notify_all();
}

void RoomStore::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RoomStore::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return dirty_ || stopping_; });
    if (!dirty_) return;  // stopping with nothing unsaved
    if (!stopping_) cv_.wait_for(lock, kDebounce, [this] { return stopping_; });  // gather changes
    dirty_ = false;
    const bool last = stopping_;
    lock.unlock();
    write(snapshot_());
    lock.lock();
    if (last && !dirty_) return;
  }
}

bool RoomStore::write(const StoredState& state) {
  json list = json::array();
  for (const auto& r : state.rooms) {
    json entry{{"name", r.name}, {"params", json::parse(r.params_json)}, {"version", r.version}};
    if (r.token)
      entry["token"] = {{"salt", to_hex(r.token->salt.data(), r.token->salt.size())},
                        {"sha256", to_hex(r.token->hash.data(), r.token->hash.size())}};
    if (r.locked) entry["locked"] = true;
    if (r.shader_version > 1 || r.lighting || r.deform) {
      json shader{{"version", r.shader_version}};
      if (r.lighting) shader["lighting"] = *r.lighting;
      if (r.deform) shader["deform"] = *r.deform;
      entry["shader"] = std::move(shader);
    }
    list.push_back(std::move(entry));
  }
  json doc{{"format", kFormat}, {"rooms", list}};
  if (!state.spotlights.empty()) doc["spotlights"] = state.spotlights;
  if (!state.renders.empty()) doc["renders"] = state.renders;
  const std::string text = doc.dump(1) + "\n";
  const fs::path tmp = file_.string() + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    log::error("store", "cannot write " + tmp.string() + ": " + std::strerror(errno));
    return false;
  }
  const bool ok = write_all(fd, text) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || std::rename(tmp.c_str(), file_.c_str()) != 0) {
    log::error("store", "cannot save " + file_.string() + ": " + std::strerror(ok ? errno : err));
    ::unlink(tmp.c_str());
    return false;
  }
  if (const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  log::debug("store", "saved " + std::to_string(state.rooms.size()) + " rooms");
  return true;
}

}  // namespace litstream::stream
