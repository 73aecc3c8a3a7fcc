// The saved page through a real server (docs/api.md, "A room as one page"): GET
// /api/rooms/{room}/page.html is one HTML file with nothing to load from anywhere, holding the
// room's own shader after a PUT, its parameters, scene.glb, texture and the page's render
// modules as they are in the web root; ?t= freezes it; read like frame.png; 404 for a room
// that is not there. That it draws what frame.png shows is e2e.save_page's (Chromium).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

using Headers = std::vector<std::pair<std::string, std::string>>;
using nlohmann::json;

const Headers kJson{{"Content-Type", "application/json"}};
const std::string kAdmin = "teacher-Admin-77c1d0";

// Toon shading, as a student might hand it in.
const std::string kToon =
    "precision highp float;\n"
    "uniform vec3 uLightPosition;\n"
    "uniform vec3 uAmbientLightColor;\n"
    "uniform vec3 uDiffuseLightColor;\n"
    "uniform vec3 uAmbientReflection;\n"
    "uniform vec3 uDiffuseReflection;\n"
    "// toon shading: the diffuse light in three bands </script> <!-- not the end\n"
    "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n"
    "  vec3 toLight = normalize(uLightPosition - positionEye);\n"
    "  float band = floor(max(dot(normalEye, toLight), 0.0) * 3.0) / 3.0;\n"
    "  return uAmbientLightColor * uAmbientReflection + uDiffuseLightColor * uDiffuseReflection "
    "* band;\n"
    "}\n";

std::string source_file(const std::string& path) {
  std::ifstream in(std::string(LITSTREAM_SOURCE_DIR) + "/" + path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The JSON the page carries in <script type="application/json" id="litstream-page">.
json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"litstream-page\">";
  const auto start = html.find(open);
  const auto end = html.find("</script>", start);
  if (start == std::string::npos || end == std::string::npos) {
    ADD_FAILURE() << "no data script in the page";
    return json::object();
  }
  return json::parse(html.substr(start + open.size(), end - start - open.size()));
}

// Each place `body` names another site: "http:", "https:", or src= / href= with "//"
// (std::regex is far too slow for megabytes, so by hand). Case-insensitive.
std::vector<std::string> external_urls(const std::string& body) {
  std::string lower(body.size(), '\0');
  std::transform(body.begin(), body.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  std::vector<std::string> found;
  const auto around = [&](std::size_t at) { return body.substr(at, 60); };
  for (const std::string scheme : {"http:", "https:"})
    for (auto at = lower.find(scheme); at != std::string::npos; at = lower.find(scheme, at + 1))
      found.push_back(around(at));
  for (const std::string attr : {"src", "href"}) {
    for (auto at = lower.find(attr); at != std::string::npos; at = lower.find(attr, at + 1)) {
      auto p = at + attr.size();
      const auto skip = [&] {
        while (p < lower.size() && std::isspace(static_cast<unsigned char>(lower[p]))) ++p;
      };
      skip();
      if (p >= lower.size() || lower[p] != '=') continue;
      ++p;
      skip();
      if (p < lower.size() && (lower[p] == '"' || lower[p] == '\'')) ++p;
      skip();
      if (lower.compare(p, 2, "//") == 0) found.push_back(around(at));
    }
  }
  return found;
}

TEST(SavedPage, IsOneFileWithTheRoomsOwnShaderAndNothingToLoad) {
  ServerProcess server;
  const auto port = server.port();
  const auto put =
      http(port, "PUT", "/api/rooms/alice/shader", json{{"lighting", kToon}}.dump(), kJson);
  ASSERT_EQ(put.status, 200) << put.body;
  const int version = put.json()["version"];

  const auto r = http(port, "GET", "/api/rooms/alice/page.html");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.header("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(r.header("content-disposition"),
            "attachment; filename=\"litstream-alice-v" + std::to_string(version) + ".html\"");
  // All of scene.glb (every mesh) and the texture, base64: a few MB, not tens.
  EXPECT_GT(r.body.size(), 200'000u);
  EXPECT_LT(r.body.size(), 8'000'000u);
  EXPECT_NE(r.body.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(r.body.find("<title>litstream — alice — shader v" + std::to_string(version) + " (own)"),
            std::string::npos);
  // Nothing from elsewhere: no http: or https: anywhere, no src= or href= to "//host".
  EXPECT_EQ(external_urls(r.body), std::vector<std::string>{});
  EXPECT_EQ(external_urls("<img SRC = '//cdn.example/x.png'> or http://x").size(), 2u)
      << "the scan finds what it looks for";
  // The student's text as PUT, its "</script>" unable to end the data script early.
  EXPECT_NE(r.body.find("// toon shading: the diffuse light in three bands"), std::string::npos);
  EXPECT_EQ(r.body.find("</script> <!--"), std::string::npos);
  const json data = page_data(r.body);
  EXPECT_EQ(data["shader"]["lighting"]["source"], kToon);
  EXPECT_EQ(data["shader"]["lighting"]["origin"], "room");
  EXPECT_EQ(data["shader"]["deform"]["origin"], "lecture");
  EXPECT_EQ(data["shader"]["deform"]["source"], source_file("shaders/deform.glsl"));
  EXPECT_EQ(data["shader"]["version"], version);
  EXPECT_EQ(data["shaders"]["scene.vert"], source_file("shaders/scene.vert"));
  EXPECT_EQ(data["room"], "alice");
  EXPECT_TRUE(data["frozen_time"].is_null());
  EXPECT_EQ(data["params"]["model"], "spiral");
  EXPECT_TRUE(
      data["scene_glb"].get<std::string>().starts_with("data:model/gltf-binary;base64,Z2xURg"));
  EXPECT_TRUE(data["texture"]["url"].get<std::string>().starts_with("data:image/"));
  // The page's own render modules, as the web root has them now, and what they import.
  EXPECT_EQ(data["entry"], "js/saved-page/main.js");
  for (const std::string path : {"js/saved-page/main.js", "js/render/browser-renderer.js",
                                 "js/render/scene-layout.js", "js/render/glb.js", "js/i18n.js"})
    EXPECT_EQ(data["modules"][path], source_file("web_client/" + path)) << path;
  EXPECT_FALSE(data["modules"].contains("js/main.js")) << "only what the saved page imports";
}

TEST(SavedPage, DefaultRoomFrozenTimeAndBadRequests) {
  ServerProcess server;
  const auto port = server.port();
  const auto r = http(port, "GET", "/api/page.html?t=2.5");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.header("content-disposition"), "attachment; filename=\"litstream-default-v1.html\"");
  const json data = page_data(r.body);
  EXPECT_EQ(data["frozen_time"], 2.5);
  EXPECT_EQ(data["time"], 2.5);
  EXPECT_EQ(data["shader"]["lighting"]["origin"], "lecture");
  EXPECT_NE(r.body.find("(the lecture's)"), std::string::npos);

  EXPECT_EQ(http(port, "GET", "/api/page.html?t=soon").status, 400);
  EXPECT_EQ(http(port, "POST", "/api/page.html", "{}", kJson).status, 405);
  EXPECT_EQ(http(port, "GET", "/api/rooms/Bad_Name/page.html").status, 400);
}

TEST(SavedPage, ReadLikeFramePngAnd404ForARoomThatIsNotThere) {
  ServerProcess server({}, {{"LITSTREAM_ADMIN_TOKEN", kAdmin}});
  const auto port = server.port();
  Headers admin = kJson;
  admin.emplace_back("Authorization", "Bearer " + kAdmin);
  ASSERT_EQ(http(port, "POST", "/api/rooms", json{{"name", "bob"}, {"token", "bobs-token"}}.dump(),
                 admin)
                .status,
            201);
  // A protected room reads without its token, as frame.png does.
  EXPECT_EQ(http(port, "GET", "/api/rooms/bob/frame.png").status, 200);
  EXPECT_EQ(http(port, "GET", "/api/rooms/bob/page.html").status, 200);
  const auto missing = http(port, "GET", "/api/rooms/nobody/page.html");
  EXPECT_EQ(missing.status, 404) << missing.body;
  EXPECT_EQ(http(port, "GET", "/api/rooms/nobody/frame.png").status, 404);
}

}  // namespace
}  // namespace litstream::itest
