// Parameters: defaults, strict atomic validation, RFC 7386 merge patch, the JSON Schema.
#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "params/param_json.hpp"
#include "params/param_schema.hpp"
#include "params/param_table.hpp"

using namespace litstream::params;
using nlohmann::json;

namespace {

const ParamTable& table() {
  static const ParamTable t(TableOptions{{"checker", "white", "kobe"}});
  return t;
}

// Expects apply_merge_patch to refuse `patch` with an error at `pointer` mentioning `words`.
void expect_rejected(const json& patch, const std::string& pointer, const std::string& words) {
  const Params before;
  try {
    apply_merge_patch(table(), before, patch);
    ADD_FAILURE() << "accepted " << patch.dump();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.path(), pointer) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Params, DefaultsHaveTheContractNamesAndLectureValues) {
  const json doc = to_json(table(), Params{});
  for (const char* p : {"/light/position", "/light/ambient", "/light/diffuse", "/light/specular",
                        "/material/shininess", "/shading", "/animation/playing", "/animation/speed",
                        "/stream/width", "/stream/height", "/stream/fps", "/stream/quality"}) {
    EXPECT_TRUE(doc.contains(json::json_pointer(p))) << p;
  }
  EXPECT_EQ(doc["light"]["ambient"], json({0.2, 0.2, 0.2}));
  EXPECT_EQ(doc["material"]["shininess"], 32.0);
  EXPECT_EQ(doc["shading"], "vertex");
}

TEST(Params, RoundTripsThroughJson) {
  Params p;
  p.light.position = {1, -2, 3};
  p.material.shininess = 7;
  p.shading = "fragment";
  p.stream.width = 1280;
  EXPECT_EQ(from_json(table(), to_json(table(), p)), p);
}

TEST(Params, MergePatchChangesOnlyWhatItNames) {
  const Params before;
  const Params after = apply_merge_patch(
      table(), before, json::parse(R"({"light":{"ambient":[1,0,0]},"material":{"shininess":64}})"));
  EXPECT_EQ(after.light.ambient, (Vec3{1, 0, 0}));
  EXPECT_EQ(after.material.shininess, 64);
  EXPECT_EQ(after.light.diffuse, before.light.diffuse);
  EXPECT_EQ(after.stream.width, before.stream.width);
}

TEST(Params, MergePatchNullRestoresTheDefault) {
  Params changed;
  changed.material.shininess = 100;
  changed.light.ambient = {1, 1, 1};
  const Params after =
      apply_merge_patch(table(), changed, json::parse(R"({"material":{"shininess":null}})"));
  EXPECT_EQ(after.material.shininess, Params{}.material.shininess);
  EXPECT_EQ(after.light.ambient, (Vec3{1, 1, 1}));
  const Params group_reset = apply_merge_patch(table(), changed, json::parse(R"({"light":null})"));
  EXPECT_EQ(group_reset.light.ambient, Params{}.light.ambient);
}

TEST(Params, MergePatchEmptyObjectChangesNothing) {
  Params p;
  p.camera.fov = 60;
  EXPECT_EQ(apply_merge_patch(table(), p, json::object()), p);
}

TEST(Params, RejectsUnknownFieldsWithTheirPath) {
  expect_rejected(json::parse(R"({"lihgt":{"ambient":[1,1,1]}})"), "/lihgt", "unknown field");
  expect_rejected(json::parse(R"({"light":{"ambiant":[1,1,1]}})"), "/light/ambiant",
                  "unknown field");
  expect_rejected(json::parse(R"({"light":{"ambient":{"r":1}}})"), "/light/ambient",
                  "colour of 3 numbers");
}

TEST(Params, RejectsWrongTypes) {
  expect_rejected(json::parse(R"({"material":{"shininess":"high"}})"), "/material/shininess",
                  "not a number");
  expect_rejected(json::parse(R"({"animation":{"playing":1}})"), "/animation/playing",
                  "true or false");
  expect_rejected(json::parse(R"({"shading":3})"), "/shading", "not a string");
  expect_rejected(json::parse(R"({"stream":{"width":640.5}})"), "/stream/width", "integer");
  expect_rejected(json::parse(R"({"light":5})"), "/light", "not an object");
}

TEST(Params, RejectsOutOfRangeAndNamesTheRange) {
  expect_rejected(json::parse(R"({"material":{"shininess":5000}})"), "/material/shininess",
                  "[1, 512]");
  expect_rejected(json::parse(R"({"light":{"ambient":[0.2,1.5,0.2]}})"), "/light/ambient/1",
                  "1.5 is out of range [0, 1]");
  expect_rejected(json::parse(R"({"stream":{"fps":0}})"), "/stream/fps", "out of range");
  expect_rejected(json::parse(R"({"render":{"samples":3}})"), "/render/samples",
                  "not one of 0, 2, 4");
  expect_rejected(json::parse(R"({"shading":"gouraud"})"), "/shading",
                  R"(not one of "vertex", "fragment")");
  expect_rejected(json::parse(R"({"texture":"missing"})"), "/texture", "\"kobe\"");
}

TEST(Params, RejectsWrongVectorLength) {
  expect_rejected(json::parse(R"({"light":{"position":[1,2]}})"), "/light/position", "3 numbers");
  expect_rejected(json::parse(R"({"light":{"position":[1,2,3,4]}})"), "/light/position",
                  "3 numbers");
}

TEST(Params, RejectsNonFiniteAndHugeNumbers) {
  // 1e400 overflows a double: refused while parsing. JSON itself has no NaN or Infinity, but
  // a C++ caller can make one, and the table must refuse it too.
  EXPECT_THROW(parse_json_text(R"({"material":{"shininess":1e400}})"), ParamError);
  json inf_patch;
  inf_patch["material"]["shininess"] = std::numeric_limits<double>::infinity();
  expect_rejected(inf_patch, "/material/shininess", "finite");
  json nan_patch;
  nan_patch["light"]["position"] = {0.0, std::nan(""), 0.0};
  expect_rejected(nan_patch, "/light/position/1", "finite");
  EXPECT_THROW(parse_json_text(R"({"material":{"shininess":NaN}})"), ParamError);
}

TEST(Params, ErrorsApplyNothing) {
  // One good field and one bad: the result is an error, and the input is untouched.
  Params p;
  const Params copy = p;
  EXPECT_THROW(
      apply_merge_patch(table(), p,
                        json::parse(R"({"light":{"ambient":[1,1,1]},"stream":{"fps":999}})")),
      ParamError);
  EXPECT_EQ(p, copy);
}

TEST(Params, RejectsNonObjectDocuments) {
  expect_rejected(json::array({1, 2}), "", "not a JSON object");
  expect_rejected(json("light"), "", "not a JSON object");
}

TEST(Params, ParseJsonTextLimitsDepthAndReportsMalformedText) {
  EXPECT_THROW(parse_json_text("{\"light\": "), ParamError);
  std::string deep(100, '[');
  deep += std::string(100, ']');
  try {
    parse_json_text(deep);
    ADD_FAILURE() << "deep JSON accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("deeper"), std::string::npos);
  }
  EXPECT_NO_THROW(parse_json_text(R"({"a":{"b":[1,2,3]}})"));
}

// RFC 7386 Appendix A examples, on plain JSON, to pin the merge semantics the API relies on.
TEST(Params, MergePatchFollowsRfc7386Examples) {
  const std::vector<std::array<const char*, 3>> cases = {
      {R"({"a":"b"})", R"({"a":"c"})", R"({"a":"c"})"},
      {R"({"a":"b"})", R"({"b":"c"})", R"({"a":"b","b":"c"})"},
      {R"({"a":"b"})", R"({"a":null})", R"({})"},
      {R"({"a":"b","b":"c"})", R"({"a":null})", R"({"b":"c"})"},
      {R"({"a":["b"]})", R"({"a":"c"})", R"({"a":"c"})"},
      {R"({"a":"c"})", R"({"a":["b"]})", R"({"a":["b"]})"},
      {R"({"a":{"b":"c"}})", R"({"a":{"b":"d","c":null}})", R"({"a":{"b":"d"}})"},
      {R"({"a":[{"b":"c"}]})", R"({"a":[1]})", R"({"a":[1]})"},
      {R"({"e":null})", R"({"a":1})", R"({"e":null,"a":1})"},
      {R"({})", R"({"a":{"bb":{"ccc":null}}})", R"({"a":{"bb":{}}})"},
  };
  for (const auto& [target, patch, result] : cases) {
    json t = json::parse(target);
    t.merge_patch(json::parse(patch));
    EXPECT_EQ(t, json::parse(result)) << target << " + " << patch;
  }
}

TEST(Params, SchemaDescribesEveryParameter) {
  const json schema = json_schema(table());
  EXPECT_EQ(schema["type"], "object");
  EXPECT_EQ(schema["additionalProperties"], false);
  const json defaults = to_json(table(), Params{});
  for (const auto& def : table().defs()) {
    std::string ptr;
    std::stringstream parts(def.path);
    for (std::string part; std::getline(parts, part, '.');) ptr += "/properties/" + part;
    ASSERT_TRUE(schema.contains(json::json_pointer(ptr))) << ptr;
    const json& leaf = schema[json::json_pointer(ptr)];
    EXPECT_FALSE(leaf["title"].get<std::string>().empty()) << def.path;
    EXPECT_FALSE(leaf["x-title-ja"].get<std::string>().empty()) << def.path;
    EXPECT_EQ(leaf["default"], defaults[json::json_pointer(def.pointer())]) << def.path;
    EXPECT_TRUE(leaf.contains("type")) << def.path;
    EXPECT_TRUE(leaf.contains("x-widget")) << def.path;
  }
  EXPECT_EQ(schema["properties"]["light"]["properties"]["ambient"]["x-widget"], "color");
  EXPECT_EQ(schema["properties"]["material"]["properties"]["shininess"]["maximum"], 512.0);
  EXPECT_EQ(schema["properties"]["texture"]["enum"], json({"checker", "white", "kobe"}));
  // Members in table order, for the controls: light first, its position first.
  EXPECT_EQ(schema["x-order"][0], "light");
  EXPECT_EQ(schema["properties"]["light"]["x-order"],
            json({"position", "ambient", "diffuse", "specular", "marker"}));
}
