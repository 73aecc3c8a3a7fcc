#include "net/origin_policy.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>

namespace litstream::net {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool valid_port(std::string_view digits) {
  if (digits.empty() || digits.size() > 5) return false;
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  return ec == std::errc() && ptr == digits.data() + digits.size() && value >= 1 && value <= 65535;
}

// host[:port] (a name, an IPv4 address or a bracketed IPv6 address), lower case, with the
// port dropped when it is the scheme's default; nullopt when malformed.
std::optional<std::string> canonical_authority(std::string_view authority,
                                               std::string_view default_port) {
  if (authority.empty()) return std::nullopt;
  std::string_view host = authority;
  std::string_view port;
  if (authority.front() == '[') {
    const auto close = authority.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    host = authority.substr(0, close + 1);
    const std::string_view rest = authority.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      port = rest.substr(1);
      if (!valid_port(port)) return std::nullopt;
    }
    for (char c : host.substr(1, host.size() - 2))
      if (!std::isxdigit(static_cast<unsigned char>(c)) && c != ':' && c != '.')
        return std::nullopt;
  } else {
    const auto colon = authority.rfind(':');
    if (colon != std::string_view::npos) {
      host = authority.substr(0, colon);
      port = authority.substr(colon + 1);
      if (!valid_port(port)) return std::nullopt;
    }
    if (host.empty()) return std::nullopt;
    for (char c : host)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_')
        return std::nullopt;
  }
  std::string out = lower(host);
  // "8080" and "08080" are the same port; the default port is the same as none.
  if (!port.empty()) {
    while (port.size() > 1 && port.front() == '0') port.remove_prefix(1);
    if (port != default_port) out += ":" + std::string(port);
  }
  return out;
}

struct ParsedOrigin {
  std::string scheme;     // "http" or "https"
  std::string authority;  // canonical host[:port]
};

std::optional<ParsedOrigin> parse_origin(std::string_view origin) {
  const auto sep = origin.find("://");
  if (sep == std::string_view::npos) return std::nullopt;
  const std::string scheme = lower(origin.substr(0, sep));
  if (scheme != "http" && scheme != "https") return std::nullopt;
  std::string_view authority = origin.substr(sep + 3);
  if (authority.ends_with('/')) authority.remove_suffix(1);  // "https://a.example/" as typed
  if (authority.find_first_of("/?#@ ") != std::string_view::npos) return std::nullopt;
  auto canon = canonical_authority(authority, scheme == "https" ? "443" : "80");
  if (!canon) return std::nullopt;
  return ParsedOrigin{scheme, std::move(*canon)};
}

}  // namespace

std::optional<std::string> OriginPolicy::canonical(std::string_view origin) {
  const auto parsed = parse_origin(origin);
  if (!parsed) return std::nullopt;
  return parsed->scheme + "://" + parsed->authority;
}

OriginPolicy::OriginPolicy(const std::vector<std::string>& allowed) {
  for (const auto& entry : allowed) {
    if (entry == "*") {
      any_ = true;
    } else if (entry == "null") {
      allowed_.push_back("null");
    } else if (auto canon = canonical(entry)) {
      allowed_.push_back(std::move(*canon));
    } else {
      throw std::invalid_argument(
          "--allow-origin '" + entry +
          "' is not an origin: give scheme://host[:port] (http or https, no path), 'null' or '*'");
    }
  }
}

OriginPolicy::Verdict OriginPolicy::check(std::optional<std::string_view> origin,
                                          std::string_view host) const {
  if (!origin) return Verdict::NoOrigin;
  if (*origin == "null") {
    const bool listed =
        any_ || std::find(allowed_.begin(), allowed_.end(), "null") != allowed_.end();
    return listed ? Verdict::Allowed : Verdict::Refused;
  }
  const auto parsed = parse_origin(*origin);
  if (!parsed) return any_ ? Verdict::Allowed : Verdict::Refused;
  // Same origin: the page came from this server under the name the browser used (Host). The
  // scheme is not compared: behind a TLS proxy the page is https and the server hears http.
  if (const auto self = canonical_authority(host, parsed->scheme == "https" ? "443" : "80");
      self && *self == parsed->authority)
    return Verdict::SameOrigin;
  const std::string canon = parsed->scheme + "://" + parsed->authority;
  if (any_ || std::find(allowed_.begin(), allowed_.end(), canon) != allowed_.end())
    return Verdict::Allowed;
  return Verdict::Refused;
}

}  // namespace litstream::net
