#include "net/static_files.hpp"

#include <fstream>
#include <iterator>

#include "net/routes.hpp"

namespace litstream::net {

namespace fs = std::filesystem;

StaticFile resolve_static(const fs::path& root, std::string_view url_path) {
  std::string decoded;
  if (url_path.empty() || url_path.front() != '/' || !percent_decode(url_path, decoded))
    return {StaticStatus::BadRequest, {}};
  // Check every segment after decoding: "..", "." and backslashes never reach the filesystem.
  fs::path rel;
  std::string_view rest = decoded;
  while (!rest.empty()) {
    const auto slash = rest.find('/');
    const std::string_view seg = rest.substr(0, slash);
    if (seg == ".." || seg == "." || seg.find('\\') != std::string_view::npos)
      return {StaticStatus::BadRequest, {}};
    if (!seg.empty()) rel /= std::string(seg);
    if (slash == std::string_view::npos) break;
    rest.remove_prefix(slash + 1);
  }
  std::error_code ec;
  const fs::path canon_root = fs::canonical(root, ec);
  if (ec) return {StaticStatus::NotFound, {}};
  fs::path candidate = canon_root / rel;
  if (decoded.back() == '/' || fs::is_directory(candidate, ec)) candidate /= "index.html";
  // canonical() follows symlinks: the result must still lie inside the root.
  const fs::path canon = fs::canonical(candidate, ec);
  if (ec) return {StaticStatus::NotFound, {}};
  const auto [root_end, _] =
      std::mismatch(canon_root.begin(), canon_root.end(), canon.begin(), canon.end());
  if (root_end != canon_root.end()) return {StaticStatus::NotFound, {}};
  if (!fs::is_regular_file(canon, ec)) return {StaticStatus::NotFound, {}};
  return {StaticStatus::Ok, canon};
}

std::string_view mime_type(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".webmanifest") return "application/manifest+json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".txt" || ext == ".md" || ext == ".glsl" || ext == ".vert" || ext == ".frag")
    return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

std::optional<std::string> read_file(const fs::path& file, std::size_t limit) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec || size > limit) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::size_t>(in.gcount()) != size) return std::nullopt;
  return data;
}

}  // namespace litstream::net
