// Who a request's client is when reverse proxies stand between it and the server
// (--trusted-proxy): only a TCP peer inside a trusted range may name the client, in the header
// that the proxies set (X-Forwarded-For, or Forwarded of RFC 7239), and the client is the
// right-most address there that is not itself a trusted proxy. Any other peer is the client
// itself, whatever headers it sends. Pure address work (Boost.Asio's ip types), no Beast.
#pragma once

#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/network_v4.hpp>
#include <boost/asio/ip/network_v6.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace litstream::net {

// The header that names the client. One only: a proxy that sets one header passes the other
// through from the client untouched, and reading that one would let a student name themselves.
enum class ProxyHeader { XForwardedFor, Forwarded };

class TrustedProxies {
 public:
  // Each entry a CIDR (10.0.0.0/8, fd00::/8) or a bare address (a /32 or /128). Throws
  // std::invalid_argument with a message for the user on a malformed entry.
  explicit TrustedProxies(const std::vector<std::string>& entries = {},
                          ProxyHeader header = ProxyHeader::XForwardedFor);

  bool empty() const { return v4_.empty() && v6_.empty(); }
  ProxyHeader header() const { return header_; }
  // An IPv4-mapped IPv6 address (a dual-stack socket's IPv4 peer) matches the IPv4 ranges.
  bool trusts(const boost::asio::ip::address& address) const;
  std::string describe() const;  // "10.0.0.0/8, fd00::/8", for the log

 private:
  std::vector<boost::asio::ip::network_v4> v4_;  // canonical (host bits cleared)
  std::vector<boost::asio::ip::network_v6> v6_;
  ProxyHeader header_;
};

struct ClientAddress {
  enum class Source {
    Peer,       // the TCP peer (not a trusted proxy, or a trusted one that named nobody)
    Forwarded,  // named by a trusted proxy's header
    Unreadable  // a trusted proxy's header could not be read: the peer stands in
  };
  std::string address;  // canonical text ("192.0.2.7", "2001:db8::1"): the key of every limit
  Source source = Source::Peer;
};

// Hops looked at, from the right, before the header counts as unreadable: bounds the work a
// request can cause, far above any real chain of proxies.
inline constexpr int kMaxProxyHops = 100;

// The client of a request from `peer` whose header (the one `proxies` names) came as
// `header_lines`, in order (a list may span several lines). Never fails: an unreadable header
// names the peer (Source::Unreadable). "unknown" and obfuscated identifiers ("_hidden") name
// nobody: the peer stands in, so that a proxy's made-up identifiers cannot dodge a limit.
ClientAddress resolve_client(const TrustedProxies& proxies, const boost::asio::ip::address& peer,
                             const std::vector<std::string_view>& header_lines);

// The canonical text of an address; an IPv4-mapped IPv6 address as its IPv4 form.
std::string address_text(const boost::asio::ip::address& address);

}  // namespace litstream::net
