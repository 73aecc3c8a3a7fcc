#include "net/server.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <thread>
#include <vector>

#include "log.hpp"
#include "net/listener.hpp"

namespace litstream::net {

int serve(const ServeConfig& config) {
  ServerState state(config);
  const int threads = std::max(1, config.io_threads);
  asio::io_context ioc(threads);
  // Stops accepting, closes the viewers and ends ioc.run() (a signal, or the renderer gave up).
  std::function<void(const std::string&)> stop_serving;
  std::atomic<bool> renderer_gave_up{false};
  try {
    state.start_rendering([&](const std::string&) {
      renderer_gave_up = true;
      asio::post(ioc, [&] { stop_serving("the renderer cannot be rebuilt"); });
    });
  } catch (const std::exception& e) {
    log::error("serve", std::string("cannot start the renderer: ") + e.what());
    return 1;
  }

  std::shared_ptr<Listener> listener;
  tcp::endpoint endpoint;
  try {
    endpoint = tcp::endpoint(asio::ip::make_address(config.host), config.port);
    listener = std::make_shared<Listener>(ioc, endpoint, state);
  } catch (const std::exception& e) {
    log::error("serve", "cannot listen on " + config.host + ":" + std::to_string(config.port) +
                            ": " + e.what());
    state.stop_rendering();
    return 1;
  }
  const auto bound = listener->local_endpoint();
  const std::string host = bound.address().is_v6() ? "[" + bound.address().to_string() + "]"
                                                   : bound.address().to_string();
  listener->run();

  asio::signal_set signals(ioc, SIGINT, SIGTERM);
  asio::steady_timer deadline(ioc);
  asio::steady_timer hang_check(ioc);  // the stuck-frame monitor's, below
  // After a signal: poll until every session has gone, for at most a second.
  std::chrono::steady_clock::time_point give_up;
  std::function<void()> drain = [&] {
    if (state.open_sessions() == 0 || std::chrono::steady_clock::now() >= give_up) {
      ioc.stop();
      return;
    }
    deadline.expires_after(std::chrono::milliseconds(20));
    deadline.async_wait([&](beast::error_code) { drain(); });
  };
  stop_serving = [&](const std::string& why) {
    if (!state.begin_stopping()) return;
    hang_check.cancel();
    log::info("serve", why + ": closing viewers and stopping");
    listener->stop();
    state.close_sessions();
    // Closing handshakes get a moment; a viewer that does not answer does not hold us up.
    give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
    drain();
  };
  signals.async_wait([&](beast::error_code ec, int signo) {
    if (!ec) stop_serving(std::string("got ") + (signo == SIGINT ? "SIGINT" : "SIGTERM"));
  });

  // The stuck-frame monitor: a frame that hangs in the driver cannot be stopped, and its
  // render thread cannot be joined; the room goes back to the lecture's shader, saved, and
  // the process ends for its supervisor to start it again (docs/reliability.md).
  std::function<void()> check_hangs = [&] {
    hang_check.expires_after(std::chrono::seconds(1));
    hang_check.async_wait([&](beast::error_code ec) {
      if (ec) return;
      if (const auto hung = state.fall_back_hung(stream::kRenderHangLimit)) {
        log::error("serve", *hung + "; exiting with status " +
                                std::to_string(stream::kExitRenderHung) +
                                " for the supervisor to restart the server");
        std::fflush(stdout);
        std::fflush(stderr);
        std::_Exit(stream::kExitRenderHung);
      }
      check_hangs();
    });
  };
  check_hangs();

  std::printf("listening on http://%s:%u\n", host.c_str(), static_cast<unsigned>(bound.port()));
  std::fflush(stdout);
  log::info("serve", "listening on http://" + host + ":" + std::to_string(bound.port()) + " (" +
                         std::to_string(threads) + " I/O threads, web root " +
                         config.web_root.string() + ")");
  if (const auto& proxies = config.trusted_proxies; !proxies.empty())
    log::info("serve",
              std::string("clients behind the trusted proxies ") + proxies.describe() +
                  " are named by their " +
                  (proxies.header() == ProxyHeader::Forwarded ? "Forwarded" : "X-Forwarded-For") +
                  " header");

  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back([&ioc] { ioc.run(); });
  ioc.run();
  for (auto& t : pool) t.join();
  state.stop_rendering();
  if (renderer_gave_up) {
    log::error("serve", "stopped: exiting with status " +
                            std::to_string(stream::kExitRendererGaveUp) +
                            " (renderer lost) for the supervisor to restart the server");
    return stream::kExitRendererGaveUp;
  }
  log::info("serve", "stopped");
  return 0;
}

}  // namespace litstream::net
