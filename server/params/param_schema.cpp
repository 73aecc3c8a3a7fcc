#include "params/param_schema.hpp"

#include "params/param_json.hpp"

namespace litstream::params {

using nlohmann::json;

namespace {

json leaf_schema(const ParamDef& def, const json& default_value) {
  json s = {{"title", def.title_en},
            {"x-title-ja", def.title_ja},
            {"description", def.description},
            {"default", default_value}};
  // The scene shaders' uniform it feeds: the browser renderer sets uniforms from this.
  if (!def.uniform.empty()) s["x-uniform"] = def.uniform;
  switch (def.kind) {
    case Kind::Number:
      s["type"] = "number";
      s["minimum"] = def.minimum;
      s["maximum"] = def.maximum;
      s["x-widget"] = "slider";
      break;
    case Kind::Integer:
      s["type"] = "integer";
      s["minimum"] = int(def.minimum);
      s["maximum"] = int(def.maximum);
      if (!def.allowed.empty()) s["enum"] = def.allowed;
      s["x-widget"] = def.allowed.empty() ? "slider" : "select";
      break;
    case Kind::Boolean:
      s["type"] = "boolean";
      s["x-widget"] = "toggle";
      break;
    case Kind::Choice:
      s["type"] = "string";
      s["enum"] = def.choices;
      s["x-widget"] = "select";
      break;
    case Kind::Vec3:
    case Kind::Color:
      s["type"] = "array";
      s["minItems"] = 3;
      s["maxItems"] = 3;
      s["items"] = {{"type", "number"}, {"minimum", def.minimum}, {"maximum", def.maximum}};
      s["x-widget"] = def.kind == Kind::Color ? "color" : "vec3";
      break;
  }
  return s;
}

// The schema node for `path`, creating its groups. nlohmann::json sorts keys, so each object
// also lists its members in table order under "x-order", the order the controls should take.
json& group_node(json& root, const std::string& path) {
  json* node = &root;
  std::size_t start = 0;
  const auto member = [](json& object, const std::string& key) -> json& {
    if (!object["properties"].contains(key)) object["x-order"].push_back(key);
    return object["properties"][key];
  };
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
    json& child = member(*node, path.substr(start, dot - start));
    if (child.is_null()) {
      child = {{"type", "object"}, {"additionalProperties", false}, {"properties", json::object()}};
    }
    node = &child;
  }
  return member(*node, path.substr(start));
}

}  // namespace

json json_schema(const ParamTable& table) {
  json root = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
               {"$id", "litstream-params"},
               {"title", "litstream scene parameters"},
               {"type", "object"},
               {"additionalProperties", false},
               {"properties", json::object()}};
  const json defaults = to_json(table, Params{});
  for (const auto& def : table.defs()) {
    group_node(root, def.path) = leaf_schema(def, defaults.at(json::json_pointer(def.pointer())));
  }
  return root;
}

}  // namespace litstream::params
