// The saved page (GET /api/rooms/{room}/page.html): one self-contained HTML file that draws and
// animates a room's scene in WebGL 2 from file://, with no network and no server. Built at
// request time from the page's own render modules in the web root (js/saved-page/main.js and
// every module it imports), the shader files, and the room's parameters, shader, scene.glb and
// texture, all inlined. No Beast: the handler is in saved_page_api.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace litstream::net {

// What the page shows: one room at one moment.
struct SavedRoom {
  std::string room;
  std::string saved_utc;              // "2026-12-20 08:30 UTC"
  double time = 0.0;                  // the room's animation time when saved
  std::optional<double> frozen_time;  // ?t=: the page stays still at this time
  nlohmann::json params;              // the room's parameter document
  std::uint64_t params_version = 0;
  nlohmann::json schema;  // GET /api/schema (the uniforms each parameter feeds)
  nlohmann::json shader;  // GET /api/rooms/{room}/shader's body
  std::vector<std::uint8_t> scene_glb;
  std::string texture_name;
  std::string texture_type;  // "image/png", "image/jpeg"
  std::vector<std::uint8_t> texture_bytes;
};

// A file of the web root or the shader folder that the page needs is missing or unreadable.
class SavedPageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The page's modules: the entry module (a path under `web_root`, "js/saved-page/main.js") and
// every module it imports with a relative specifier, transitively; path -> source text.
// Throws SavedPageError naming a module that is missing or lies outside the root.
nlohmann::json page_modules(const std::filesystem::path& web_root, const std::string& entry);

// The whole HTML file. Throws SavedPageError.
std::string saved_page_html(const std::filesystem::path& web_root,
                            const std::filesystem::path& shader_dir, const SavedRoom& room);

// "litstream-ROOM-vVERSION.html": the attachment's file name (room names are [a-z0-9-]).
std::string saved_page_filename(const std::string& room, std::uint64_t shader_version);

std::string base64(const std::vector<std::uint8_t>& bytes);

}  // namespace litstream::net
