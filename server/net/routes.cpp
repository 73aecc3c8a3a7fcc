#include "net/routes.hpp"

#include "stream/room_registry.hpp"

namespace litstream::net {

namespace {

Resource room_resource(std::string_view rest) {
  if (rest == "params") return Resource::Params;
  if (rest == "frame.jpg") return Resource::Frame;
  if (rest == "frame.png") return Resource::FramePng;
  if (rest == "scene.glb") return Resource::SceneGlb;
  if (rest == "stream.mjpg") return Resource::Mjpeg;
  if (rest == "ws") return Resource::WebSocket;
  if (rest == "schema") return Resource::Schema;
  if (rest == "lock") return Resource::RoomLock;
  if (rest == "viewers") return Resource::RoomViewers;
  if (rest == "shader") return Resource::RoomShader;
  if (rest == "page.html") return Resource::SavedPage;
  return Resource::NotFound;
}

}  // namespace

Route route(std::string_view target) {
  Route r;
  const auto q = target.find('?');
  r.path = std::string(target.substr(0, q));
  if (q != std::string_view::npos) r.query = std::string(target.substr(q + 1));
  const std::string_view p = r.path;

  if (p == "/healthz") r.resource = Resource::Healthz;
  else if (p == "/metrics") r.resource = Resource::Metrics;
  else if (p == "/api/schema") r.resource = Resource::Schema;
  else if (p == "/api/params") r.resource = Resource::Params;
  else if (p == "/api/shader") r.resource = Resource::RoomShader;
  else if (p == "/api/page.html") r.resource = Resource::SavedPage;
  else if (p == "/api/frame.jpg") r.resource = Resource::Frame;
  else if (p == "/api/frame.png") r.resource = Resource::FramePng;
  else if (p == "/api/scene.glb") r.resource = Resource::SceneGlb;
  else if (p == "/stream.mjpg") r.resource = Resource::Mjpeg;
  else if (p == "/ws") r.resource = Resource::WebSocket;
  else if (p == "/api/rooms" || p == "/api/rooms/") r.resource = Resource::RoomList;
  else if (p.starts_with("/api/rooms/")) {
    const std::string_view rest = p.substr(11);
    const auto slash = rest.find('/');
    const std::string_view name = rest.substr(0, slash);
    const Resource res = slash == std::string_view::npos ? Resource::RoomItem
                                                         : room_resource(rest.substr(slash + 1));
    if (res == Resource::NotFound) {
      r.resource = Resource::NotFound;
    } else if (!stream::valid_room_name(name)) {
      r.resource = Resource::BadRoom;
      r.room = std::string(name);
    } else {
      r.resource = res;
      r.room = std::string(name);
    }
  } else if (p == "/api/class/ws") {
    r.resource = Resource::ClassStream;
  } else if (p == "/api/class/shader") {
    r.resource = Resource::ClassShader;
  } else if (p == "/api/class/render" || p == "/api/class/load") {
    r.resource = Resource::Class;
  } else if (p == "/api/class/patch" || p == "/api/class/spotlight" || p == "/api/class/rooms" ||
             p == "/api/class/lock") {
    r.resource = Resource::Class;
  } else if (p.starts_with("/shaders/")) {
    r.resource = Resource::Shader;
  } else if (p.starts_with("/textures/")) {
    r.resource = Resource::Texture;
  } else if (p == "/api" || p.starts_with("/api/")) {
    r.resource = Resource::NotFound;
  } else {
    r.resource = Resource::Static;
  }
  return r;
}

std::optional<std::string> query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view part = query.substr(0, amp);
    const auto eq = part.find('=');
    if (part.substr(0, eq) == key)
      return std::string(eq == std::string_view::npos ? std::string_view{} : part.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

bool percent_decode(std::string_view in, std::string& out) {
  out.clear();
  out.reserve(in.size());
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      const int hi = hex(in[i + 1]);
      const int lo = hex(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return false;
    out.push_back(c);
  }
  return true;
}

}  // namespace litstream::net
