// Procedural textures and JPEG texture decoding (see texture_image.hpp).
#include "render/texture_image.hpp"

#include <turbojpeg.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>

namespace litstream::render {

namespace {

using Colour = glm::vec3;

template <typename F>
TextureImage generate(int width, int height, F colour_at) {
  TextureImage img{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Colour c =
          glm::clamp(colour_at((x + 0.5f) / float(width), (y + 0.5f) / float(height)), 0.0f, 1.0f);
      std::uint8_t* px = &img.rgba[(std::size_t(y) * width + x) * 4];
      px[0] = std::uint8_t(std::lround(c.r * 255));
      px[1] = std::uint8_t(std::lround(c.g * 255));
      px[2] = std::uint8_t(std::lround(c.b * 255));
      px[3] = 255;
    }
  }
  return img;
}

// Deterministic lattice value noise, periodic in x with `period` cells (wraps round a sphere).
float hash(int x, int y) {
  std::uint32_t h = std::uint32_t(x) * 374761393u + std::uint32_t(y) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return float((h ^ (h >> 16)) & 0xffffu) / 65535.0f;
}

float value_noise(float x, float y, int period) {
  const int xi = int(std::floor(x)), yi = int(std::floor(y));
  const float fx = x - float(xi), fy = y - float(yi);
  const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  auto at = [period](int i, int j) { return hash(((i % period) + period) % period, j); };
  const float top = glm::mix(at(xi, yi), at(xi + 1, yi), sx);
  const float bottom = glm::mix(at(xi, yi + 1), at(xi + 1, yi + 1), sx);
  return glm::mix(top, bottom, sy);
}

float fractal_noise(float u, float v, int base_period) {
  float sum = 0, amplitude = 0.5f;
  int period = base_period;
  for (int octave = 0; octave < 5; ++octave) {
    sum += amplitude * value_noise(u * float(period), v * float(period) * 0.5f, period);
    amplitude *= 0.5f;
    period *= 2;
  }
  return sum / 0.96875f;
}

TextureImage checker() {
  return generate(256, 256, [](float u, float v) {
    const bool odd = (int(u * 8) + int(v * 8)) % 2 != 0;
    return odd ? Colour(0.95f, 0.55f, 0.15f) : Colour(0.95f, 0.95f, 0.92f);
  });
}

TextureImage bricks() {
  return generate(256, 256, [](float u, float v) {
    const float rows = 8, cols = 4;
    const int row = int(v * rows);
    const float shifted = u * cols + (row % 2 != 0 ? 0.5f : 0.0f);
    const float bu = shifted - std::floor(shifted), bv = v * rows - float(row);
    const bool mortar = bu < 0.05f || bv < 0.1f;
    if (mortar) return Colour(0.78f, 0.76f, 0.72f);
    const float tint = 0.85f + 0.3f * hash(int(std::floor(shifted)), row) - 0.15f;
    const float grain = 0.9f + 0.2f * value_noise(u * 64, v * 64, 64);
    return Colour(0.62f, 0.24f, 0.16f) * tint * grain;
  });
}

TextureImage earth() {
  return generate(512, 256, [](float u, float v) {
    const float latitude = std::abs(v - 0.5f) * 2;  // 0 equator, 1 pole
    const float height = fractal_noise(u, v, 6) - 0.1f * latitude;
    if (latitude > 0.86f + 0.06f * height) return Colour(0.95f, 0.96f, 0.98f);  // ice
    if (height < 0.5f) {
      const float depth = (0.5f - height) * 2;
      return glm::mix(Colour(0.12f, 0.42f, 0.70f), Colour(0.04f, 0.12f, 0.38f), depth);
    }
    const float h = (height - 0.5f) * 2;
    const Colour lowland = glm::mix(Colour(0.20f, 0.52f, 0.20f), Colour(0.78f, 0.68f, 0.38f),
                                    glm::clamp(1 - latitude * 2.5f, 0.0f, 1.0f) * 0.7f);
    return glm::mix(lowland, Colour(0.48f, 0.38f, 0.28f), glm::clamp(h * 1.6f, 0.0f, 1.0f));
  });
}

struct TjHandle {
  tjhandle h = tjInitDecompress();
  ~TjHandle() {
    if (h) tjDestroy(h);
  }
  TjHandle() = default;
  TjHandle(const TjHandle&) = delete;
  TjHandle& operator=(const TjHandle&) = delete;
};

}  // namespace

std::optional<TextureImage> procedural_texture(std::string_view name) {
  if (name == "checker") return checker();
  if (name == "white") return generate(4, 4, [](float, float) { return Colour(1.0f); });
  if (name == "bricks") return bricks();
  if (name == "earth") return earth();
  return std::nullopt;
}

TextureImage load_jpeg_texture(const std::filesystem::path& file, int max_size) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("texture " + file.string() + ": cannot read the file");
  const std::vector<unsigned char> jpeg{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  TjHandle tj;
  if (!tj.h) throw std::runtime_error("texture " + file.string() + ": tjInitDecompress failed");
  int width = 0, height = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(tj.h, jpeg.data(), static_cast<unsigned long>(jpeg.size()), &width,
                          &height, &subsampling, &colorspace) != 0) {
    throw std::runtime_error("texture " + file.string() +
                             ": not a readable JPEG: " + tjGetErrorStr2(tj.h));
  }
  if (width > max_size || height > max_size) {
    throw std::runtime_error("texture " + file.string() + " is " + std::to_string(width) + "x" +
                             std::to_string(height) + ", larger than the limit of " +
                             std::to_string(max_size) + "x" + std::to_string(max_size));
  }
  TextureImage img{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  if (tjDecompress2(tj.h, jpeg.data(), static_cast<unsigned long>(jpeg.size()), img.rgba.data(),
                    width, 0, height, TJPF_RGBA, TJFLAG_ACCURATEDCT) != 0) {
    throw std::runtime_error("texture " + file.string() +
                             ": JPEG decode failed: " + tjGetErrorStr2(tj.h));
  }
  return img;
}

}  // namespace litstream::render
