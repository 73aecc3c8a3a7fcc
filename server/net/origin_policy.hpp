// Which web pages may use the API from a browser. A browser names the page that makes a
// request in its Origin header; the server's own page is same-origin (Origin's host[:port] is
// the Host header). Pages elsewhere may change state (PATCH/PUT/POST/DELETE) or open the
// WebSocket only when listed with --allow-origin: without this check any page a student
// opens could drive the classroom's scene through their browser. Requests without an Origin
// (curl, scripts, the bench) are not from a page and pass. Pure string work, no Beast.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace litstream::net {

class OriginPolicy {
 public:
  // Each entry is an origin "scheme://host[:port]" (http or https, no path), "null" (pages
  // from file:// or sandboxed frames) or "*" (any page). Throws std::invalid_argument with a
  // message for the user on a malformed entry.
  explicit OriginPolicy(const std::vector<std::string>& allowed = {});

  enum class Verdict {
    NoOrigin,    // not from a browser page: allowed
    SameOrigin,  // the server's own page: allowed
    Allowed,     // listed with --allow-origin: allowed, and answers carry CORS headers
    Refused      // another page
  };
  Verdict check(std::optional<std::string_view> origin, std::string_view host) const;

  bool allows_any() const { return any_; }
  const std::vector<std::string>& allowed() const { return allowed_; }

  // "scheme://host[:port]" in canonical form: lower case, default port (80/443) dropped;
  // nullopt when `origin` is not a serialized http(s) origin.
  static std::optional<std::string> canonical(std::string_view origin);

 private:
  std::vector<std::string> allowed_;  // canonical origins, and "null" when listed
  bool any_ = false;
};

}  // namespace litstream::net
