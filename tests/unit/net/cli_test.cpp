// The litstream binary's command line: `--version`, and how `serve` takes the admin token: it
// still works, and neither /proc/PID/cmdline nor /proc/PID/environ shows it once the server
// listens (the command line wins over LITSTREAM_ADMIN_TOKEN); --trusted-proxy from the command
// line or LITSTREAM_TRUSTED_PROXY, and its bad values refused at start.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;

std::string proc_file(const ServerProcess& server, const char* name) {
  return file_text("/proc/" + std::to_string(server.pid()) + "/" + name);
}

// POST /api/rooms as the admin with `token`: 201 when it is the admin token.
int create_room(const ServerProcess& server, const std::string& name, const std::string& token) {
  const Headers headers{{"Content-Type", "application/json"}, {"Authorization", "Bearer " + token}};
  return http(server.port(), "POST", "/api/rooms", nlohmann::json{{"name", name}}.dump(), headers)
      .status;
}

TEST(CommandLine, VersionIsTheProjectVersion) {
  const std::string expected = "litstream " LITSTREAM_EXPECTED_VERSION "\n";
  EXPECT_EQ(run_command({LITSTREAM_BINARY, "--version"}), std::make_pair(0, expected));
  EXPECT_EQ(run_command({LITSTREAM_BINARY, "version"}), std::make_pair(0, expected));
  const auto [status, help] = run_command({LITSTREAM_BINARY, "--help"});
  EXPECT_EQ(status, 0);
  EXPECT_NE(help.find("--version"), std::string::npos) << help;
}

TEST(CommandLine, RenderThreadsOutOfRangeAreRefused) {
  for (const char* n : {"-1", "9"}) {
    const auto [status, out] =
        run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--render-threads", n});
    EXPECT_EQ(status, 2) << n << ": " << out;  // the reason goes to stderr
  }
}

TEST(CommandLine, PingIntervalOutOfRangeIsRefused) {
  for (const char* n : {"0", "-2", "3601", "nan"}) {
    const auto [status, out] =
        run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--ping-interval", n});
    EXPECT_EQ(status, 2) << n << ": " << out;
  }
}

TEST(CommandLine, DefaultRenderOtherThanServerBrowserOrAutoIsRefused) {
  for (const char* bad : {"gpu", "Server", "", "browser,server"}) {
    const auto [status, out] =
        run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--default-render", bad});
    EXPECT_EQ(status, 2) << "'" << bad << "': " << out;
  }
  const auto [status, out] = run_command(
      {"/usr/bin/env", "LITSTREAM_DEFAULT_RENDER=webgl", LITSTREAM_BINARY, "serve", "--port", "0"});
  EXPECT_EQ(status, 2) << "from the environment too: " << out;
  const auto [help_status, help] = run_command({LITSTREAM_BINARY, "serve", "--help"});
  EXPECT_EQ(help_status, 0);
  EXPECT_NE(help.find("--default-render"), std::string::npos) << help;
}

TEST(ServeAdminToken, CommandLineTokenWinsAndLeavesNoCopyInCmdlineOrEnviron) {
  const std::string cli = "cli-Token-7f3a9c-0123456789abcdef";
  const std::string env = "env-Token-51b2e8-fedcba9876543210";
  ServerProcess server({"--admin-token", cli}, {{"LITSTREAM_ADMIN_TOKEN", env}});
  const std::string cmdline = proc_file(server, "cmdline");
  const std::string environ_text = proc_file(server, "environ");
  ASSERT_NE(cmdline.find("--admin-token"), std::string::npos) << "cmdline was read";
  EXPECT_EQ(cmdline.find(cli), std::string::npos);
  ASSERT_NE(environ_text.find("LITSTREAM_ADMIN_TOKEN="), std::string::npos) << "environ was read";
  EXPECT_EQ(environ_text.find(env), std::string::npos);
  EXPECT_EQ(create_room(server, "with-env", env), 403);
  EXPECT_EQ(create_room(server, "with-cli", cli), 201);
}

TEST(ServeAdminToken, EqualsFormIsWipedToo) {
  const std::string cli = "short-Tok9";  // fits std::string's inline buffer
  ServerProcess server({"--admin-token=" + cli});
  const std::string cmdline = proc_file(server, "cmdline");
  ASSERT_NE(cmdline.find("--admin-token="), std::string::npos) << "cmdline was read";
  EXPECT_EQ(cmdline.find(cli), std::string::npos);
  EXPECT_EQ(create_room(server, "teacher", cli), 201);
}

TEST(ServeAdminToken, FromTheEnvironment) {
  const std::string env = "env-only-Token-3c3c3c3c3c3c3c3c";
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", env}});
  EXPECT_EQ(proc_file(server, "environ").find(env), std::string::npos);
  EXPECT_EQ(create_room(server, "teacher", "wrong"), 403);
  EXPECT_EQ(create_room(server, "teacher", env), 201);
}

TEST(ServeAdminToken, EmptyTokenIsRefused) {
  const auto [status, out] =
      run_command({LITSTREAM_BINARY, "serve", "--port", "0", "--admin-token="});
  EXPECT_EQ(status, 2) << out;
}

// `litstream serve` with `args` and `env` ("NAME=value ..." for sh): its exit status and
// everything it printed.
std::pair<int, std::string> serve_output(const std::string& env, const std::string& args) {
  return run_command(
      {"/bin/sh", "-c",
       env + " exec '" LITSTREAM_BINARY "' serve --port 0 " + args + " 2>&1 </dev/null"});
}

TEST(ServeTrustedProxy, BadValuesAreRefusedAtStart) {
  for (const std::string& bad : {std::string("10.0.0.0/33"), std::string("fd00::/129"),
                                 std::string("proxy.local"), std::string("10.0.0.0/8/8")}) {
    const auto [status, out] = serve_output("", "--trusted-proxy '" + bad + "'");
    EXPECT_EQ(status, 2) << bad << ": " << out;
    EXPECT_NE(out.find("--trusted-proxy '" + bad + "'"), std::string::npos) << out;
  }
  const auto [env_status, env_out] =
      serve_output("LITSTREAM_TRUSTED_PROXY='10.0.0.0/8, 300.1.1.1'", "");
  EXPECT_EQ(env_status, 2) << env_out;
  EXPECT_NE(env_out.find("'300.1.1.1'"), std::string::npos) << env_out;
  const auto [header_status, header_out] = serve_output("", "--proxy-header x-real-ip");
  EXPECT_EQ(header_status, 2) << header_out;
  EXPECT_NE(header_out.find("x-forwarded-for or forwarded"), std::string::npos) << header_out;
}

// Whether `server` reads the forwarded header of a request from 127.0.0.1: an unreadable one
// is counted only from a trusted proxy.
bool trusts_the_test_client(const ServerProcess& server) {
  EXPECT_EQ(http(server.port(), "GET", "/healthz", "", {{"X-Forwarded-For", "junk"}}).status, 200);
  return metric(http(server.port(), "GET", "/metrics").body,
                "litstream_proxy_header_unreadable_total") == 1.0;
}

TEST(ServeTrustedProxy, FromTheCommandLineOrTheEnvironment) {
  EXPECT_FALSE(trusts_the_test_client(ServerProcess()));
  EXPECT_FALSE(trusts_the_test_client(ServerProcess({"--trusted-proxy", "10.0.0.0/8"})));
  EXPECT_TRUE(trusts_the_test_client(
      ServerProcess({"--trusted-proxy", "10.0.0.0/8", "--trusted-proxy", "127.0.0.0/8"})));
  EXPECT_TRUE(trusts_the_test_client(
      ServerProcess({}, {{"LITSTREAM_TRUSTED_PROXY", "fd00::/8, 127.0.0.1"}})));
  EXPECT_FALSE(trusts_the_test_client(ServerProcess({}, {{"LITSTREAM_TRUSTED_PROXY", ""}})))
      << "empty: no proxy (compose passes the variable through unset)";
}

}  // namespace
}  // namespace litstream::itest
