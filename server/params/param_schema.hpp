// JSON Schema (draft 2020-12) of the parameter document, derived from the table; the web
// client builds its controls from it (GET /api/schema).
#pragma once

#include <nlohmann/json.hpp>

#include "params/param_table.hpp"

namespace litstream::params {

// Each leaf carries title (English), "x-title-ja" (Japanese), description, default, and
// "x-widget": "color" | "vec3" | "slider" | "toggle" | "select".
nlohmann::json json_schema(const ParamTable& table);

}  // namespace litstream::params
