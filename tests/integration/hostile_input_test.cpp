// The hostile-input table: one row per input a client may send, each a test on a real server.
// Every row asserts the status (HTTP) or the reply / close code (WebSocket), that the
// parameters are unchanged (GET /api/params: same version) and that the server still serves
// (GET /healthz is 200 afterwards). docs/reliability.md's hostile-input table is this table.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

enum class Kind { Http, WsText, WsBinary };

struct Row {
  const char* name;
  Kind kind;
  std::string data;  // raw HTTP request bytes, or the WebSocket message
  int expect;        // HTTP status; WebSocket: 0 = an "error" reply and the socket stays open,
                     // otherwise the close code
};

std::string patch_request(const std::string& body, const std::string& type = "application/json") {
  return "PATCH /api/params HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: " + type +
         "\r\nContent-Length: " + std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" +
         body;
}

std::string get_request(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
}

// The request with an Origin header: a browser page of that origin sent it.
std::string from_origin(std::string request, const std::string& origin) {
  return request.insert(request.find("\r\n") + 2, "Origin: " + origin + "\r\n");
}

std::string nested(int depth) {
  return "{\"light\":" + std::string(static_cast<std::size_t>(depth), '[') + "1" +
         std::string(static_cast<std::size_t>(depth), ']') + "}";
}

std::string ws_patch(const std::string& patch) {
  return R"({"type":"params","patch":)" + patch + "}";
}

const std::vector<Row>& rows() {
  static const std::vector<Row> table = {
      // malformed HTTP
      {"GarbageRequestLine", Kind::Http, "HELLO THERE\r\n\r\n", 400},
      {"BinaryGarbage", Kind::Http,
       std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n", 16), 400},
      {"BadVersion", Kind::Http, "GET /healthz HTTP/1.x\r\nHost: a\r\n\r\n", 400},
      {"NoVersion", Kind::Http, "GET /healthz\r\n\r\n", 400},
      {"SpaceInTarget", Kind::Http, "GET /he lthz HTTP/1.1\r\nHost: a\r\n\r\n", 400},
      {"BadHeaderLine", Kind::Http, "GET /healthz HTTP/1.1\r\nNo colon here\r\n\r\n", 400},
      // sizes
      {"OversizedHeaders", Kind::Http,
       "GET /healthz HTTP/1.1\r\nHost: a\r\nX-Big: " + std::string(9000, 'a') + "\r\n\r\n", 431},
      {"ManyHeaders", Kind::Http,
       [] {
         std::string r = "GET /healthz HTTP/1.1\r\nHost: a\r\n";
         for (int i = 0; i < 1000; ++i) r += "X-H" + std::to_string(i) + ": v\r\n";
         return r + "\r\n";
       }(),
       431},
      {"OversizedBodyDeclared", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Content-Length: 1000000\r\n\r\n{}",
       413},
      {"OversizedBodySent", Kind::Http,
       patch_request("{\"x\":\"" + std::string(70000, 'a') + "\"}"), 413},
      {"OversizedChunkedBody", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Transfer-Encoding: chunked\r\n\r\n11170\r\n" +
           std::string(70000, ' ') + "\r\n0\r\n\r\n",
       413},
      // Content-Length
      {"ContentLengthNotANumber", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\nContent-Length: "
       "abc\r\n\r\n{}",
       400},
      {"ContentLengthNegative", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\nContent-Length: "
       "-2\r\n\r\n{}",
       400},
      {"ContentLengthOverflow", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Content-Length: 99999999999999999999999\r\n\r\n{}",
       400},
      {"ContentLengthTwiceDifferent", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Content-Length: 2\r\nContent-Length: 3\r\n\r\n{} ",
       400},
      {"ContentLengthShorterThanBody", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\nContent-Length: "
       "5\r\n\r\n"
       "{\"material\":{\"shininess\":64}}",
       400},
      // chunking
      {"ChunkSizeNotHex", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Transfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n",
       400},
      {"ChunkSizeOverflow", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Transfer-Encoding: chunked\r\n\r\nfffffffffffffffffffff\r\n{}\r\n0\r\n\r\n",
       400},
      {"ChunkMissingCrlf", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
       "Transfer-Encoding: chunked\r\n\r\n2\r\n{}XX0\r\n\r\n",
       400},
      {"ChunkedAndContentLength", Kind::Http,
       "PATCH /api/params HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\nContent-Length: "
       "7\r\n"
       "Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n",
       400},
      // path traversal, every encoding
      {"TraversalPlain", Kind::Http, get_request("/../README.md"), 400},
      {"TraversalDeep", Kind::Http, get_request("/js/../../../../etc/passwd"), 400},
      {"TraversalPercent", Kind::Http, get_request("/%2e%2e/README.md"), 400},
      {"TraversalPercentUpper", Kind::Http, get_request("/%2E%2E/%2E%2E/etc/passwd"), 400},
      {"TraversalEncodedSlash", Kind::Http, get_request("/..%2f..%2fetc%2fpasswd"), 400},
      {"TraversalDoubleEncoded", Kind::Http, get_request("/%252e%252e/README.md"), 404},
      {"TraversalNulByte", Kind::Http, get_request("/index.html%00.png"), 400},
      {"TraversalBadEscape", Kind::Http, get_request("/%zz"), 400},
      {"TraversalBackslash", Kind::Http, get_request("/..\\README.md"), 400},
      {"TraversalEncodedBackslash", Kind::Http, get_request("/..%5c..%5cREADME.md"), 400},
      {"TraversalAbsolutePath", Kind::Http, get_request("//etc/passwd"), 404},
      {"TraversalAbsoluteUrl", Kind::Http, get_request("http://127.0.0.1/../../etc/passwd"), 400},
      {"TraversalOverlongUtf8", Kind::Http, get_request("/%c0%ae%c0%ae/README.md"), 404},
      // JSON bodies
      {"JsonNotJson", Kind::Http, patch_request("this is not json"), 400},
      {"JsonDeepNesting", Kind::Http, patch_request(nested(1000)), 400},
      {"JsonNaN", Kind::Http, patch_request(R"({"material":{"shininess":NaN}})"), 400},
      {"JsonInfinity", Kind::Http, patch_request(R"({"material":{"shininess":Infinity}})"), 400},
      {"JsonHugeExponent", Kind::Http, patch_request(R"({"material":{"shininess":1e400}})"), 400},
      {"JsonHugeInteger", Kind::Http,
       patch_request(R"({"stream":{"width":99999999999999999999999999}})"), 400},
      {"JsonNegativeZeroFps", Kind::Http, patch_request(R"({"stream":{"fps":-0}})"), 400},
      {"JsonWrongTypeString", Kind::Http, patch_request(R"({"material":{"shininess":"high"}})"),
       400},
      {"JsonWrongTypeVector", Kind::Http, patch_request(R"({"light":{"ambient":[0.1,0.2]}})"), 400},
      {"JsonWrongTypeBool", Kind::Http, patch_request(R"({"animation":{"playing":"yes"}})"), 400},
      {"JsonUnknownField", Kind::Http, patch_request(R"({"colour":[1,0,0]})"), 400},
      {"JsonUnknownNestedField", Kind::Http,
       patch_request(R"({"light":{"ambient":[0,0,0],"laser":1}})"), 400},
      {"JsonHalfValid", Kind::Http,
       patch_request(R"({"material":{"shininess":64},"stream":{"fps":0}})"), 400},
      {"JsonWidthTooLarge", Kind::Http, patch_request(R"({"stream":{"width":100000}})"), 400},
      {"JsonHeightZero", Kind::Http, patch_request(R"({"stream":{"height":0}})"), 400},
      {"JsonFpsTooHigh", Kind::Http, patch_request(R"({"stream":{"fps":100000}})"), 400},
      {"JsonFractionalWidth", Kind::Http, patch_request(R"({"stream":{"width":640.5}})"), 400},
      {"JsonBadChoice", Kind::Http, patch_request(R"({"shading":"raytraced"})"), 400},
      {"JsonInvalidUtf8", Kind::Http, patch_request("{\"shading\":\"\xff\xfe\"}"), 400},
      {"JsonLoneSurrogate", Kind::Http, patch_request(R"({"shading":"\ud800"})"), 400},
      {"JsonTopLevelArray", Kind::Http, patch_request("[1,2,3]"), 400},
      {"JsonTrailingGarbage", Kind::Http, patch_request(R"({"shading":"fragment"} x)"), 400},
      {"JsonWrongContentType", Kind::Http, patch_request(R"({"shading":"fragment"})", "text/plain"),
       415},
      {"PutOutOfRange", Kind::Http,
       [] {
         std::string r = patch_request(R"({"stream":{"fps":-1}})");
         return r.replace(0, 5, "PUT");
       }(),
       400},
      {"MethodNotAllowed", Kind::Http,
       "DELETE /api/params HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 405},
      {"BadRoomName", Kind::Http, get_request("/api/rooms/..%2f/params"), 400},
      {"FrameTimeNaN", Kind::Http, get_request("/api/frame.jpg?t=nan"), 400},
      {"FrameTimeHuge", Kind::Http, get_request("/api/frame.jpg?t=1e400"), 400},
      {"MjpegBadMaxKbps", Kind::Http, get_request("/stream.mjpg?max_kbps=fast"), 400},
      {"MjpegMaxKbpsTooHigh", Kind::Http, get_request("/stream.mjpg?max_kbps=1e9"), 400},
      {"PngTimeNaN", Kind::Http, get_request("/api/frame.png?t=nan"), 400},
      {"PngBadRoom", Kind::Http, get_request("/api/rooms/NO/frame.png"), 400},
      {"PngWrongMethod", Kind::Http,
       "DELETE /api/frame.png HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 405},
      {"GlbTimeNaN", Kind::Http, get_request("/api/scene.glb?t=nan"), 400},
      {"GlbTimeBadEscape", Kind::Http, get_request("/api/scene.glb?t=%zz"), 400},
      {"GlbBadRoom", Kind::Http, get_request("/api/rooms/NO/scene.glb"), 400},
      {"ViewersOutsideAdminMode", Kind::Http, get_request("/api/rooms/default/viewers"), 403},
      {"GlbWrongMethod", Kind::Http,
       "POST /api/scene.glb HTTP/1.1\r\nHost: a\r\nContent-Length: 0\r\nConnection: close\r\n\r\n",
       405},
      {"ShaderTraversal", Kind::Http, get_request("/shaders/../CMakeLists.txt"), 400},
      {"ShaderEncodedTraversal", Kind::Http, get_request("/shaders/%2e%2e/server/main.cpp"), 400},
      {"ShaderMissing", Kind::Http, get_request("/shaders/nothing.glsl"), 404},
      {"ShaderWrongMethod", Kind::Http,
       "PUT /shaders/scene.vert HTTP/1.1\r\nHost: a\r\nContent-Length: 0\r\nConnection: "
       "close\r\n\r\n",
       405},
      {"TextureUnknown", Kind::Http, get_request("/textures/nothing"), 404},
      {"TextureTraversal", Kind::Http, get_request("/textures/../CMakeLists.txt"), 404},
      {"TextureEncodedTraversal", Kind::Http, get_request("/textures/%2e%2e%2fLICENSE"), 404},
      {"TextureBadEscape", Kind::Http, get_request("/textures/%zz"), 400},
      {"TextureWrongMethod", Kind::Http,
       "DELETE /textures/checker HTTP/1.1\r\nHost: a\r\nConnection: close\r\n\r\n", 405},
      // pages of other origins: no changes, no WebSocket (same origin unless --allow-origin)
      {"CrossOriginPatch", Kind::Http,
       from_origin(patch_request(R"({"shading":"vertex"})"), "http://evil.example"), 403},
      {"CrossOriginPut", Kind::Http,
       [] {
         std::string r =
             from_origin(patch_request(R"({"shading":"vertex"})"), "http://evil.example");
         return r.replace(0, 5, "PUT");
       }(),
       403},
      {"NullOriginPatch", Kind::Http, from_origin(patch_request(R"({"shading":"vertex"})"), "null"),
       403},
      {"CrossOriginRoomCreate", Kind::Http,
       from_origin("POST /api/rooms HTTP/1.1\r\nHost: a\r\nContent-Type: application/json\r\n"
                   "Content-Length: 15\r\nConnection: close\r\n\r\n{\"name\":\"evil\"}",
                   "https://evil.example"),
       403},
      {"CrossOriginPreflight", Kind::Http,
       from_origin(
           "OPTIONS /api/params HTTP/1.1\r\nHost: a\r\nAccess-Control-Request-Method: PATCH\r\n"
           "Connection: close\r\n\r\n",
           "http://evil.example"),
       403},
      {"CrossOriginWebSocket", Kind::Http,
       from_origin(
           "GET /ws HTTP/1.1\r\nHost: a\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n"
           "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n",
           "http://evil.example"),
       403},
      // WebSocket
      {"WsJunkText", Kind::WsText, "this is not json", 0},
      {"WsEmptyText", Kind::WsText, "", 0},
      {"WsInvalidUtf8", Kind::WsText, ws_patch("{\"shading\":\"\xff\"}"), 1007},
      {"WsNotAnObject", Kind::WsText, "[1,2,3]", 0},
      {"WsUnknownType", Kind::WsText, R"({"type":"shutdown"})", 0},
      {"WsTypeNotString", Kind::WsText, R"({"type":7})", 0},
      {"WsMissingPatch", Kind::WsText, R"({"type":"params"})", 0},
      {"WsDeepNesting", Kind::WsText, ws_patch(nested(500)), 0},
      {"WsNaN", Kind::WsText, ws_patch(R"({"material":{"shininess":NaN}})"), 0},
      {"WsHugeNumber", Kind::WsText, ws_patch(R"({"material":{"shininess":1e400}})"), 0},
      {"WsWrongType", Kind::WsText, ws_patch(R"({"light":{"position":"up"}})"), 0},
      {"WsUnknownField", Kind::WsText, ws_patch(R"({"gravity":9.81})"), 0},
      {"WsFpsOutOfRange", Kind::WsText, ws_patch(R"({"stream":{"fps":0}})"), 0},
      {"WsResolutionOutOfRange", Kind::WsText, ws_patch(R"({"stream":{"width":1,"height":1}})"), 0},
      {"WsViewNoRender", Kind::WsText, R"({"type":"view"})", 0},
      {"WsViewBadRender", Kind::WsText, R"({"type":"view","render":"gpu"})", 0},
      {"WsViewRenderNotString", Kind::WsText, R"({"type":"view","render":["browser"]})", 0},
      {"WsViewBadFormat", Kind::WsText, R"({"type":"view","render":"browser","format":"png"})", 0},
      {"WsViewFormatForServer", Kind::WsText,
       R"({"type":"view","render":"server","format":"json"})", 0},
      {"WsViewBadMaxKbps", Kind::WsText, R"({"type":"view","render":"server","max_kbps":"x"})", 0},
      {"WsViewMaxKbpsTooLow", Kind::WsText, R"({"type":"view","render":"server","max_kbps":1})", 0},
      {"WsViewBadTier", Kind::WsText, R"({"type":"view","render":"server","tier":"tiny"})", 0},
      {"WsBinaryMessage", Kind::WsBinary, std::string("\xff\xd8\xff\xe0 binary junk", 16), 0},
      {"WsOversizedText", Kind::WsText, ws_patch("\"" + std::string(70000, 'a') + "\""), 1009},
      {"WsOversizedBinary", Kind::WsBinary, std::string(70000, '\x01'), 1009},
  };
  return table;
}

// The teacher's endpoints, on a server in admin mode: every bad request refused whole.
const char kHostileAdmin[] = "hostile-Admin-4f2e";

std::string teacher_request(const std::string& method, const std::string& target,
                            const std::string& body, const std::string& token = kHostileAdmin,
                            const std::string& type = "application/json") {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  if (!token.empty()) r += "Authorization: Bearer " + token + "\r\n";
  if (!body.empty())
    r += "Content-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "Connection: close\r\n\r\n" + body;
}

std::string class_patch(const std::string& body) {
  return teacher_request("POST", "/api/class/patch", body);
}

const std::vector<Row>& teacher_rows() {
  static const std::vector<Row> table = {
      {"ClassPatchNoToken", Kind::Http,
       teacher_request("POST", "/api/class/patch", R"({"rooms":"*","reset":true})", ""), 401},
      {"ClassPatchWrongToken", Kind::Http,
       teacher_request("POST", "/api/class/patch", R"({"rooms":"*","reset":true})", "guess"), 403},
      {"ClassPatchNotJson", Kind::Http, class_patch("{rooms"), 400},
      {"ClassPatchTopLevelArray", Kind::Http, class_patch(R"([{"rooms":"*"}])"), 400},
      {"ClassPatchNoRooms", Kind::Http, class_patch(R"({"patch":{"shading":"fragment"}})"), 400},
      {"ClassPatchRoomsNotAList", Kind::Http, class_patch(R"({"rooms":"all","reset":true})"), 400},
      {"ClassPatchEmptyRooms", Kind::Http, class_patch(R"({"rooms":[],"reset":true})"), 400},
      {"ClassPatchBadRoomName", Kind::Http,
       class_patch(R"({"rooms":["default","../etc"],"reset":true})"), 400},
      {"ClassPatchPatchAndReset", Kind::Http,
       class_patch(R"({"rooms":"*","patch":{"shading":"fragment"},"reset":true})"), 400},
      {"ClassPatchResetFalse", Kind::Http, class_patch(R"({"rooms":"*","reset":false})"), 400},
      {"ClassPatchBadValue", Kind::Http,
       class_patch(R"({"rooms":"*","patch":{"material":{"shininess":1e400}}})"), 400},
      {"ClassPatchHalfValid", Kind::Http,
       class_patch(R"({"rooms":"*","patch":{"shading":"fragment","light":{"position":"up"}}})"),
       400},
      {"ClassPatchDeepNesting", Kind::Http,
       class_patch(R"({"rooms":"*","patch":)" + nested(1000) + "}"), 400},
      {"ClassPatchUnknownField", Kind::Http, class_patch(R"({"rooms":"*","reset":true,"x":1})"),
       400},
      {"ClassPatchWrongType", Kind::Http,
       teacher_request("POST", "/api/class/patch", R"({"rooms":"*","reset":true})", kHostileAdmin,
                       "text/plain"),
       415},
      {"ClassPatchBadClass", Kind::Http,
       teacher_request("POST", "/api/class/patch?class=%2e%2e", R"({"rooms":"*","reset":true})"),
       400},
      {"ClassPatchWrongMethod", Kind::Http, teacher_request("GET", "/api/class/patch", ""), 405},
      {"ClassRoomsBadPrefix", Kind::Http,
       teacher_request("POST", "/api/class/rooms", R"({"prefix":"A B","count":2})"), 400},
      {"ClassRoomsPrefixTooLong", Kind::Http,
       teacher_request("POST", "/api/class/rooms",
                       R"({"prefix":")" + std::string(30, 'p') + R"(","count":2})"),
       400},
      {"ClassRoomsCountTooBig", Kind::Http,
       teacher_request("POST", "/api/class/rooms", R"({"prefix":"p","count":1000000})"), 400},
      {"ClassRoomsCountNotInteger", Kind::Http,
       teacher_request("POST", "/api/class/rooms", R"({"prefix":"p","count":"30"})"), 400},
      {"ClassRoomsDoNotFit", Kind::Http,
       teacher_request("POST", "/api/class/rooms", R"({"prefix":"p","count":500})"), 409},
      {"SpotlightUnknownRoom", Kind::Http,
       teacher_request("POST", "/api/class/spotlight", R"({"room":"nobody"})"), 404},
      {"SpotlightBadRoom", Kind::Http,
       teacher_request("POST", "/api/class/spotlight", R"({"room":["default"]})"), 400},
      {"SpotlightWrongMethod", Kind::Http,
       teacher_request("PUT", "/api/class/spotlight", R"({"room":"default"})"), 405},
      {"ClassLockNoToken", Kind::Http, teacher_request("POST", "/api/class/lock", "", ""), 401},
      {"ClassLockGuessedToken", Kind::Http,
       teacher_request("POST", "/api/class/lock?class=p", "", "guess"), 403},
      {"ClassUnlockGuessedToken", Kind::Http,
       teacher_request("DELETE", "/api/class/lock", "", "guess"), 403},
      {"ClassLockBadClass", Kind::Http, teacher_request("POST", "/api/class/lock?class=%2e%2e", ""),
       400},
      {"ClassLockNotJson", Kind::Http, teacher_request("POST", "/api/class/lock", "{rooms"), 400},
      {"ClassLockNotJsonType", Kind::Http,
       teacher_request("POST", "/api/class/lock", R"({"rooms":"*"})", kHostileAdmin, "text/plain"),
       415},
      {"ClassLockRoomsNotAList", Kind::Http,
       teacher_request("DELETE", "/api/class/lock", R"({"rooms":"all"})"), 400},
      {"ClassLockBadRoomName", Kind::Http,
       teacher_request("POST", "/api/class/lock", R"({"rooms":["default","../etc"]})"), 400},
      {"ClassLockUnknownField", Kind::Http,
       teacher_request("POST", "/api/class/lock", R"({"rooms":"*","locked":false})"), 400},
      {"ClassLockDeepNesting", Kind::Http,
       teacher_request("POST", "/api/class/lock", R"({"rooms":)" + nested(1000) + "}"), 400},
      {"ClassLockWrongMethod", Kind::Http, teacher_request("PATCH", "/api/class/lock", ""), 405},
      {"ClassRenderNoToken", Kind::Http,
       teacher_request("POST", "/api/class/render", R"({"render":"browser"})", ""), 401},
      {"ClassRenderUnknownValue", Kind::Http,
       teacher_request("POST", "/api/class/render", R"({"render":"gpu"})"), 400},
      {"ClassRenderNotAString", Kind::Http,
       teacher_request("POST", "/api/class/render", R"({"render":["browser"]})"), 400},
      {"ClassRenderUnknownField", Kind::Http,
       teacher_request("POST", "/api/class/render", R"({"render":"browser","rooms":"*"})"), 400},
      {"ClassRenderNotJson", Kind::Http, teacher_request("POST", "/api/class/render", "{render"),
       400},
      {"ClassRenderHugeValue", Kind::Http,
       teacher_request("POST", "/api/class/render",
                       R"({"render":")" + std::string(60000, 'b') + R"("})"),
       400},
      {"ClassRenderWrongType", Kind::Http,
       teacher_request("POST", "/api/class/render", R"({"render":"browser"})", kHostileAdmin,
                       "text/plain"),
       415},
      {"ClassRenderBadClass", Kind::Http,
       teacher_request("POST", "/api/class/render?class=%00", R"({"render":"browser"})"), 400},
      {"ClassRenderWrongMethod", Kind::Http, teacher_request("DELETE", "/api/class/render", ""),
       405},
      {"ClassLoadNoToken", Kind::Http, teacher_request("GET", "/api/class/load", "", ""), 401},
      {"ClassLoadWrongMethod", Kind::Http, teacher_request("POST", "/api/class/load", "{}"), 405},
      {"LockUnknownRoom", Kind::Http, teacher_request("POST", "/api/rooms/nobody/lock", ""), 404},
      {"LockBadRoomName", Kind::Http, teacher_request("POST", "/api/rooms/No_Good/lock", ""), 400},
      {"LockWrongMethod", Kind::Http, teacher_request("PATCH", "/api/rooms/default/lock", "{}"),
       405},
      {"ViewersNoToken", Kind::Http, teacher_request("GET", "/api/rooms/default/viewers", "", ""),
       401},
      {"ViewersWrongToken", Kind::Http,
       teacher_request("GET", "/api/rooms/default/viewers", "", "guess"), 403},
      {"ViewersUnknownRoom", Kind::Http, teacher_request("GET", "/api/rooms/nobody/viewers", ""),
       404},
      {"ViewersBadRoomName", Kind::Http, teacher_request("GET", "/api/rooms/No_Good/viewers", ""),
       400},
      {"ViewersWrongMethod", Kind::Http,
       teacher_request("DELETE", "/api/rooms/default/viewers", ""), 405},
      {"WsAuthNoToken", Kind::WsText, R"({"type":"auth"})", 0},
      {"WsAuthTokenNotString", Kind::WsText, R"({"type":"auth","token":4821})", 0},
  };
  return table;
}

// Forwarded headers from a trusted proxy (the test client, 127.0.0.1): whatever they hold, the
// request is answered as without them (an unreadable one names the proxy), or refused by the
// parser's own limits. Each row runs on a server reading X-Forwarded-For and on one reading
// Forwarded (docs/classroom.md).
std::string with_headers(std::string request, const std::string& lines) {
  return request.insert(request.find("\r\n") + 2, lines);
}

std::string proxied_get(const std::string& lines) {
  return with_headers(get_request("/api/params"), lines);
}

std::string repeated(int n, const std::string& each, const std::string& separator) {
  std::string out;
  for (int i = 0; i < n; ++i) out += (i ? separator : "") + each;
  return out;
}

const std::vector<Row>& proxy_rows() {
  static const std::vector<Row> table = {
      {"ForwardedUnterminatedQuote", Kind::Http,
       proxied_get("Forwarded: for=\"[2001:db8::1]:4711\r\n"), 200},
      {"ForwardedPairWithoutValue", Kind::Http, proxied_get("Forwarded: for;proto=http\r\n"), 200},
      {"ForwardedForTwice", Kind::Http, proxied_get("Forwarded: for=192.0.2.1;for=192.0.2.2\r\n"),
       200},
      {"ForwardedBadIpv6", Kind::Http, proxied_get("Forwarded: for=\"[2001:db8::zz]:80\"\r\n"),
       200},
      {"ForwardedIpv6UnclosedBracket", Kind::Http,
       proxied_get("Forwarded: for=\"[2001:db8::1:80\"\r\n"), 200},
      {"ForwardedPortTooLarge", Kind::Http, proxied_get("Forwarded: for=\"192.0.2.1:99999\"\r\n"),
       200},
      {"ForwardedObfuscated", Kind::Http, proxied_get("Forwarded: for=_hidden;by=_proxy\r\n"), 200},
      {"ForwardedUnknown", Kind::Http, proxied_get("Forwarded: for=unknown\r\n"), 200},
      {"ForwardedOnlyCommas", Kind::Http, proxied_get("Forwarded: ,,, ;;\r\n"), 200},
      {"ForwardedHundredHops", Kind::Http,
       proxied_get("Forwarded: " + repeated(150, "for=127.0.0.1", ", ") + "\r\n"), 200},
      {"ForwardedManyLines", Kind::Http,
       proxied_get(repeated(200, "Forwarded: for=192.0.2.7", "\r\n") + "\r\n"), 200},
      {"ForwardedHighBytes", Kind::Http, proxied_get("Forwarded: for=\"\xff\xfe\x80\"\r\n"), 200},
      {"ForwardedHuge", Kind::Http,
       proxied_get("Forwarded: for=\"" + std::string(9000, 'a') + "\"\r\n"), 431},
      {"XffHundredHops", Kind::Http,
       proxied_get("X-Forwarded-For: " + repeated(150, "127.0.0.1", ", ") + "\r\n"), 200},
      {"XffIpv6WithPorts", Kind::Http,
       proxied_get("X-Forwarded-For: [2001:db8::1]:4711, [::1]:80\r\n"), 200},
      {"XffIpv4WithPort", Kind::Http, proxied_get("X-Forwarded-For: 192.0.2.1:4711\r\n"), 200},
      {"XffPortTooLarge", Kind::Http, proxied_get("X-Forwarded-For: 192.0.2.1:65536\r\n"), 200},
      {"XffGarbage", Kind::Http, proxied_get("X-Forwarded-For: not; an=address,,, [::1\r\n"), 200},
      {"XffHighBytes", Kind::Http, proxied_get("X-Forwarded-For: \xff\xfe\x80\r\n"), 200},
      {"XffControlBytes", Kind::Http, proxied_get("X-Forwarded-For: 192.0.2.1\x01\r\n"), 400},
      {"XffEmpty", Kind::Http, proxied_get("X-Forwarded-For:\r\n"), 200},
      {"XffHuge", Kind::Http,
       proxied_get("X-Forwarded-For: " + repeated(2000, "10.0.0.1", ",") + "\r\n"), 431},
      {"XffWithABadPatch", Kind::Http,
       with_headers(patch_request(R"({"shading":"raytraced"})"),
                    "X-Forwarded-For: junk\r\nForwarded: for=junk\r\n"),
       400},
  };
  return table;
}

void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

class HostileInput : public ::testing::TestWithParam<Row> {
 protected:
  static void SetUpTestSuite() { server_ = std::make_unique<ServerProcess>(); }
  static void TearDownTestSuite() { server_.reset(); }
  static std::unique_ptr<ServerProcess> server_;
};
std::unique_ptr<ServerProcess> HostileInput::server_;

// The row sent to the server at `port`: refused as it says, nothing changed, still serving.
void check_row(std::uint16_t port, const Row& row) {
  const HttpResult before = http(port, "GET", "/api/params");
  ASSERT_EQ(before.status, 200);
  const std::string version = before.header("x-litstream-version");
  ASSERT_FALSE(version.empty());

  if (row.kind == Kind::Http) {
    const HttpResult r = http_raw(port, row.data, 10s);
    EXPECT_EQ(r.status, row.expect) << row.name << ": " << r.body;
    if (r.status >= 400 && r.header("content-type") == "application/json") {
      // a JSON error says what is wrong
      EXPECT_FALSE(r.json().value("error", std::string()).empty()) << r.body;
    }
    EXPECT_EQ(r.body.find("\"name\":\"litstream\""),
              std::string::npos);  // no file outside the root
    EXPECT_EQ(r.body.find("root:"), std::string::npos);
  } else {
    WsClient ws(port, "/ws");
    ASSERT_TRUE(ws.read_type("params", 5s));
    const bool sent = row.kind == Kind::WsText ? ws.send_text(row.data) : ws.send_binary(row.data);
    ASSERT_TRUE(sent);
    if (row.expect == 0) {
      const auto e = ws.read_type("error", 5s);
      ASSERT_TRUE(e) << row.name << ": no error reply";
      EXPECT_FALSE((*e)["error"].get<std::string>().empty());
      // the connection stays open and usable
      ASSERT_TRUE(ws.send_text(R"({"type":"nonsense"})"));
      EXPECT_TRUE(ws.read_type("error", 5s)) << "the connection did not stay open";
      EXPECT_FALSE(ws.closed());
    } else {
      for (int i = 0; i < 200 && !ws.closed(); ++i) ws.read(100ms);
      EXPECT_TRUE(ws.closed()) << row.name << ": still open";
      EXPECT_EQ(ws.close_code(), row.expect);
    }
  }

  const HttpResult after = http(port, "GET", "/api/params");
  ASSERT_EQ(after.status, 200);
  EXPECT_EQ(after.header("x-litstream-version"), version) << row.name << " changed the parameters";
  EXPECT_EQ(after.body, before.body);
  EXPECT_NE(http(port, "GET", "/api/rooms/default").body.find(R"("locked":false)"),
            std::string::npos)
      << row.name << " locked the room";
  const HttpResult health = http(port, "GET", "/healthz");
  EXPECT_EQ(health.status, 200) << "the server stopped serving after " << row.name;
}

TEST_P(HostileInput, IsRefusedAndChangesNothing) { check_row(server_->port(), GetParam()); }

class HostileTeacherInput : public ::testing::TestWithParam<Row> {
 protected:
  static void SetUpTestSuite() {
    server_ = std::make_unique<ServerProcess>(std::vector<std::string>{},
                                              std::vector<std::pair<std::string, std::string>>{
                                                  {"LITSTREAM_ADMIN_TOKEN", kHostileAdmin}});
  }
  static void TearDownTestSuite() { server_.reset(); }
  static std::unique_ptr<ServerProcess> server_;
};
std::unique_ptr<ServerProcess> HostileTeacherInput::server_;

TEST_P(HostileTeacherInput, IsRefusedAndChangesNothing) { check_row(server_->port(), GetParam()); }

// The proxy rows, on a server that trusts the test client to name its clients in `header`.
template <const char* header>
class HostileProxyInput : public ::testing::TestWithParam<Row> {
 protected:
  static void SetUpTestSuite() {
    server_ = std::make_unique<ServerProcess>(
        std::vector<std::string>{"--trusted-proxy", "127.0.0.1/32,::1", "--proxy-header", header});
  }
  static void TearDownTestSuite() { server_.reset(); }
  static std::unique_ptr<ServerProcess> server_;
};
template <const char* header>
std::unique_ptr<ServerProcess> HostileProxyInput<header>::server_;

const char kXff[] = "x-forwarded-for";
const char kForwarded[] = "forwarded";
using HostileXffInput = HostileProxyInput<kXff>;
using HostileForwardedInput = HostileProxyInput<kForwarded>;
TEST_P(HostileXffInput, IsAnsweredAsWithoutIt) { check_row(server_->port(), GetParam()); }
TEST_P(HostileForwardedInput, IsAnsweredAsWithoutIt) { check_row(server_->port(), GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table, HostileInput, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });
INSTANTIATE_TEST_SUITE_P(Teacher, HostileTeacherInput, ::testing::ValuesIn(teacher_rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });
INSTANTIATE_TEST_SUITE_P(Proxy, HostileXffInput, ::testing::ValuesIn(proxy_rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });
INSTANTIATE_TEST_SUITE_P(Proxy, HostileForwardedInput, ::testing::ValuesIn(proxy_rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

}  // namespace
}  // namespace litstream::itest
