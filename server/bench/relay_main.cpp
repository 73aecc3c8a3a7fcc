// litstream-relay: a slow link on loopback (bench/pacing_relay.hpp) in front of a running
// server, for the browser tests and for trying the page on a weak link by hand. Prints
// "relaying on http://127.0.0.1:PORT" (flushed), then relays until SIGINT or SIGTERM.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include "bench/pacing_relay.hpp"

int main(int argc, char** argv) {
  int to = 0;
  double mbit = 2.0;
  int delay_ms = 40;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    try {
      if (key == "--to") to = std::stoi(value);
      else if (key == "--mbit") mbit = std::stod(value);
      else if (key == "--delay-ms") delay_ms = std::stoi(value);
      else throw std::invalid_argument(key);
    } catch (const std::exception&) {
      std::cerr << "litstream-relay: bad option " << key << " " << value << "\n";
      return 2;
    }
  }
  if (to <= 0 || to > 65535 || !(mbit > 0.0) || delay_ms < 0) {
    std::cerr << "usage: litstream-relay --to PORT [--mbit 2] [--delay-ms 40]\n"
                 "  relays 127.0.0.1:PORT, server -> client at MBIT Mbit/s, each byte DELAY "
                 "ms late\n";
    return 2;
  }
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);  // before the relay's threads start
  try {
    litstream::bench::PacingRelay relay(static_cast<std::uint16_t>(to),
                                        {mbit * 1e6, std::chrono::milliseconds(delay_ms)});
    std::printf("relaying on http://127.0.0.1:%u\n", relay.port());
    std::fflush(stdout);
    int signal = 0;
    sigwait(&stop, &signal);
  } catch (const std::exception& e) {
    std::cerr << "litstream-relay: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
