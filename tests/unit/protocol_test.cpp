// The WebSocket messages: each has its "type" first and the keys the documentation lists, in
// the same order. docs/api.md shows every message as its key skeleton, so the two cannot drift.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "protocol/messages.hpp"

namespace litstream::protocol {
namespace {

// {"type":"frame","seq":…,"version":…}: the message's keys with "…" for every value but type.
template <typename Message>
std::string skeleton(const Message& m) {
  const Json j = m;
  std::string out = "{";
  for (const auto& [key, value] : j.items()) {
    if (out.size() > 1) out += ",";
    out += "\"" + key + "\":" + (key == "type" ? value.dump() : "…");
  }
  return out + "}";
}

std::string doc(const char* name) {
  std::ifstream in(std::filesystem::path(LITSTREAM_SOURCE_DIR) / "docs" / name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Protocol, EveryMessageStartsWithItsType) {
  EXPECT_TRUE(wire_text(FrameMessage{}).starts_with(R"({"type":"frame",)"));
  EXPECT_TRUE(wire_text(ParamsMessage{}).starts_with(R"({"type":"params",)"));
  EXPECT_TRUE(wire_text(StatsMessage{}).starts_with(R"({"type":"stats",)"));
  EXPECT_TRUE(wire_text(ErrorMessage{}).starts_with(R"({"type":"error",)"));
  EXPECT_TRUE(wire_text(AuthReply{}).starts_with(R"({"type":"auth",)"));
  EXPECT_TRUE(wire_text(StateMessage{}).starts_with(R"({"type":"state",)"));
  EXPECT_TRUE(wire_text(ViewReply{}).starts_with(R"({"type":"view",)"));
  EXPECT_TRUE(wire_text(ClassMessage{}).starts_with(R"({"type":"class",)"));
}

TEST(Protocol, TheClassMessageSaysNullForNoSpotlight) {
  const Json none = Json::parse(wire_text(ClassMessage{true, ""}));
  EXPECT_EQ(none["locked"], true);
  EXPECT_TRUE(none["spotlight"].is_null());
  EXPECT_EQ(Json::parse(wire_text(ClassMessage{false, "p-07"}))["spotlight"], "p-07");
  AuthReply slowed;
  slowed.retry_after_ms = 1500;
  EXPECT_EQ(Json::parse(wire_text(slowed))["retry_after_ms"], 1500);
  EXPECT_FALSE(Json::parse(wire_text(AuthReply{})).contains("retry_after_ms"));
}

TEST(Protocol, ValuesAreThoseGiven) {
  const Json frame = Json::parse(wire_text(FrameMessage{7, 3, 1.25, 640, 480, 35000}));
  EXPECT_EQ(frame["seq"], 7);
  EXPECT_EQ(frame["version"], 3);
  EXPECT_EQ(frame["time"], 1.25);
  EXPECT_EQ(frame["width"], 640);
  EXPECT_EQ(frame["height"], 480);
  EXPECT_EQ(frame["bytes"], 35000);
  const Json stats = Json::parse(wire_text(StatsMessage{29.96, 1000, 2, "r", 30.04, 5, 1}));
  EXPECT_EQ(stats["fps"], 30.0);  // one decimal
  EXPECT_EQ(stats["room_fps"], 30.0);
  EXPECT_EQ(stats["room"], "r");
  const Json params = Json::parse(wire_text(ParamsMessage{4, Json{{"shading", "vertex"}}}));
  EXPECT_EQ(params["params"]["shading"], "vertex");
}

TEST(Protocol, ErrorsQuoteInvalidUtf8WithoutThrowing) {
  const std::string text = wire_text(ErrorMessage{"bad \xff byte", "/x", std::nullopt});
  EXPECT_NE(text.find("bad"), std::string::npos);
  EXPECT_EQ(Json::parse(text)["path"], "/x");
  EXPECT_FALSE(Json::parse(text).contains("retry_after_ms"));
  EXPECT_EQ(Json::parse(wire_text(ErrorMessage{"slow", "", 250}))["retry_after_ms"], 250);
}

TEST(Protocol, TheApiDocumentShowsEveryMessageAsItIs) {
  const std::string api = doc("api.md");
  ASSERT_FALSE(api.empty()) << "docs/api.md is missing";
  for (const std::string& s :
       {skeleton(FrameMessage{}), skeleton(ParamsMessage{}), skeleton(StatsMessage{}),
        skeleton(ErrorMessage{}), skeleton(ErrorMessage{"", "", 1}), skeleton(AuthReply{}),
        skeleton(AuthReply{false, 1}), skeleton(ViewReply{}), skeleton(ClassMessage{})}) {
    EXPECT_NE(api.find(s), std::string::npos) << "docs/api.md does not show " << s;
  }
  for (const auto type : {kParamsRequest, kAuthRequest, kViewRequest})
    EXPECT_NE(api.find("{\"type\":\"" + std::string(type) + "\""), std::string::npos) << type;
  // The frame state's JSON form, and one of its draws, in docs/browser-rendering.md.
  const std::string browser = doc("browser-rendering.md");
  EXPECT_NE(browser.find(skeleton(StateMessage{})), std::string::npos)
      << "docs/browser-rendering.md does not show " << skeleton(StateMessage{});
  EXPECT_NE(browser.find(skeleton(StateDraw{})), std::string::npos)
      << "docs/browser-rendering.md does not show " << skeleton(StateDraw{});
}

}  // namespace
}  // namespace litstream::protocol
