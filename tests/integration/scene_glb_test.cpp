// GET /api/scene.glb through a real server: a GLB of type model/gltf-binary, a strong ETag
// that If-None-Match turns into 304, the room-scoped path, and refusals of bad t and methods.
#include <gtest/gtest.h>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

TEST(ServerSceneGlb, IsAGlbWithAnETagThatRevalidates) {
  ServerProcess server;
  const auto a = http(server.port(), "GET", "/api/scene.glb?t=1.5");
  ASSERT_EQ(a.status, 200) << a.body;
  EXPECT_EQ(a.header("content-type"), "model/gltf-binary");
  EXPECT_EQ(a.header("cache-control"), "no-cache");
  EXPECT_EQ(a.header("x-litstream-time"), "1.500000");
  ASSERT_GE(a.body.size(), 20u);
  EXPECT_EQ(a.body.substr(0, 4), "glTF");
  const std::string etag = a.header("etag");
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(etag.front(), '"');  // strong

  const auto again =
      http(server.port(), "GET", "/api/scene.glb?t=1.5", "", {{"If-None-Match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  EXPECT_EQ(again.header("etag"), etag);
  const auto listed = http(server.port(), "GET", "/api/scene.glb?t=1.5", "",
                           {{"If-None-Match", "\"other\", W/" + etag}});
  EXPECT_EQ(listed.status, 304);

  // Another time moves the nodes: other bytes, another tag, and the old tag does not match.
  const auto later =
      http(server.port(), "GET", "/api/scene.glb?t=4", "", {{"If-None-Match", etag}});
  ASSERT_EQ(later.status, 200);
  EXPECT_NE(later.header("etag"), etag);
  EXPECT_NE(later.body, a.body);
}

TEST(ServerSceneGlb, RoomScopedFollowsTheRoomsParameters) {
  ServerProcess server;
  const auto patched =
      http(server.port(), "PATCH", "/api/rooms/glb-room/params", R"({"model":"torus"})",
           {{"Content-Type", "application/merge-patch+json"}});
  ASSERT_EQ(patched.status, 200) << patched.body;
  const auto room = http(server.port(), "GET", "/api/rooms/glb-room/scene.glb?t=1");
  ASSERT_EQ(room.status, 200);
  EXPECT_EQ(room.header("content-type"), "model/gltf-binary");
  EXPECT_NE(room.body.find("\"torus\""), std::string::npos);
  EXPECT_NE(room.body, http(server.port(), "GET", "/api/scene.glb?t=1").body);
}

TEST(ServerSceneGlb, RefusesBadTimeAndOtherMethods) {
  ServerProcess server;
  const auto nan = http(server.port(), "GET", "/api/scene.glb?t=nan");
  EXPECT_EQ(nan.status, 400);
  EXPECT_TRUE(nan.json().contains("error"));
  EXPECT_EQ(http(server.port(), "GET", "/api/scene.glb?t=soon").status, 400);
  const auto post = http(server.port(), "POST", "/api/scene.glb");
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.header("allow"), "GET");
  EXPECT_EQ(http(server.port(), "DELETE", "/api/rooms/x/scene.glb").status, 405);
  EXPECT_EQ(http(server.port(), "GET", "/api/rooms/NO/scene.glb").status, 400);
}

}  // namespace
}  // namespace litstream::itest
