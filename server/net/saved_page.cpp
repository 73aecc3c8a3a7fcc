// The saved page, put together (see saved_page.hpp).
#include "net/saved_page.hpp"

#include <regex>
#include <set>

#include "net/static_files.hpp"

namespace litstream::net {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kEntryModule = "js/saved-page/main.js";
constexpr const char* kLoader = "js/saved-page/loader.js";
constexpr const char* kStyle = "saved-page.css";
// The scene's own shader files; lighting.glsl and deform.glsl come from the room's shader.
constexpr const char* kShaderFiles[] = {"scene.vert", "scene.frag", "marker.vert", "marker.frag"};

// A file under `root` by its path relative to it, through the static files' checks.
std::string file_text(const fs::path& root, const std::string& path) {
  const StaticFile f = resolve_static(root, "/" + path);
  std::optional<std::string> text;
  if (f.status == StaticStatus::Ok) text = read_file(f.file);
  if (!text)
    throw SavedPageError("the saved page needs " + path + ", which is not in " + root.string());
  return *text;
}

// "js/render/glb.js" for "./glb.js" in "js/render/browser-renderer.js"; "" when it leaves the root.
std::string resolve_import(const std::string& from, const std::string& specifier) {
  const fs::path joined = (fs::path(from).parent_path() / specifier).lexically_normal();
  const std::string out = joined.generic_string();
  return out.empty() || out.starts_with("..") || joined.is_absolute() ? std::string() : out;
}

// Text for inside <script> or <style>: "</" cannot end the element early. For JSON "\/" is "/";
// for JavaScript, outside a string "</" does not occur in the page's modules and inside one
// "<\/" is the same string.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

// JSON whose text holds no '<' at all (each is \u003c inside a string, the only place JSON has
// one): nothing in it can end the <script> it sits in or open a comment there.
std::string json_in_script(const json& doc) {
  const std::string text = doc.dump();
  std::string out;
  out.reserve(text.size() + 64);
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string data_url(const std::string& type, const std::vector<std::uint8_t>& bytes) {
  return "data:" + type + ";base64," + base64(bytes);
}

bool own(const json& shader, const char* file) {
  return shader.contains(file) && shader[file].value("origin", "") == "room";
}

json page_data(const fs::path& web_root, const fs::path& shader_dir, const SavedRoom& r) {
  json shaders = json::object();
  for (const char* name : kShaderFiles) shaders[name] = file_text(shader_dir, name);
  return {{"room", r.room},
          {"saved", r.saved_utc},
          {"time", r.time},
          {"frozen_time", r.frozen_time ? json(*r.frozen_time) : json(nullptr)},
          {"params", r.params},
          {"params_version", r.params_version},
          {"schema", r.schema},
          {"shader", r.shader},
          {"shaders", std::move(shaders)},
          {"scene_glb", data_url("model/gltf-binary", r.scene_glb)},
          {"texture",
           {{"name", r.texture_name}, {"url", data_url(r.texture_type, r.texture_bytes)}}},
          {"entry", kEntryModule},
          {"modules", page_modules(web_root, kEntryModule)}};
}

}  // namespace

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = std::uint32_t(bytes[i]) << 16;
    if (n > 1) v |= std::uint32_t(bytes[i + 1]) << 8;
    if (n > 2) v |= bytes[i + 2];
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

json page_modules(const fs::path& web_root, const std::string& entry) {
  // `from './x.js'`, `import './x.js'`: the same pattern the loader rewrites.
  static const std::regex kImport(R"((?:\bfrom\s*|\bimport\s*)(['"])(\.{1,2}/[^'"]+)\1)");
  json modules = json::object();
  std::vector<std::string> todo{entry};
  while (!todo.empty()) {
    const std::string path = todo.back();
    todo.pop_back();
    if (modules.contains(path)) continue;
    const std::string text = file_text(web_root, path);
    for (std::sregex_iterator it(text.begin(), text.end(), kImport), end; it != end; ++it) {
      const std::string target = resolve_import(path, (*it)[2].str());
      if (target.empty())
        throw SavedPageError(path + " imports " + (*it)[2].str() + ", outside the web root");
      todo.push_back(target);
    }
    modules[path] = text;
  }
  return modules;
}

std::string saved_page_html(const fs::path& web_root, const fs::path& shader_dir,
                            const SavedRoom& r) {
  const json data = page_data(web_root, shader_dir, r);
  const bool own_shader = own(r.shader, "lighting") || own(r.shader, "deform");
  const std::string title = "litstream — " + r.room + " — shader v" +
                            std::to_string(r.shader.value("version", 0)) +
                            (own_shader ? " (own)" : " (the lecture's)") + " — " + r.saved_utc;
  const int width = r.params["stream"].value("width", 640);
  const int height = r.params["stream"].value("height", 480);
  std::string html;
  html += "<!doctype html>\n<html lang=\"ja\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"litstream " LITSTREAM_VERSION "\">\n";
  html += "<title>" + html_escape(title) + "</title>\n";
  html += "<style>\n" + script_safe(file_text(web_root, kStyle)) + "</style>\n</head>\n<body>\n";
  html += "<main>\n<h1>" + html_escape(title) + "</h1>\n";
  html += "<canvas id=\"view\" width=\"" + std::to_string(width) + "\" height=\"" +
          std::to_string(height) + "\" role=\"img\" aria-label=\"" + html_escape(title) +
          "\"></canvas>\n";
  html += "<p id=\"caption\" class=\"caption\"></p>\n";
  html += "<div id=\"status\" class=\"status\" role=\"alert\" hidden></div>\n";
  html +=
      "<noscript><p class=\"status\">JavaScript and WebGL 2 draw this page / このページの描画には "
      "JavaScript と WebGL 2 が必要です</p></noscript>\n</main>\n";
  html += "<script type=\"application/json\" id=\"litstream-page\">" + json_in_script(data) +
          "</script>\n";
  html += "<script>\n" + script_safe(file_text(web_root, kLoader)) + "</script>\n";
  html += "</body>\n</html>\n";
  return html;
}

std::string saved_page_filename(const std::string& room, std::uint64_t shader_version) {
  return "litstream-" + room + "-v" + std::to_string(shader_version) + ".html";
}

}  // namespace litstream::net
