#include "net/server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "log.hpp"
#include "net/listener.hpp"

namespace litstream::net {

int serve(const ServeConfig& config) {
  ServerState state(config);
  try {
    state.render.start(state.rooms);
  } catch (const std::exception& e) {
    log::error("serve", std::string("cannot start the renderer: ") + e.what());
    return 1;
  }

  const int threads = std::max(1, config.io_threads);
  asio::io_context ioc(threads);
  std::shared_ptr<Listener> listener;
  tcp::endpoint endpoint;
  try {
    endpoint = tcp::endpoint(asio::ip::make_address(config.host), config.port);
    listener = std::make_shared<Listener>(ioc, endpoint, state);
  } catch (const std::exception& e) {
    log::error("serve", "cannot listen on " + config.host + ":" + std::to_string(config.port) +
                            ": " + e.what());
    state.render.stop();
    return 1;
  }
  const auto bound = listener->local_endpoint();
  const std::string host = bound.address().is_v6() ? "[" + bound.address().to_string() + "]"
                                                   : bound.address().to_string();
  listener->run();

  asio::signal_set signals(ioc, SIGINT, SIGTERM);
  asio::steady_timer deadline(ioc);
  // After a signal: poll until every session has gone, for at most a second.
  std::chrono::steady_clock::time_point give_up;
  std::function<void()> drain = [&] {
    if (state.sessions.size() == 0 || std::chrono::steady_clock::now() >= give_up) {
      ioc.stop();
      return;
    }
    deadline.expires_after(std::chrono::milliseconds(20));
    deadline.async_wait([&](beast::error_code) { drain(); });
  };
  signals.async_wait([&](beast::error_code ec, int signo) {
    if (ec) return;
    log::info("serve", std::string("got ") + (signo == SIGINT ? "SIGINT" : "SIGTERM") +
                           ": closing viewers and stopping");
    state.stopping = true;
    listener->stop();
    state.sessions.shutdown_all();
    // Closing handshakes get a moment; a viewer that does not answer does not hold us up.
    give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
    drain();

  });

  std::printf("listening on http://%s:%u\n", host.c_str(), static_cast<unsigned>(bound.port()));
  std::fflush(stdout);
  log::info("serve", "listening on http://" + host + ":" + std::to_string(bound.port()) + " (" +
                         std::to_string(threads) + " I/O threads, web root " +
                         config.web_root.string() + ")");

  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back([&ioc] { ioc.run(); });
  ioc.run();
  for (auto& t : pool) t.join();
  state.render.stop();
  log::info("serve", "stopped");
  return 0;
}

}  // namespace litstream::net
