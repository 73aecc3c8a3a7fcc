#include "net/client_address.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <stdexcept>

namespace litstream::net {

namespace ip = boost::asio::ip;

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool is_digits(std::string_view s, std::size_t max_length) {
  return !s.empty() && s.size() <= max_length &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// An IPv4-mapped IPv6 address (::ffff:192.0.2.7) as the IPv4 address it is.
ip::address unmapped(const ip::address& a) {
  if (a.is_v6() && a.to_v6().is_v4_mapped()) return ip::make_address_v4(ip::v4_mapped, a.to_v6());
  return a;
}

std::optional<ip::address> parse_address(std::string_view text) {
  boost::system::error_code ec;
  const auto a = ip::make_address(std::string(text), ec);
  if (ec) return std::nullopt;
  return unmapped(a);
}

bool in_range(const ip::address_v6& a, const ip::network_v6& n) {
  const auto ab = a.to_bytes();
  const auto nb = n.network().to_bytes();
  int bits = static_cast<int>(n.prefix_length());
  for (std::size_t i = 0; i < ab.size() && bits > 0; ++i, bits -= 8) {
    const unsigned mask = bits >= 8 ? 0xffu : (0xffu << (8 - bits)) & 0xffu;
    if ((ab[i] & mask) != (nb[i] & mask)) return false;
  }
  return true;
}

std::invalid_argument bad_entry(const std::string& entry, const std::string& why) {
  return std::invalid_argument("--trusted-proxy '" + entry + "' " + why +
                               ": give a range such as 10.0.0.0/8 or fd00::/8, or an address");
}

// One hop of the header, read from the right: the node it names, or a marker.
struct Hop {
  enum class Kind { Node, Nobody, Junk } kind = Kind::Node;
  std::string node;  // Kind::Node: "192.0.2.7:4711", "[2001:db8::1]", "unknown", "_hidden"
};

bool valid_port(std::string_view port, bool forwarded) {
  if (is_digits(port, 5)) return std::stoul(std::string(port)) <= 65535;
  // RFC 7239's obfuscated port: "_" and letters, digits, ".", "_", "-".
  return forwarded && port.size() > 1 && port.front() == '_' &&
         std::all_of(port.begin() + 1, port.end(), [](unsigned char c) {
           return std::isalnum(c) || c == '.' || c == '_' || c == '-';
         });
}

// What a node names: an address, nobody (nullopt, *nobody set), or junk (nullopt).
// "192.0.2.7", "192.0.2.7:4711", "2001:db8::1", "[2001:db8::1]", "[2001:db8::1]:4711".
std::optional<ip::address> parse_node(std::string_view node, bool forwarded, bool* nobody) {
  *nobody = false;
  if (node == "unknown" || (forwarded && node.starts_with('_'))) {
    *nobody = true;  // RFC 7239 section 6: unknown, or an obfuscated identifier
    return std::nullopt;
  }
  std::string_view host = node;
  std::string_view port;
  bool bracketed = false;
  if (node.starts_with('[')) {
    const auto close = node.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    host = node.substr(1, close - 1);
    const std::string_view rest = node.substr(close + 1);
    if (!rest.empty() && (rest.front() != ':' || !valid_port(port = rest.substr(1), forwarded)))
      return std::nullopt;
    bracketed = true;
  } else if (std::count(node.begin(), node.end(), ':') == 1) {  // IPv4 and a port
    const auto colon = node.find(':');
    host = node.substr(0, colon);
    if (!valid_port(port = node.substr(colon + 1), forwarded)) return std::nullopt;
  }
  auto a = parse_address(host);
  if (!a) return std::nullopt;
  if (bracketed && host.find(':') == std::string_view::npos) return std::nullopt;  // [192.0.2.7]
  return a;
}

// X-Forwarded-For: "client, proxy1, proxy2", its hops from the right, at most one more than
// kMaxProxyHops (the left part of a long header is never looked at).
std::vector<Hop> x_forwarded_for_hops(const std::vector<std::string_view>& lines) {
  std::vector<Hop> hops;
  for (auto line = lines.rbegin(); line != lines.rend(); ++line) {
    std::string_view rest = *line;
    while (static_cast<int>(hops.size()) <= kMaxProxyHops) {
      const auto comma = rest.rfind(',');
      const std::string_view item =
          trim(comma == std::string_view::npos ? rest : rest.substr(comma + 1));
      if (!item.empty()) hops.push_back({Hop::Kind::Node, std::string(item)});
      if (comma == std::string_view::npos) break;
      rest = rest.substr(0, comma);
    }
  }
  return hops;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool is_tchar(unsigned char c) {
  return std::isalnum(c) ||
         std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
}

// One Forwarded field line, left to right: `for=...;by=...;proto=..., for=...`. Each element
// gives its `for` node; an element without one names nobody; a second `for` is junk. After a
// syntax error (an unterminated quote, a pair without "=") the rest of the line is one junk
// hop: its commas can no longer be told from those inside quotes.
void forwarded_line_hops(std::string_view line, std::vector<Hop>& out) {
  std::size_t i = 0;
  const auto skip_blanks = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  const auto junk_rest = [&] { out.push_back({Hop::Kind::Junk, {}}); };
  for (;;) {  // the elements, separated by commas
    std::optional<std::string> node;
    bool twice = false;
    bool any_pair = false;
    for (;;) {  // the pairs of one element, separated by semicolons
      skip_blanks();
      if (i >= line.size() || line[i] == ',') break;
      if (line[i] == ';') {  // an empty pair
        ++i;
        continue;
      }
      const std::size_t name_start = i;
      while (i < line.size() && is_tchar(static_cast<unsigned char>(line[i]))) ++i;
      if (i == name_start || i >= line.size() || line[i] != '=') return junk_rest();
      const bool is_for = i - name_start == 3 && iequals(line.substr(name_start, 3), "for");
      ++i;
      std::string value;
      if (i < line.size() && line[i] == '"') {  // a quoted string, with \ escapes
        for (++i; i < line.size() && line[i] != '"'; ++i) {
          if (line[i] == '\\' && ++i == line.size()) break;
          value.push_back(line[i]);
        }
        if (i >= line.size()) return junk_rest();  // no closing quote
        ++i;
      } else {
        const std::size_t start = i;
        while (i < line.size() &&
               std::string_view(" \t;,\"").find(line[i]) == std::string_view::npos)
          ++i;
        value = std::string(line.substr(start, i - start));
      }
      any_pair = true;
      if (is_for) {
        twice = twice || node.has_value();
        node = std::move(value);
      }
      skip_blanks();
      if (i < line.size() && line[i] == ';') ++i;
      else if (i < line.size() && line[i] != ',') return junk_rest();
    }
    if (twice) out.push_back({Hop::Kind::Junk, {}});
    else if (node) out.push_back({Hop::Kind::Node, std::move(*node)});
    else if (any_pair) out.push_back({Hop::Kind::Nobody, {}});
    if (i >= line.size()) return;
    ++i;  // the comma
  }
}

// Forwarded: every line's elements in order, then turned to read from the right.
std::vector<Hop> forwarded_hops(const std::vector<std::string_view>& lines) {
  std::vector<Hop> hops;
  for (const auto line : lines) forwarded_line_hops(line, hops);
  std::reverse(hops.begin(), hops.end());
  return hops;
}

}  // namespace

std::string address_text(const ip::address& address) { return unmapped(address).to_string(); }

TrustedProxies::TrustedProxies(const std::vector<std::string>& entries, ProxyHeader header)
    : header_(header) {
  for (const auto& entry : entries) {
    const auto slash = entry.find('/');
    const auto address = parse_address(std::string_view(entry).substr(0, slash));
    if (!address) throw bad_entry(entry, "is not an address or a range");
    const unsigned full = address->is_v4() ? 32 : 128;
    unsigned prefix = full;
    if (slash != std::string::npos) {
      const std::string_view digits = std::string_view(entry).substr(slash + 1);
      if (!is_digits(digits, 3) || std::stoul(std::string(digits)) > full)
        throw bad_entry(entry, "has no valid prefix length (0.." + std::to_string(full) + ")");
      prefix = static_cast<unsigned>(std::stoul(std::string(digits)));
    }
    if (address->is_v4())
      v4_.push_back(
          ip::network_v4(address->to_v4(), static_cast<unsigned short>(prefix)).canonical());
    else
      v6_.push_back(
          ip::network_v6(address->to_v6(), static_cast<unsigned short>(prefix)).canonical());
  }
}

bool TrustedProxies::trusts(const ip::address& address) const {
  const ip::address a = unmapped(address);
  if (a.is_v4()) {
    const auto bits = a.to_v4().to_uint();
    return std::any_of(v4_.begin(), v4_.end(), [bits](const ip::network_v4& n) {
      return (bits & n.netmask().to_uint()) == n.network().to_uint();
    });
  }
  return std::any_of(v6_.begin(), v6_.end(),
                     [&a](const ip::network_v6& n) { return in_range(a.to_v6(), n); });
}

std::string TrustedProxies::describe() const {
  std::string out;
  for (const auto& n : v4_) out += (out.empty() ? "" : ", ") + n.to_string();
  for (const auto& n : v6_) out += (out.empty() ? "" : ", ") + n.to_string();
  return out;
}

ClientAddress resolve_client(const TrustedProxies& proxies, const ip::address& peer,
                             const std::vector<std::string_view>& header_lines) {
  ClientAddress peer_itself{address_text(peer), ClientAddress::Source::Peer};
  if (header_lines.empty() || !proxies.trusts(peer)) return peer_itself;
  const bool forwarded = proxies.header() == ProxyHeader::Forwarded;
  const std::vector<Hop> hops =
      forwarded ? forwarded_hops(header_lines) : x_forwarded_for_hops(header_lines);
  ClientAddress unreadable{peer_itself.address, ClientAddress::Source::Unreadable};
  std::optional<ip::address> farthest;
  int seen = 0;
  for (const Hop& hop : hops) {
    if (++seen > kMaxProxyHops || hop.kind == Hop::Kind::Junk) return unreadable;
    if (hop.kind == Hop::Kind::Nobody) return peer_itself;
    bool nobody = false;
    const auto address = parse_node(trim(hop.node), forwarded, &nobody);
    if (nobody) return peer_itself;
    if (!address) return unreadable;
    if (!proxies.trusts(*address))
      return {address_text(*address), ClientAddress::Source::Forwarded};
    farthest = address;
  }
  // Every hop a trusted proxy (a request from inside the proxies' network): the farthest one.
  if (!farthest) return peer_itself;
  return {address_text(*farthest), ClientAddress::Source::Forwarded};
}

}  // namespace litstream::net
