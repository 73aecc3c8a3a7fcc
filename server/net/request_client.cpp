#include "net/request_client.hpp"

#include <vector>

#include "log.hpp"

namespace litstream::net {

ClientAddress request_client(ServerState& state, const asio::ip::address& peer,
                             const Request& req) {
  const TrustedProxies& proxies = state.config().trusted_proxies;
  if (proxies.empty()) return {address_text(peer), ClientAddress::Source::Peer};
  const bool forwarded = proxies.header() == ProxyHeader::Forwarded;
  std::vector<std::string_view> lines;
  const auto [first, last] =
      forwarded ? req.equal_range(http::field::forwarded) : req.equal_range("X-Forwarded-For");
  for (auto it = first; it != last; ++it)
    lines.emplace_back(it->value().data(), it->value().size());
  ClientAddress client = resolve_client(proxies, peer, lines);
  if (client.source == ClientAddress::Source::Unreadable) {
    state.metrics().proxy_header_unreadable.fetch_add(1, std::memory_order_relaxed);
    log::debug("http", std::string("unreadable ") + (forwarded ? "Forwarded" : "X-Forwarded-For") +
                           " header from trusted proxy " + client.address +
                           ": the proxy's address stands in for the client");
  }
  return client;
}

std::string client_label(const ClientAddress& client, const tcp::endpoint& peer) {
  const std::string peer_text = address_text(peer.address()) + ":" + std::to_string(peer.port());
  if (client.source != ClientAddress::Source::Forwarded) return peer_text;
  return client.address + " (via " + peer_text + ")";
}

}  // namespace litstream::net
