// litstream serve: options (command line and LITSTREAM_* environment variables) -> net::serve.
#include <strings.h>  // explicit_bzero
#include <unistd.h>   // environ

#include <algorithm>
#include <boost/program_options.hpp>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "cli/option_list.hpp"
#include "cli/read_options.hpp"
#include "net/server.hpp"
#include "net/server_state.hpp"
#include "stream/token.hpp"

namespace litstream::cli {

namespace po = boost::program_options;

namespace {

// Overwrites a secret where it lies; explicit_bzero, unlike std::fill or memset, is not
// dropped as a dead store when the memory is freed right after.
void wipe(char* s, std::size_t n) { explicit_bzero(s, n); }
void wipe(std::string& s) {
  wipe(s.data(), s.size());
  s.clear();
}

constexpr char kTokenVariable[] = "LITSTREAM_ADMIN_TOKEN";

// Takes LITSTREAM_ADMIN_TOKEN out of the environment into `token` (false when it is not set):
// its bytes in the environment block are overwritten (so /proc/PID/environ no longer shows
// it) and the variable is unset, before Boost's parse_environment copies every variable.
// Nothing reads it again and the server starts no child processes. Called while this is the
// only thread: the environment is not thread-safe.
bool take_environment_token(std::string& token) {
  const std::size_t len = std::strlen(kTokenVariable);
  bool found = false;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, kTokenVariable, len) != 0 || (*e)[len] != '=') continue;
    char* value = *e + len + 1;
    const std::size_t n = std::strlen(value);
    if (!found) token.assign(value, n);  // the first, as getenv would
    found = true;
    wipe(value, n);
  }
  if (found) unsetenv(kTokenVariable);
  return found;
}

// Overwrites the copies of --admin-token's value that the command line parse left: in the
// parsed options and in argv itself (then /proc/PID/cmdline shows NULs in its place).
void wipe_command_line_token(po::parsed_options& parsed, int argc, char** argv) {
  for (auto& o : parsed.options) {
    if (o.string_key != "admin-token") continue;
    // "--admin-token=T" or "--admin-token" "T" (an abbreviated name too): the value is in
    // the last of the option's tokens, after its '=' where it has one.
    if (!o.original_tokens.empty() && !o.value.empty()) {
      const std::string& last = o.original_tokens.back();
      const std::size_t from = last == o.value.front() ? 0 : last.find('=') + 1;
      for (int i = 1; i < argc; ++i)
        if (last == argv[i]) wipe(argv[i] + from, last.size() - from);
    }
    for (auto& t : o.original_tokens) wipe(t);
    for (auto& v : o.value) wipe(v);
  }
}

// Parses the command line, then the LITSTREAM_* environment (the command line wins), into the
// variables `desc` binds. The admin token is bound to none: it is hashed into `admin`, and
// every copy of it (the environment's, argv, the parsed options, the string in the
// variables_map) is wiped before this returns. Nothing to go on, else the exit code.
std::optional<int> parse_options(const po::options_description& desc, int argc, char** argv,
                                 std::optional<stream::TokenHash>& admin) {
  std::string env_token;
  const bool token_from_env = take_environment_token(env_token);
  po::variables_map vm;
  po::parsed_options command_line(&desc);
  struct Wiper {
    std::string& env_token;
    po::parsed_options& command_line;
    po::variables_map& vm;
    int argc;
    char** argv;
    ~Wiper() {
      wipe(env_token);
      wipe_command_line_token(command_line, argc, argv);
      if (auto it = vm.find("admin-token"); it != vm.end())
        if (auto* s = boost::any_cast<std::string>(&it->second.value())) wipe(*s);
    }
  } wiper{env_token, command_line, vm, argc, argv};
  const auto parsed = read_options("serve", desc, vm, [&] {
    command_line = po::parse_command_line(argc, argv, desc);
    po::store(command_line, vm);
    po::store(po::parse_environment(desc,
                                    [&desc](const std::string& env) -> std::string {
                                      static constexpr std::string_view prefix = "LITSTREAM_";
                                      if (!env.starts_with(prefix)) return {};
                                      std::string name = env.substr(prefix.size());
                                      for (char& c : name)
                                        c = c == '_' ? '-' : static_cast<char>(std::tolower(c));
                                      if (name == "help") return {};
                                      return desc.find_nothrow(name, false) ? name : std::string{};
                                    }),
              vm);
  });
  if (parsed) return *parsed;
  const std::string* token = vm.count("admin-token") ? &vm["admin-token"].as<std::string>()
                             : token_from_env        ? &env_token
                                                     : nullptr;
  if (token) {
    if (token->empty()) {
      std::cerr << "litstream serve: --admin-token must not be empty\n";
      return 2;
    }
    admin = stream::hash_token(*token);
  }
  return std::nullopt;
}

// The numeric options' ranges: exit status 2 and what is wrong, or nothing.
std::optional<int> out_of_range(const net::ServeConfig& cfg, int port) {
  if (port < 0 || port > 65535) {
    std::cerr << "litstream serve: --port must be 0..65535, got " << port << "\n";
    return 2;
  }
  if (cfg.render_threads < 0 || cfg.render_threads > 8) {
    std::cerr << "litstream serve: --render-threads must be 0 (pick) to 8, got "
              << cfg.render_threads << "\n";
    return 2;
  }
  if (cfg.io_threads < 1 || cfg.encoder_threads < 1 || cfg.max_rooms < 1 || cfg.max_fps < 1) {
    std::cerr
        << "litstream serve: --threads, --encoders, --max-rooms and --max-fps must be at least 1\n";
    return 2;
  }
  if (cfg.frame_budget < 0.0 || !(cfg.frame_budget < 1e6)) {
    std::cerr << "litstream serve: --frame-budget must be 0 (none) or a positive number of frames "
                 "per second\n";
    return 2;
  }
  if (!(cfg.patch_rate >= 0.0 && cfg.patch_rate < 1e6)) {
    std::cerr
        << "litstream serve: --patch-rate must be 0 (no limit) or a positive number a second\n";
    return 2;
  }
  return std::nullopt;
}

// --proxy-header's value (either case); throws std::invalid_argument for anything else.
net::ProxyHeader proxy_header_named(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "x-forwarded-for") return net::ProxyHeader::XForwardedFor;
  if (lower == "forwarded") return net::ProxyHeader::Forwarded;
  throw std::invalid_argument("--proxy-header must be x-forwarded-for or forwarded, got '" + name +
                              "'");
}

// What the options give as they were typed, before finish_config checks them.
struct ServeArgs {
  std::string web_root, shaders, textures, state_dir, default_render;
  std::vector<std::string> allow_origin;
  std::vector<std::string> trusted_proxy;
  std::string proxy_header = "x-forwarded-for";
  int port = 8080;
  double ping_interval_s = 2.0;
};

// The options of `litstream serve`, each into `cfg` or `a`.
void add_serve_options(po::options_description& desc, net::ServeConfig& cfg, ServeArgs& a) {
  const auto data = default_data_dir();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  desc.add_options()("help,h", "show this help")("host",
                                                 po::value(&cfg.host)->default_value("127.0.0.1"),
                                                 "address to listen on (0.0.0.0 for all)")(
      "port", po::value(&a.port)->default_value(8080), "TCP port; 0 picks a free one")(
      "threads", po::value(&cfg.io_threads)->default_value(std::min(cores, 4)), "I/O threads")(
      "encoders", po::value(&cfg.encoder_threads)->default_value(std::min(cores, 4)),
      "JPEG encoder threads")("render-threads", po::value(&cfg.render_threads)->default_value(0),
                              "render threads (0: 2 on llvmpipe with two cores or more, else 1)")(
      "web-root", po::value(&a.web_root)->default_value((data / "web_client").string()),
      "folder served at /")("shaders",
                            po::value(&a.shaders)->default_value((data / "shaders").string()),
                            "GLSL ES 3.00 shader folder")(
      "textures", po::value(&a.textures)->default_value((data / "textures").string()),
      "texture folder (*.jpg)")("max-rooms",
                                po::value(&cfg.max_rooms)->default_value(cfg.max_rooms),
                                "rooms, \"default\" included")(
      "max-viewers", po::value(&cfg.max_viewers)->default_value(cfg.max_viewers),
      "WebSocket + MJPEG viewers, all rooms")("max-fps",
                                              po::value(&cfg.max_fps)->default_value(cfg.max_fps),
                                              "highest stream.fps a client may ask for")(
      "max-viewers-per-room", po::value(&cfg.max_viewers_per_room)->default_value(0),
      "viewers of one room (0: only --max-viewers)")(
      "frame-budget", po::value(&cfg.frame_budget)->default_value(0.0),
      "rendered frames per second, all rooms together, shared fairly (0: no limit)")(
      "default-render", po::value(&a.default_render)->default_value("server"),
      "who draws a class until its teacher switches it (POST /api/class/render): server "
      "(JPEG frames, as before), browser (the pages draw with WebGL 2) or auto (the browser "
      "where the page can, the server otherwise)")(
      "admin-token", po::value<std::string>(),
      "admin mode: creating/deleting rooms needs Authorization: Bearer TOKEN, unknown rooms are "
      "404; the admin may change every room (prefer LITSTREAM_ADMIN_TOKEN: a command line is "
      "visible to other users)")("state-dir", po::value(&a.state_dir),
                                 "save rooms and their parameters in DIR/rooms.json and load them "
                                 "at start (no persistence when unset)")(
      "http-timeout", po::value(&cfg.http_idle_timeout_s)->default_value(cfg.http_idle_timeout_s),
      "seconds an idle HTTP connection stays open")(
      "allow-origin", po::value(&a.allow_origin)->composing(),
      "a web page origin (https://host[:port]) besides the server's own that may change parameters "
      "and rooms and open the WebSocket from a browser; repeat it or separate with commas; 'null' "
      "for file:// pages, '*' for any page")(
      "patch-rate", po::value(&cfg.patch_rate)->default_value(cfg.patch_rate),
      "WebSocket messages, or REST changes, one connection may send a second (bursts up to as "
      "many); beyond it they are refused (0: no limit)")(
      "trusted-proxy", po::value(&a.trusted_proxy)->composing(),
      "a reverse proxy's address or range (10.0.0.0/8, fd00::/8, 192.0.2.7): a request from it "
      "names its client in --proxy-header, and the auth throttle, --patch-rate and the log count "
      "that client; repeat it or separate with commas (none: every peer is the client)")(
      "proxy-header", po::value(&a.proxy_header)->default_value(a.proxy_header),
      "the header the trusted proxies name the client in: x-forwarded-for, or forwarded (RFC "
      "7239); the other one is ignored, as the proxy passes it on from the client unchecked")(
      "ping-interval", po::value(&a.ping_interval_s)->default_value(2.0),
      "seconds between pings to a WebSocket viewer (its round-trip time); one that misses 3 "
      "pongs in a row is closed");
}

// Checks what only the options' text tells and completes `cfg`: an exit status on a bad value.
std::optional<int> finish_config(net::ServeConfig& cfg, const ServeArgs& a) {
  if (!(a.ping_interval_s >= 0.1 && a.ping_interval_s <= 3600.0)) {
    std::cerr << "litstream serve: --ping-interval must be 0.1 to 3600 seconds\n";
    return 2;
  }
  cfg.ping_interval = std::chrono::milliseconds(std::llround(a.ping_interval_s * 1000.0));
  try {
    cfg.origins = net::OriginPolicy(split_list(a.allow_origin));
    cfg.trusted_proxies =
        net::TrustedProxies(split_list(a.trusted_proxy), proxy_header_named(a.proxy_header));
  } catch (const std::invalid_argument& e) {
    std::cerr << "litstream serve: " << e.what() << "\n";
    return 2;
  }
  if (const auto render = stream::parse_render_choice(a.default_render)) {
    cfg.default_render = *render;
  } else {
    std::cerr << "litstream serve: --default-render must be server, browser or auto, got '"
              << a.default_render << "'\n";
    return 2;
  }
  cfg.state_dir = a.state_dir;
  cfg.port = static_cast<std::uint16_t>(a.port);
  cfg.web_root = a.web_root;
  cfg.shader_dir = a.shaders;
  cfg.texture_dir = a.textures;
  return std::nullopt;
}

}  // namespace

int run_serve(int argc, char** argv) {
  net::ServeConfig cfg;
  ServeArgs args;
  po::options_description desc(
      "litstream serve: stream the lit, animated scene over HTTP and WebSocket.\n"
      "Every option can also come from an environment variable: --max-rooms from\n"
      "LITSTREAM_MAX_ROOMS, and so on (the command line wins).\nOptions");
  add_serve_options(desc, cfg, args);
  if (auto exit_code = parse_options(desc, argc, argv, cfg.admin_token)) return *exit_code;
  if (auto exit_code = out_of_range(cfg, args.port)) return *exit_code;
  if (auto exit_code = finish_config(cfg, args)) return *exit_code;
  return net::serve(cfg);
}

}  // namespace litstream::cli
