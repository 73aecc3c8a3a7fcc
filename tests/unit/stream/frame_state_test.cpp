// Frame states (docs/browser-rendering.md): the binary form, read back here by its documented
// layout, gives every draw's model-view and normal matrix as the renderer uses them; the JSON
// form carries the same; every model places its objects by rotation, translation and one
// uniform scale (what the binary form can carry); and a room sends frame states to browser
// viewers only, JPEG frames to the others, and renders nothing when all draw themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include <glm/gtc/type_ptr.hpp>

#include "render/frame_draws.hpp"
#include "render/scene_meshes.hpp"
#include "render/transforms.hpp"
#include "stream/frame_state.hpp"
#include "stream/metrics.hpp"
#include "stream/room.hpp"

namespace litstream::stream {
namespace {

const std::vector<std::string> kStateTextures{"checker", "white", "bricks", "earth"};

template <typename T>
T read_le(const std::string& bytes, std::size_t at) {
  T v;
  EXPECT_LE(at + sizeof(T), bytes.size());
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}

// One draw of the binary form, as the page builds it: MV = T * R * S, N = R.
struct DecodedStateDraw {
  int mesh, program;
  glm::mat4 mv;
  glm::mat3 normal;
};

DecodedStateDraw decode_state_draw(const std::string& bytes, std::size_t at) {
  const int flags = read_le<std::uint8_t>(bytes, at + 1);
  DecodedStateDraw d{read_le<std::uint8_t>(bytes, at), flags & 15, {}, {}};
  // x y z w with the one of index `flags >> 4` left out (the largest, >= 0)
  const int dropped = flags >> 4;
  double q[4];
  double sum = 0.0;
  for (int i = 0, k = 0; i < 4; ++i) {
    if (i == dropped) continue;
    q[i] = read_le<std::int16_t>(bytes, at + 2 + 2 * k++) / 32767.0;
    sum += q[i] * q[i];
  }
  q[dropped] = std::sqrt(std::max(0.0, 1.0 - sum));
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const glm::dmat3 r{{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)},
                     {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)},
                     {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)}};
  const glm::vec3 t{read_le<float>(bytes, at + 8), read_le<float>(bytes, at + 12),
                    read_le<float>(bytes, at + 16)};
  const float s = read_le<float>(bytes, at + 20);
  d.normal = glm::mat3(r);
  d.mv = glm::mat4(glm::mat3(r) * s);
  d.mv[3] = glm::vec4(t, 1.0f);
  return d;
}

params::Params state_params(const std::string& model) {
  params::Params p;
  p.model = model;
  p.texture = "bricks";
  return p;
}

TEST(FrameState, EveryModelIsPlacedByRotationTranslationAndUniformScale) {
  for (const std::string model : {"sphere", "cube", "torus", "spiral"}) {
    for (const double t : {0.0, 1.7, 12.25}) {
      render::FrameDraws f;
      render::frame_draws(state_params(model), t, f);
      for (const auto& d : f.draws) {
        const glm::mat3 m(d.model_view);
        const float s = glm::length(m[0]);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(glm::length(m[i]), s, 1e-5f * std::max(1.0f, s)) << model << " t=" << t;
          for (int j = i + 1; j < 3; ++j)
            EXPECT_NEAR(glm::dot(m[i], m[j]), 0.0f, 1e-5f * std::max(1.0f, s * s)) << model;
        }
        EXPECT_GT(glm::determinant(m), -1e-6f) << model << ": a mirror cannot be sent";
        for (int c = 0; c < 4; ++c) EXPECT_EQ(d.model_view[c][3], c == 3 ? 1.0f : 0.0f) << model;
      }
    }
  }
}

TEST(FrameState, BinaryFormGivesTheRenderersMatricesByItsDocumentedLayout) {
  for (const std::string model : {"sphere", "cube", "torus", "spiral"}) {
    const params::Params p = state_params(model);
    const double t = 3.3;
    const auto state = make_frame_state(p, t, 41, 7, kStateTextures, false);
    render::FrameDraws f;
    render::frame_draws(p, t, f);
    const std::string& b = state->binary;
    ASSERT_EQ(b.size(), kFrameStateHeaderBytes + f.draws.size() * kFrameStateDrawBytes);
    EXPECT_EQ(b.substr(0, 4), "LSF1");
    EXPECT_EQ(read_le<std::uint16_t>(b, 4), f.draws.size());
    EXPECT_EQ(read_le<std::uint16_t>(b, 6), 2);  // "bricks"
    EXPECT_EQ(read_le<double>(b, 8), 41.0);
    EXPECT_EQ(read_le<double>(b, 16), 7.0);
    EXPECT_EQ(read_le<double>(b, 24), t);
    EXPECT_FLOAT_EQ(read_le<float>(b, 32), float(p.animation.speed * t));
    EXPECT_FLOAT_EQ(read_le<float>(b, 36), float(p.animation.deform));
    EXPECT_EQ(read_le<std::uint16_t>(b, 40), p.stream.width);
    EXPECT_EQ(read_le<std::uint16_t>(b, 42), p.stream.height);
    EXPECT_FLOAT_EQ(read_le<float>(b, 44), float(p.render.background[0]));
    EXPECT_FLOAT_EQ(read_le<float>(b, 56), f.marker_colour.r);
    for (int i = 0; i < 16; ++i)
      EXPECT_EQ(read_le<float>(b, 68 + 4 * i), glm::value_ptr(f.projection)[i]);
    for (std::size_t k = 0; k < f.draws.size(); ++k) {
      const DecodedStateDraw d =
          decode_state_draw(b, kFrameStateHeaderBytes + k * kFrameStateDrawBytes);
      EXPECT_EQ(d.mesh, int(f.draws[k].mesh));
      EXPECT_EQ(d.program, int(f.draws[k].program));
      // A vertex at the object's radius lands within 1e-4 units of where the renderer puts it
      // (about 1/200 of a pixel at 640x480): the rotation's 16 bits.
      const glm::mat4& want = f.draws[k].model_view;
      const float scale = glm::length(glm::vec3(want[0]));
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r)
          EXPECT_NEAR(d.mv[c][r], want[c][r],
                      c == 3 ? 1e-6f * std::abs(want[c][r]) + 1e-6f
                             : 1e-4f * std::max(scale, 1e-3f))
              << model << " draw " << k << " [" << c << "][" << r << "]";
      // The shader normalises N * n: N = R points every normal where the renderer's does.
      if (scale > 1e-3f) {
        const glm::mat3 n = render::normal_matrix(want);
        for (const glm::vec3 normal : {glm::vec3(1, 0, 0), glm::vec3(0.3f, -0.8f, 0.5f)}) {
          // |a x b| of unit vectors: the sine of the angle (acos near 1 has no float precision)
          const float angle = glm::length(
              glm::cross(glm::normalize(n * normal), glm::normalize(d.normal * normal)));
          EXPECT_LT(angle, 1e-4f) << model << " draw " << k;
        }
      }
    }
  }
}

TEST(FrameState, JsonFormHasTheSameDrawsWithFullMatrices) {
  const params::Params p = state_params("spiral");
  const auto state = make_frame_state(p, 2.0, 5, 3, kStateTextures, true);
  render::FrameDraws f;
  render::frame_draws(p, 2.0, f);
  const auto j = nlohmann::json::parse(state->json);
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["seq"], 5);
  EXPECT_EQ(j["version"], 3);
  EXPECT_EQ(j["texture"], "bricks");
  ASSERT_EQ(j["draws"].size(), f.draws.size());
  for (std::size_t i = 0; i < f.draws.size(); ++i)
    EXPECT_EQ(j["draws"][i]["mesh"], render::mesh_name(f.draws[i].mesh)) << i;
  EXPECT_EQ(j["draws"].back()["program"], "marker");
  for (int i = 0; i < 16; ++i)
    EXPECT_EQ(j["draws"][3]["mv"][i].get<float>(), glm::value_ptr(f.draws[3].model_view)[i]);
  EXPECT_TRUE(make_frame_state(p, 2.0, 5, 3, kStateTextures, false)->json.empty());
}

TEST(FrameState, WhatTheBinaryFormCannotCarryIsRefusedWithTheReason) {
  params::Params p;
  p.texture = "seigaiha";
  try {
    make_frame_state(p, 0.0, 1, 1, kStateTextures, false);
    FAIL() << "an unknown texture was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seigaiha"), std::string::npos);
  }
}

struct ModeViewer : Subscriber {
  explicit ModeViewer(ViewMode m) : mode(m) {}
  ViewMode mode;
  std::vector<FramePtr> frames;
  std::vector<FrameStatePtr> states;
  ViewMode view_mode() const override { return mode; }
  void on_frame(FramePtr f) override { frames.push_back(std::move(f)); }
  void on_frame_state(FrameStatePtr s) override { states.push_back(std::move(s)); }
  void on_params(ParamsStatePtr) override {}
};

TEST(FrameState, ARoomOfBrowserViewersAsksForNoPixels) {
  params::ParamTable table;
  Metrics metrics;
  Room room("r", table, metrics, [] {});
  auto browser = std::make_shared<ModeViewer>(ViewMode::Browser);
  auto json = std::make_shared<ModeViewer>(ViewMode::BrowserJson);
  room.subscribe(browser);
  room.subscribe(json);
  auto job = room.begin_render(std::chrono::steady_clock::now());
  ASSERT_TRUE(job);
  EXPECT_FALSE(job->pixels);
  EXPECT_TRUE(job->states);
  EXPECT_TRUE(job->json_states);

  auto jpeg = std::make_shared<ModeViewer>(ViewMode::Server);
  room.subscribe(jpeg);
  room.redraw();
  job = room.begin_render(std::chrono::steady_clock::now() + std::chrono::seconds(1));
  ASSERT_TRUE(job);
  EXPECT_TRUE(job->pixels);

  auto state = std::make_shared<FrameState>();
  state->seq = job->seq;
  room.publish_state(state, true);
  auto frame = std::make_shared<Frame>();
  frame->seq = job->seq;
  room.publish(frame);
  EXPECT_EQ(browser->states.size(), 1u);
  EXPECT_EQ(json->states.size(), 1u);
  EXPECT_TRUE(browser->frames.empty());
  EXPECT_EQ(jpeg->frames.size(), 1u);
  EXPECT_TRUE(jpeg->states.empty());
}

}  // namespace
}  // namespace litstream::stream
