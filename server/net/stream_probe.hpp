// A measuring client for a running server (used by `litstream bench` and litstream-probe):
// one WebSocket viewer of a room receives frames for a while (fps, bytes), then changes the
// lighting again and again and times each change until the first frame with its version
// arrives, sent over the WebSocket and as HTTP PATCH. No Beast in this header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace litstream::net {

struct ProbeOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;
  std::string room = "probe";
  int width = 640;
  int height = 480;
  int fps = 30;
  int quality = 80;
  double seconds = 5.0;      // how long frames are counted
  int latency_samples = 30;  // changes per transport
  double timeout = 10.0;     // seconds any one wait may take before the probe gives up
};

struct ProbeResult {
  double fps = 0.0;         // frames received per second
  double jpeg_bytes = 0.0;  // mean size
  int frames = 0;
  std::vector<double> ws_latency_ms;    // WebSocket params message -> first frame with it
  std::vector<double> http_latency_ms;  // HTTP PATCH -> first frame with its version
};

// Throws std::runtime_error when the server cannot be reached or stops answering.
ProbeResult probe_stream(const ProbeOptions& options);

// The p-th percentile (0..100) by nearest rank; 0 for an empty set.
double percentile(std::vector<double> values, double p);

}  // namespace litstream::net
