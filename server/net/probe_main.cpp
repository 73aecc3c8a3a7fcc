// litstream-probe: fps and change-to-frame latency of a running server, from one viewer.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "net/stream_probe.hpp"

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  litstream::net::ProbeOptions o;
  int port = 8080;
  po::options_description desc("litstream-probe: measure a running litstream server\nOptions");
  desc.add_options()("help,h", "show this help")("host", po::value(&o.host)->default_value(o.host),
                                                 "server address")(
      "port", po::value(&port)->default_value(port), "server port")(
      "room", po::value(&o.room)->default_value(o.room), "room to use (its params are changed)")(
      "width", po::value(&o.width)->default_value(o.width),
      "stream.width")("height", po::value(&o.height)->default_value(o.height), "stream.height")(
      "fps", po::value(&o.fps)->default_value(o.fps),
      "stream.fps")("quality", po::value(&o.quality)->default_value(o.quality), "stream.quality")(
      "seconds", po::value(&o.seconds)->default_value(o.seconds),
      "seconds of frames counted")("samples",
                                   po::value(&o.latency_samples)->default_value(o.latency_samples),
                                   "changes timed per transport");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << e.what() << "\n" << desc << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  o.port = static_cast<std::uint16_t>(port);
  try {
    const auto r = litstream::net::probe_stream(o);
    using litstream::net::percentile;
    std::printf("size %dx%d  fps target %d  quality %d\n", o.width, o.height, o.fps, o.quality);
    std::printf("received   %.1f fps over %d frames, mean JPEG %.0f bytes\n", r.fps, r.frames,
                r.jpeg_bytes);
    std::printf("ws   change -> frame  p50 %.1f ms  p95 %.1f ms  p99 %.1f ms  (n=%zu)\n",
                percentile(r.ws_latency_ms, 50), percentile(r.ws_latency_ms, 95),
                percentile(r.ws_latency_ms, 99), r.ws_latency_ms.size());
    std::printf("http PATCH  -> frame  p50 %.1f ms  p95 %.1f ms  p99 %.1f ms  (n=%zu)\n",
                percentile(r.http_latency_ms, 50), percentile(r.http_latency_ms, 95),
                percentile(r.http_latency_ms, 99), r.http_latency_ms.size());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
