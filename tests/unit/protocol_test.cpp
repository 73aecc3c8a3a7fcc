// The WebSocket messages, both ways: each has its "type" first and the keys the documentation
// lists, in the same order (docs/api.md shows every message as its key skeleton, so the two
// cannot drift); what clients send is built as the server reads it, and refused with what is
// wrong and where.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "protocol/message_types.hpp"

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

// {"type":"tile","room","width",...}: the message's keys, as docs/classroom.md lists them.
template <typename Message>
std::string key_list(const Message& m) {
  const Json j = m;
  std::string out = "{";
  for (const auto& [key, value] : j.items())
    out += (out.size() > 1 ? ",\"" : "\"") + key + "\"" + (key == "type" ? ":" + value.dump() : "");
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
  EXPECT_TRUE(wire_text(RoomsMessage{Json::object()}).starts_with(R"({"type":"rooms")"));
  EXPECT_TRUE(wire_text(TileMessage{}).starts_with(R"({"type":"tile",)"));
  EXPECT_TRUE(wire_text(ParamsRequest{}).starts_with(R"({"type":"params",)"));
  EXPECT_TRUE(wire_text(AuthRequest{}).starts_with(R"({"type":"auth",)"));
  EXPECT_TRUE(wire_text(ViewRequest{}).starts_with(R"({"type":"view",)"));
  EXPECT_TRUE(has_type(wire_text(FrameMessage{}), FrameMessage::kType));
  EXPECT_FALSE(has_type(wire_text(FrameMessage{}), "fram")) << "the whole name";
  EXPECT_FALSE(has_type(R"({"seq":1,"type":"frame"})", "frame")) << "only from the start";
}

TEST(Protocol, EachTypeIsListedOnceEachWay) {
  const std::set<std::string_view> server(kServerMessageTypes.begin(), kServerMessageTypes.end());
  const std::set<std::string_view> client(kClientMessageTypes.begin(), kClientMessageTypes.end());
  EXPECT_EQ(server.size(), kServerMessageTypes.size());
  EXPECT_EQ(client.size(), kClientMessageTypes.size());
  for (const auto type : {"frame", "params", "shader", "stats", "error", "auth", "class", "state",
                          "view", "rooms", "tile"})
    EXPECT_TRUE(server.contains(type)) << type;
  EXPECT_EQ(client, (std::set<std::string_view>{"params", "auth", "view", "shader"}));
}

TEST(Protocol, TheTeachersGridGetsTheListingAfterItsTypeAndEachTileAsDocumented) {
  const Json listing{{"rooms", Json::array()}, {"max_rooms", 64}, {"spotlight", nullptr}};
  EXPECT_EQ(wire_text(RoomsMessage{listing}),
            R"({"type":"rooms","rooms":[],"max_rooms":64,"spotlight":null})");
  EXPECT_EQ(wire_text(TileMessage{"p-01", 160, 120, 4, 1.5, 900}),
            R"({"type":"tile","room":"p-01","width":160,"height":120,"version":4,"time":1.5,)"
            R"("bytes":900})");
}

TEST(Protocol, ClientMessagesAreBuiltAsTheServerReadsThem) {
  EXPECT_EQ(wire_text(ParamsRequest{nlohmann::json{{"shading", "fragment"}}}),
            R"({"type":"params","patch":{"shading":"fragment"}})");
  EXPECT_EQ(wire_text(AuthRequest{"s3cret"}), R"({"type":"auth","token":"s3cret"})");
  EXPECT_EQ(wire_text(ViewRequest{Renderer::Browser, std::nullopt}),
            R"({"type":"view","render":"browser"})");
  EXPECT_EQ(wire_text(ViewRequest{Renderer::Browser, StateFormat::Json}),
            R"({"type":"view","render":"browser","format":"json"})");
  EXPECT_EQ(wire_text(ViewRequest{}), R"({"type":"view","render":"server"})");

  const auto read = [](const auto& m) { return nlohmann::json::parse(wire_text(m)); };
  const auto patch = std::get<ParamsRequest>(parse_params_request(read(ParamsRequest{{{"a", 1}}})));
  EXPECT_EQ(patch.patch, (nlohmann::json{{"a", 1}}));
  EXPECT_EQ(std::get<AuthRequest>(parse_auth_request(read(AuthRequest{"t"}))).token, "t");
  for (const ViewRequest& v :
       {ViewRequest{Renderer::Server, std::nullopt}, ViewRequest{Renderer::Browser, std::nullopt},
        ViewRequest{Renderer::Browser, StateFormat::Binary},
        ViewRequest{Renderer::Browser, StateFormat::Json}}) {
    const auto back = std::get<ViewRequest>(parse_view_request(read(v)));
    EXPECT_EQ(back.render, v.render);
    EXPECT_EQ(back.format, v.format);
  }
  ShaderRequest shader;
  shader.lighting = std::optional<std::string>("vec3 lightWeighting(vec3 p, vec3 n);");
  shader.deform = std::optional<std::string>();
  EXPECT_EQ(wire_text(shader),
            R"({"type":"shader","lighting":"vec3 lightWeighting(vec3 p, vec3 n);","deform":null})");
  const auto back = std::get<ShaderRequest>(parse_shader_request(read(shader)));
  EXPECT_EQ(back.lighting, shader.lighting);
  EXPECT_EQ(back.deform, shader.deform);
  // PUT's body: the same without "type"; the type is then an unknown field.
  EXPECT_TRUE(std::holds_alternative<ShaderRequest>(
      parse_shader_request(nlohmann::json{{"deform", "x"}}, false)));
  EXPECT_EQ(std::get<MessageError>(parse_shader_request(read(shader), false)).path, "/type");
  EXPECT_EQ(
      std::get<MessageError>(parse_shader_request(nlohmann::json{{"type", "shader"}})).message,
      "give \"lighting\", \"deform\" or both");
  EXPECT_EQ(std::get<MessageError>(parse_shader_request(nlohmann::json{{"lighting", 3}})).path,
            "/lighting");
}

// What the server answers to a malformed client message: these texts and paths are what
// clients and the integration tests see (tests/integration/hostile_input_test.cpp).
TEST(Protocol, AClientMessageIsRefusedWithWhatIsWrongAndWhere) {
  const auto error = [](const auto& parsed) { return std::get<MessageError>(parsed); };
  const auto msg = [](const char* text) { return nlohmann::json::parse(text); };
  struct Case {
    MessageError got;
    std::string message, path;
  };
  for (const auto& [got, message, path] : {
           Case{error(parse_params_request(msg(R"({"type":"params"})"))),
                R"(a params message needs a "patch" (JSON merge patch))", "/patch"},
           Case{error(parse_auth_request(msg(R"({"type":"auth"})"))),
                R"(an auth message needs a string "token")", "/token"},
           Case{error(parse_auth_request(msg(R"({"type":"auth","token":4821})"))),
                R"(an auth message needs a string "token")", "/token"},
           Case{error(parse_view_request(msg(R"({"type":"view"})"))),
                R"(a view message needs "render": "browser" or "server")", "/render"},
           Case{error(parse_view_request(msg(R"({"type":"view","render":"gpu"})"))),
                R"(a view message needs "render": "browser" or "server")", "/render"},
           Case{error(parse_view_request(msg(R"({"type":"view","render":["browser"]})"))),
                R"("render" must be a string)", "/render"},
           Case{error(parse_view_request(msg(R"({"type":"view","render":"browser","format":1})"))),
                R"("format" must be a string)", "/format"},
           Case{error(parse_view_request(
                    msg(R"({"type":"view","render":"browser","format":"png"})"))),
                R"("format" is "binary" (the default) or "json")", "/format"},
           Case{error(parse_view_request(
                    msg(R"({"type":"view","render":"server","format":"json"})"))),
                R"("format" is for "render": "browser" only)", "/format"},
       }) {
    EXPECT_EQ(got.message, message);
    EXPECT_EQ(got.path, path) << message;
  }
}

TEST(Protocol, TheClassMessageSaysNullForNoSpotlight) {
  const Json none = Json::parse(wire_text(ClassMessage{true, ""}));
  EXPECT_EQ(none["locked"], true);
  EXPECT_TRUE(none["spotlight"].is_null());
  EXPECT_EQ(Json::parse(wire_text(ClassMessage{false, "p-07"}))["spotlight"], "p-07");
  EXPECT_EQ(none["render"], "server") << "who draws: the server unless the teacher says";
  EXPECT_EQ(Json::parse(wire_text(ClassMessage{false, "", "browser"}))["render"], "browser");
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
  for (const auto type : kClientMessageTypes)
    EXPECT_NE(api.find("{\"type\":\"" + std::string(type) + "\""), std::string::npos) << type;
  // The teacher's grid, in docs/classroom.md.
  const std::string classroom = doc("classroom.md");
  EXPECT_NE(classroom.find(key_list(TileMessage{})), std::string::npos)
      << "docs/classroom.md does not show " << key_list(TileMessage{});
  EXPECT_NE(classroom.find(R"({"type":"rooms",)"), std::string::npos);
  // The frame state's JSON form, and one of its draws, in docs/browser-rendering.md.
  const std::string browser = doc("browser-rendering.md");
  EXPECT_NE(browser.find(skeleton(StateMessage{})), std::string::npos)
      << "docs/browser-rendering.md does not show " << skeleton(StateMessage{});
  EXPECT_NE(browser.find(skeleton(StateDraw{})), std::string::npos)
      << "docs/browser-rendering.md does not show " << skeleton(StateDraw{});
}

}  // namespace
}  // namespace litstream::protocol
