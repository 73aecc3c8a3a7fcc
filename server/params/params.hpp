// The scene parameters a client may change: the C++ state. Defaults live here, once; names,
// ranges, labels and descriptions live in param_table.cpp, which every reader/writer uses.
#pragma once

#include <array>
#include <string>

namespace litstream::params {

using Vec3 = std::array<double, 3>;

struct Params {
  struct Light {
    Vec3 position{1.3, 1.0,
                  -2.6};  // eye coordinates (the camera sits at the origin, looking down -z)
    Vec3 ambient{0.2, 0.2, 0.2};
    Vec3 diffuse{0.8, 0.8, 0.8};
    Vec3 specular{1.0, 1.0, 1.0};
    bool marker = true;
    bool operator==(const Light&) const = default;
  } light;
  struct Material {
    Vec3 ambient{1.0, 1.0, 1.0};
    Vec3 diffuse{1.0, 1.0, 1.0};
    Vec3 specular{1.0, 1.0, 1.0};
    double shininess = 32.0;
    std::string specular_model = "phong";  // "phong" | "blinn"
    bool operator==(const Material&) const = default;
  } material;
  std::string shading = "vertex";  // "vertex" (the lecture's vLightWeighting) | "fragment"
  std::string model = "spiral";    // "sphere" | "cube" | "torus" | "spiral"
  std::string texture = "checker";
  struct Animation {
    bool playing = true;
    double speed = 1.0;
    double deform = 0.15;  // amplitude of the vertex + normal deformation (lecture sample _01)
    bool operator==(const Animation&) const = default;
  } animation;
  struct Camera {
    double distance = 6.0;
    double fov = 45.0;        // vertical field of view, degrees
    double elevation = 20.0;  // degrees the scene is tilted towards the camera
    double azimuth = 0.0;     // degrees the scene is turned about its vertical axis
    bool operator==(const Camera&) const = default;
  } camera;
  struct Stream {
    int width = 640;
    int height = 480;
    int fps = 30;
    int quality = 80;
    bool operator==(const Stream&) const = default;
  } stream;
  struct Render {
    int samples = 0;  // multisampling: 0, 2 or 4
    Vec3 background{0.06, 0.07, 0.10};
    bool operator==(const Render&) const = default;
  } render;

  bool operator==(const Params&) const = default;
};

}  // namespace litstream::params
