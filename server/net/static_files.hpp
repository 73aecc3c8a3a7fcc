// Static files of the web root: safe resolution of a request path (no '..', no encoded
// escapes such as %2e%2e or %00, no symlink out of the root) and MIME types. No Beast.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace litstream::net {

enum class StaticStatus { Ok, BadRequest, NotFound };

struct StaticFile {
  StaticStatus status = StaticStatus::NotFound;
  std::filesystem::path file;  // canonical, inside the root, a regular file (when Ok)
};

// `url_path`: the path of the request target, still percent-encoded, starting with '/'.
StaticFile resolve_static(const std::filesystem::path& root, std::string_view url_path);

std::string_view mime_type(const std::filesystem::path& file);

// Reads a whole file; nullopt when it cannot be read or is over `limit` bytes.
std::optional<std::string> read_file(const std::filesystem::path& file,
                                     std::size_t limit = 32u << 20);

}  // namespace litstream::net
