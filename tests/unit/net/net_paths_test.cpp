// Routes and static path resolution (no sockets): API paths and room variants, percent
// decoding, and no way out of the web root.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "net/routes.hpp"
#include "net/static_files.hpp"

namespace litstream::net {
namespace {

TEST(Routes, ApiPathsAndRooms) {
  EXPECT_EQ(route("/healthz").resource, Resource::Healthz);
  EXPECT_EQ(route("/api/params").resource, Resource::Params);
  EXPECT_EQ(route("/api/params").room, "default");
  const auto r = route("/api/rooms/lab-2/frame.jpg?t=1.5");
  EXPECT_EQ(r.resource, Resource::Frame);
  EXPECT_EQ(r.room, "lab-2");
  EXPECT_EQ(query_value(r.query, "t"), "1.5");
  EXPECT_EQ(route("/api/rooms/x/ws").resource, Resource::WebSocket);
  EXPECT_EQ(route("/api/rooms/x/stream.mjpg").resource, Resource::Mjpeg);
  EXPECT_EQ(route("/api/rooms/BAD/params").resource, Resource::BadRoom);
  EXPECT_EQ(route("/api/rooms/x/other").resource, Resource::NotFound);
  EXPECT_EQ(route("/api/rooms/x/viewers").resource, Resource::RoomViewers);
  EXPECT_EQ(route("/api/rooms/BAD/viewers").resource, Resource::BadRoom);
  EXPECT_EQ(route("/api/page.html").resource, Resource::SavedPage);
  EXPECT_EQ(route("/api/page.html").room, "default");
  EXPECT_EQ(route("/api/rooms/x/page.html?t=2").resource, Resource::SavedPage);
  EXPECT_EQ(route("/api/rooms").resource, Resource::RoomList);
  EXPECT_EQ(route("/api/unknown").resource, Resource::NotFound);
  EXPECT_EQ(route("/js/app.js").resource, Resource::Static);
  EXPECT_FALSE(query_value("a=1&b=2", "t"));
  EXPECT_EQ(query_value("a=1&t=2", "t"), "2");
}

TEST(Routes, PercentDecoding) {
  std::string out;
  EXPECT_TRUE(percent_decode("/a%20b%2E", out));
  EXPECT_EQ(out, "/a b.");
  EXPECT_FALSE(percent_decode("/a%00", out));
  EXPECT_FALSE(percent_decode("/a%2", out));
  EXPECT_FALSE(percent_decode("/a%zz", out));
}

TEST(StaticFiles, ResolvesInsideTheRootOnly) {
  namespace fs = std::filesystem;
  const fs::path base =
      fs::temp_directory_path() / ("litstream-static-" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "root" / "sub");
  std::ofstream(base / "root" / "index.html") << "i";
  std::ofstream(base / "root" / "sub" / "a.js") << "a";
  std::ofstream(base / "outside.txt") << "o";
  fs::create_symlink(base / "outside.txt", base / "root" / "escape.txt");
  fs::create_symlink(base, base / "root" / "up");
  const fs::path root = base / "root";
  EXPECT_EQ(resolve_static(root, "/").status, StaticStatus::Ok);
  EXPECT_EQ(resolve_static(root, "/").file.filename(), "index.html");
  EXPECT_EQ(resolve_static(root, "/sub/a.js").status, StaticStatus::Ok);
  EXPECT_EQ(resolve_static(root, "/sub%2fa.js").status, StaticStatus::Ok);
  EXPECT_EQ(resolve_static(root, "/../outside.txt").status, StaticStatus::BadRequest);
  EXPECT_EQ(resolve_static(root, "/%2e%2e/outside.txt").status, StaticStatus::BadRequest);
  EXPECT_EQ(resolve_static(root, "/sub/%2E%2E%2F%2e%2e%2Foutside.txt").status,
            StaticStatus::BadRequest);
  EXPECT_EQ(resolve_static(root, "/index.html%00").status, StaticStatus::BadRequest);
  EXPECT_EQ(resolve_static(root, "/escape.txt").status, StaticStatus::NotFound);
  EXPECT_EQ(resolve_static(root, "/up/outside.txt").status, StaticStatus::NotFound);
  EXPECT_EQ(resolve_static(root, "/missing").status, StaticStatus::NotFound);
  EXPECT_EQ(mime_type("x.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(mime_type("x.svg"), "image/svg+xml");
  EXPECT_EQ(mime_type("x.bin"), "application/octet-stream");
  fs::remove_all(base);
}

}  // namespace
}  // namespace litstream::net
