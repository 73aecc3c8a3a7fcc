// Frame state → binary and JSON messages (see frame_state.hpp; the layout is documented in
// docs/browser-rendering.md, and the page's web_client/js/render/frame-state.js reads it).
#include "stream/frame_state.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "protocol/messages.hpp"
#include "render/frame_draws.hpp"
#include "render/scene_meshes.hpp"
#include "render/transforms.hpp"

namespace litstream::stream {

namespace {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian");

// Appends plain values as their bytes (the host is little-endian, as the wire is).
class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}
  template <typename T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void put(const glm::vec3& v) {
    for (int i = 0; i < 3; ++i) put(v[i]);
  }

 private:
  std::string& out_;
};

// A model-view matrix made of rotation, translation and one uniform scale, as the wire sends
// it: the scale is the first column's length, the rotation the quaternion of the rest.
struct Similarity {
  glm::quat rotation{1, 0, 0, 0};
  glm::vec3 translation{0.0f};
  float scale = 0.0f;
};

Similarity decompose(const glm::mat4& mv) {
  Similarity s;
  s.translation = glm::vec3(mv[3]);
  s.scale = glm::length(glm::vec3(mv[0]));
  if (s.scale > 0.0f) s.rotation = glm::normalize(glm::quat_cast(glm::mat3(mv) / s.scale));
  return s;
}

// "Smallest three": the quaternion's component of largest magnitude is left out (it is the
// most precise to recompute: at least 1/2), made positive by flipping the sign of the whole
// quaternion (q and -q are the same rotation); the other three go as 16-bit fractions.
struct PackedRotation {
  std::uint8_t dropped = 3;  // 0 x, 1 y, 2 z, 3 w
  std::array<std::int16_t, 3> rest{};
};

PackedRotation pack(const glm::quat& q) {
  const std::array<float, 4> c{q.x, q.y, q.z, q.w};
  PackedRotation p;
  for (std::uint8_t i = 0; i < 4; ++i)
    if (std::abs(c[i]) > std::abs(c[p.dropped])) p.dropped = i;
  const float sign = c[p.dropped] < 0.0f ? -1.0f : 1.0f;
  for (int i = 0, k = 0; i < 4; ++i)
    if (i != p.dropped)
      p.rest[k++] = std::int16_t(std::lround(std::clamp(sign * c[i], -1.0f, 1.0f) * 32767.0f));
  return p;
}

std::uint16_t checked_u16(std::size_t v, const char* what) {
  if (v > 0xffff) throw std::invalid_argument(std::string(what) + " does not fit the frame state");
  return std::uint16_t(v);
}

std::string binary_message(const render::FrameDraws& f, std::uint16_t texture, std::uint64_t seq,
                           std::uint64_t version, double t) {
  std::string out;
  out.reserve(kFrameStateHeaderBytes + f.draws.size() * kFrameStateDrawBytes);
  Writer w(out);
  out.append("LSF1");
  w.put(checked_u16(f.draws.size(), "the number of draws"));
  w.put(texture);
  w.put(double(seq));
  w.put(double(version));
  w.put(t);
  w.put(f.phase);
  w.put(f.deform);
  w.put(checked_u16(std::size_t(f.width), "the width"));
  w.put(checked_u16(std::size_t(f.height), "the height"));
  w.put(f.background);
  w.put(f.marker_colour);
  for (int i = 0; i < 16; ++i) w.put(glm::value_ptr(f.projection)[i]);
  for (const render::Draw& d : f.draws) {
    const Similarity s = decompose(d.model_view);
    const PackedRotation r = pack(s.rotation);
    w.put(std::uint8_t(d.mesh));
    w.put(std::uint8_t(std::uint8_t(d.program) | r.dropped << 4));
    for (const std::int16_t v : r.rest) w.put(v);
    w.put(s.translation);
    w.put(s.scale);
  }
  return out;
}

template <std::size_t N>
std::array<float, N> floats(const float* values) {
  std::array<float, N> out;
  std::copy(values, values + N, out.begin());
  return out;
}
std::array<float, 3> floats(const glm::vec3& v) { return {v.x, v.y, v.z}; }

std::string json_message(const render::FrameDraws& f, const std::string& texture, std::uint64_t seq,
                         std::uint64_t version, double t) {
  protocol::StateMessage m{seq,
                           version,
                           t,
                           f.phase,
                           f.deform,
                           f.width,
                           f.height,
                           texture,
                           floats(f.background),
                           floats(f.marker_colour),
                           floats<16>(glm::value_ptr(f.projection)),
                           {}};
  m.draws.reserve(f.draws.size());
  for (const render::Draw& d : f.draws) {
    m.draws.push_back({render::mesh_name(d.mesh),
                       d.program == render::DrawProgram::Marker ? "marker" : "scene",
                       floats<16>(glm::value_ptr(d.model_view)),
                       floats<9>(glm::value_ptr(render::normal_matrix(d.model_view)))});
  }
  return protocol::wire_text(m);
}

}  // namespace

FrameStatePtr make_frame_state(const params::Params& params, double t, std::uint64_t seq,
                               std::uint64_t version, const std::vector<std::string>& textures,
                               bool with_json) {
  thread_local render::FrameDraws draws;
  render::frame_draws(params, t, draws);
  const auto texture = std::find(textures.begin(), textures.end(), params.texture);
  if (texture == textures.end())
    throw std::invalid_argument("texture \"" + params.texture + "\" is not a known texture");
  auto state = std::make_shared<FrameState>();
  state->seq = seq;
  state->version = version;
  state->time = t;
  state->binary =
      binary_message(draws,
                     checked_u16(std::size_t(texture - textures.begin()), "the texture index"), seq,
                     version, t);
  if (with_json) state->json = json_message(draws, params.texture, seq, version, t);
  return state;
}

}  // namespace litstream::stream
