// Test support: the shader sources the shader tests send (docs/api.md, "A room's own shader"),
// and the lecture's own files as the server reads them from shaders/.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace litstream::itest {

// The lecture's shaders/NAME (lighting.glsl, deform.glsl, …), as the server has it.
inline std::string lecture_file(const std::string& name) {
  std::ifstream in(std::string(LITSTREAM_SOURCE_DIR) + "/shaders/" + name, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Ambient only, the first of the lecture's steps: every surface lit by La * Ka alone.
inline const std::string kAmbient =
    "precision highp float;\n"
    "uniform vec3 uAmbientLightColor;\n"
    "uniform vec3 uAmbientReflection;\n"
    "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n"
    "  return uAmbientLightColor * uAmbientReflection;\n"
    "}\n";

// Line 4 refers to a name nobody declares (column 24).
inline const std::string kUndeclared =
    "precision highp float;\n"
    "// a comment line\n"
    "vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n"
    "  return positionEye * brightness;\n"
    "}\n";

}  // namespace litstream::itest
