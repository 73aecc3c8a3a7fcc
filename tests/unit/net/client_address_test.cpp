// Who the client is behind a proxy (net/client_address.hpp): the ranges --trusted-proxy takes
// and refuses, and a table of X-Forwarded-For and Forwarded headers with the client each names.
#include "net/client_address.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace litstream::net {
namespace {

using Source = ClientAddress::Source;
namespace ip = boost::asio::ip;

TEST(TrustedProxies, RangesAndBareAddresses) {
  const TrustedProxies p({"10.0.0.0/8", "192.0.2.7", "fd00::/8", "2001:db8::1", "172.16.5.9/12"});
  EXPECT_TRUE(p.trusts(ip::make_address("10.255.0.1")));
  EXPECT_FALSE(p.trusts(ip::make_address("11.0.0.1")));
  EXPECT_TRUE(p.trusts(ip::make_address("192.0.2.7")));
  EXPECT_FALSE(p.trusts(ip::make_address("192.0.2.8")));
  EXPECT_TRUE(p.trusts(ip::make_address("fd12:3456::1")));
  EXPECT_FALSE(p.trusts(ip::make_address("fe80::1")));
  EXPECT_TRUE(p.trusts(ip::make_address("2001:db8::1")));
  EXPECT_FALSE(p.trusts(ip::make_address("2001:db8::2")));
  EXPECT_TRUE(p.trusts(ip::make_address("172.31.0.1"))) << "host bits of an entry are cleared";
  EXPECT_TRUE(p.trusts(ip::make_address("::ffff:10.1.2.3"))) << "a dual-stack socket's IPv4 peer";
  EXPECT_EQ(p.describe(), "10.0.0.0/8, 192.0.2.7/32, 172.16.0.0/12, fd00::/8, 2001:db8::1/128");
  EXPECT_TRUE(TrustedProxies().empty());
  EXPECT_FALSE(TrustedProxies().trusts(ip::make_address("127.0.0.1")));
  EXPECT_TRUE(TrustedProxies({"0.0.0.0/0"}).trusts(ip::make_address("203.0.113.1")));
}

TEST(TrustedProxies, MalformedEntriesAreRefusedWithTheEntry) {
  for (const char* bad :
       {"", "10.0.0.0/33", "fd00::/129", "10.0.0.0/", "10.0.0.0/8/8", "10.0.0/8", "10.0.0.0/-1",
        "10.0.0.0/ 8", "localhost", "10.0.0.0/8x", "[::1]", "1.2.3.4:80", "*"}) {
    try {
      TrustedProxies p({bad});
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

struct Case {
  const char* name;
  const char* peer;
  std::vector<std::string> lines;  // the header's field lines
  const char* client;
  Source source;
};

ClientAddress resolve(const TrustedProxies& p, const Case& c) {
  const std::vector<std::string_view> views(c.lines.begin(), c.lines.end());
  return resolve_client(p, ip::make_address(c.peer), views);
}

void check(const TrustedProxies& proxies, const std::vector<Case>& cases) {
  for (const auto& c : cases) {
    const ClientAddress got = resolve(proxies, c);
    EXPECT_EQ(got.address, c.client) << c.name;
    EXPECT_EQ(static_cast<int>(got.source), static_cast<int>(c.source)) << c.name;
  }
}

std::string hops(int n, const std::string& each, const std::string& separator = ", ") {
  std::string out;
  for (int i = 0; i < n; ++i) out += (i ? separator : "") + each;
  return out;
}

// The ingress (10.0.0.0/8) in front; the server is also reached directly from 192.0.2.0/24.
const TrustedProxies kXff({"10.0.0.0/8", "fd00::/8"}, ProxyHeader::XForwardedFor);
const TrustedProxies kForwarded({"10.0.0.0/8", "fd00::/8"}, ProxyHeader::Forwarded);

TEST(ResolveClient, XForwardedFor) {
  const std::string long_chain = hops(kMaxProxyHops, "10.0.0.9");
  check(
      kXff,
      {
          {"one hop", "10.0.0.5", {"203.0.113.7"}, "203.0.113.7", Source::Forwarded},
          {"no header", "10.0.0.5", {}, "10.0.0.5", Source::Peer},
          {"empty header", "10.0.0.5", {""}, "10.0.0.5", Source::Peer},
          {"untrusted peer: ignored", "192.0.2.1", {"203.0.113.7"}, "192.0.2.1", Source::Peer},
          {"untrusted peer, junk: ignored", "192.0.2.1", {"%%%"}, "192.0.2.1", Source::Peer},
          {"right-most untrusted",
           "10.0.0.5",
           {"198.51.100.1, 203.0.113.7, 10.0.0.6"},
           "203.0.113.7",
           Source::Forwarded},
          {"a student's made-up left part is never read",
           "10.0.0.5",
           {"junk, 1.2.3.4, 203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
          {"several lines are one list",
           "10.0.0.5",
           {"198.51.100.1", "203.0.113.7, 10.0.0.6"},
           "203.0.113.7",
           Source::Forwarded},
          {"blanks and empty items",
           "10.0.0.5",
           {" ,  203.0.113.7 ,, 10.0.0.6 , "},
           "203.0.113.7",
           Source::Forwarded},
          {"IPv4 with port", "10.0.0.5", {"203.0.113.7:4711"}, "203.0.113.7", Source::Forwarded},
          {"IPv6", "10.0.0.5", {"2001:DB8:0::1"}, "2001:db8::1", Source::Forwarded},
          {"IPv6 bracketed with port",
           "10.0.0.5",
           {"[2001:db8::1]:4711"},
           "2001:db8::1",
           Source::Forwarded},
          {"IPv6 bracketed", "fd00::1", {"[2001:db8::1]"}, "2001:db8::1", Source::Forwarded},
          {"IPv4-mapped peer trusted",
           "::ffff:10.0.0.5",
           {"203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
          {"IPv4-mapped client named as IPv4",
           "10.0.0.5",
           {"::ffff:203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
          {"every hop trusted: the farthest",
           "10.0.0.5",
           {"10.0.0.8, 10.0.0.7"},
           "10.0.0.8",
           Source::Forwarded},
          {"unknown", "10.0.0.5", {"unknown"}, "10.0.0.5", Source::Peer},
          {"junk right-most",
           "10.0.0.5",
           {"203.0.113.7, not-an-address"},
           "10.0.0.5",
           Source::Unreadable},
          {"junk behind a trusted hop",
           "10.0.0.5",
           {"bad, 10.0.0.6"},
           "10.0.0.5",
           Source::Unreadable},
          {"port too large", "10.0.0.5", {"203.0.113.7:65536"}, "10.0.0.5", Source::Unreadable},
          {"port not a number", "10.0.0.5", {"203.0.113.7:http"}, "10.0.0.5", Source::Unreadable},
          {"IPv6 port unbracketed",
           "10.0.0.5",
           {"2001:db8::1:4711:"},
           "10.0.0.5",
           Source::Unreadable},
          {"bracketed IPv4", "10.0.0.5", {"[203.0.113.7]"}, "10.0.0.5", Source::Unreadable},
          {"unclosed bracket", "10.0.0.5", {"[2001:db8::1"}, "10.0.0.5", Source::Unreadable},
          {"obfuscated is junk here", "10.0.0.5", {"_hidden"}, "10.0.0.5", Source::Unreadable},
          {"quoted is junk here", "10.0.0.5", {"\"203.0.113.7\""}, "10.0.0.5", Source::Unreadable},
          {"garbage bytes", "10.0.0.5", {"\xff\xfe\x01"}, "10.0.0.5", Source::Unreadable},
          {"100 trusted hops, then the client",
           "10.0.0.5",
           {"203.0.113.7, " + long_chain},
           "10.0.0.5",
           Source::Unreadable},
          {"99 trusted hops, then the client",
           "10.0.0.5",
           {"203.0.113.7, " + hops(kMaxProxyHops - 1, "10.0.0.9")},
           "203.0.113.7",
           Source::Forwarded},
          {"1000 hops of which the right-most is the client",
           "10.0.0.5",
           {hops(1000, "10.0.0.9") + ", 203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
      });
}

TEST(ResolveClient, Forwarded) {
  check(
      kForwarded,
      {
          {"one hop", "10.0.0.5", {"for=203.0.113.7"}, "203.0.113.7", Source::Forwarded},
          {"quoted IPv6 with port",
           "10.0.0.5",
           {R"(for="[2001:db8:cafe::17]:4711")"},
           "2001:db8:cafe::17",
           Source::Forwarded},
          {"quoted IPv4", "10.0.0.5", {R"(for="203.0.113.7")"}, "203.0.113.7", Source::Forwarded},
          {"unquoted IPv6 (lenient)",
           "10.0.0.5",
           {"for=[2001:db8::1]"},
           "2001:db8::1",
           Source::Forwarded},
          {"case of the name", "10.0.0.5", {"For=203.0.113.7"}, "203.0.113.7", Source::Forwarded},
          {"other parameters",
           "10.0.0.5",
           {"proto=https;for=203.0.113.7;by=10.0.0.5;host=a.example"},
           "203.0.113.7",
           Source::Forwarded},
          {"blanks around pairs",
           "10.0.0.5",
           {" for=203.0.113.7 ; proto=http , "},
           "203.0.113.7",
           Source::Forwarded},
          {"right-most untrusted of a list",
           "10.0.0.5",
           {"for=198.51.100.1, for=203.0.113.7;proto=https, for=10.0.0.6"},
           "203.0.113.7",
           Source::Forwarded},
          {"several lines are one list",
           "10.0.0.5",
           {"for=198.51.100.1", "for=203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
          {"a student's broken line to the left is never read",
           "10.0.0.5",
           {R"(for="1.2.3.4, for=junk;;=)", "for=203.0.113.7"},
           "203.0.113.7",
           Source::Forwarded},
          {"comma inside quotes",
           "10.0.0.5",
           {R"(for=203.0.113.7, for="10.0.0.6, 1.2.3.4")"},
           "10.0.0.5",
           Source::Unreadable},
          {"escaped quote",
           "10.0.0.5",
           {R"(for="203.0.113.7";x="a\"b")"},
           "203.0.113.7",
           Source::Forwarded},
          {"untrusted peer: ignored", "192.0.2.1", {"for=203.0.113.7"}, "192.0.2.1", Source::Peer},
          {"obfuscated names nobody", "10.0.0.5", {"for=_hidden"}, "10.0.0.5", Source::Peer},
          {"obfuscated port",
           "10.0.0.5",
           {R"(for="203.0.113.7:_p1")"},
           "203.0.113.7",
           Source::Forwarded},
          {"unknown", "10.0.0.5", {"for=unknown"}, "10.0.0.5", Source::Peer},
          {"an element without for names nobody",
           "10.0.0.5",
           {"for=203.0.113.7, proto=https"},
           "10.0.0.5",
           Source::Peer},
          {"for twice",
           "10.0.0.5",
           {"for=203.0.113.7;for=198.51.100.1"},
           "10.0.0.5",
           Source::Unreadable},
          {"unterminated quote",
           "10.0.0.5",
           {R"(for="203.0.113.7)"},
           "10.0.0.5",
           Source::Unreadable},
          {"pair without =", "10.0.0.5", {"for"}, "10.0.0.5", Source::Unreadable},
          {"empty value", "10.0.0.5", {"for="}, "10.0.0.5", Source::Unreadable},
          {"bare IPv6 unquoted", "10.0.0.5", {"for=2001:db8::1"}, "2001:db8::1", Source::Forwarded},
          {"junk value", "10.0.0.5", {"for=\xff\xfe"}, "10.0.0.5", Source::Unreadable},
          {"junk after a value", "10.0.0.5", {"for=203.0.113.7 x"}, "10.0.0.5", Source::Unreadable},
          {"trailing backslash",
           "10.0.0.5",
           {"for=\"203.0.113.7\\"},
           "10.0.0.5",
           Source::Unreadable},
          {"100 trusted hops",
           "10.0.0.5",
           {"for=203.0.113.7, " + hops(kMaxProxyHops, "for=10.0.0.9")},
           "10.0.0.5",
           Source::Unreadable},
          {"X-Forwarded-For syntax is not Forwarded",
           "10.0.0.5",
           {"203.0.113.7"},
           "10.0.0.5",
           Source::Unreadable},
      });
}

}  // namespace
}  // namespace litstream::net
