#include "bench/link_figures.hpp"

#include <turbojpeg.h>

#include <stdexcept>

#include "encode/downscale.hpp"
#include "encode/jpeg_encoder.hpp"
#include "encode/jpeg_thumbnail.hpp"
#include "stream/tier.hpp"

namespace litstream::bench {

namespace {

using stream::Tier;

// Milliseconds per call of `f`, over `rounds` calls.
template <typename F>
double ms_per_call(int rounds, F&& f) {
  const auto start = Clock::now();
  for (int i = 0; i < rounds; ++i) f();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / rounds;
}

}  // namespace

LinkViewer summarize_link(std::string link, const std::vector<Viewer::Arrival>& frames,
                          Clock::time_point joined, Clock::time_point end) {
  LinkViewer v;
  v.link = std::move(link);
  const auto settled_from = joined + std::chrono::seconds(2);
  std::size_t counted = 0, full = 0, all = 0;
  double bytes = 0;
  std::optional<Tier> last;
  for (const auto& f : frames) {
    if (f.at < joined || f.at >= end) continue;
    ++all;
    full += f.tier == Tier::Full;
    bytes += f.bytes;
    if (f.at >= settled_from) ++counted;
    if (last && f.tier != *last) {
      ++v.changes;
      v.ups += f.tier < *last;
      v.settle_s = std::chrono::duration<double>(f.at - joined).count();
    }
    last = f.tier;
  }
  const double seconds = std::chrono::duration<double>(end - settled_from).count();
  v.fps = seconds > 0 ? counted / seconds : 0;
  v.tier = last ? std::string(stream::tier_name(*last)) : "none";
  v.full_share = all ? double(full) / all : 0;
  v.bytes_per_frame = all ? bytes / all : 0;
  return v;
}

SmallTierCost measure_small_tier(const std::string& full_jpeg, int quality, int rounds) {
  const auto* jpeg = reinterpret_cast<const unsigned char*>(full_jpeg.data());
  const auto size = static_cast<unsigned long>(full_jpeg.size());
  tjhandle dec = tjInitDecompress();
  int w = 0, h = 0, sub = 0, cs = 0;
  std::vector<std::uint8_t> rgba;
  const bool ok = dec && tjDecompressHeader3(dec, jpeg, size, &w, &h, &sub, &cs) == 0 &&
                  (rgba.resize(std::size_t(w) * h * 4),
                   tjDecompress2(dec, jpeg, size, rgba.data(), w, 0, h, TJPF_RGBA, 0) == 0);
  if (dec) tjDestroy(dec);
  if (!ok) throw std::runtime_error("small tier cost: the frame does not decode");
  encode::JpegEncoder encoder;
  encode::JpegThumbnailer thumbnailer;
  std::vector<std::uint8_t> out, half;
  const int small_quality = stream::tier_quality(Tier::Small, quality);
  SmallTierCost c;
  c.full_ms = ms_per_call(rounds, [&] { encoder.encode(rgba.data(), w, h, quality, true, out); });
  c.box_ms = ms_per_call(rounds, [&] {
    encode::downscale_half(rgba.data(), w, h, half);
    encoder.encode(half.data(), w / 2, h / 2, small_quality, true, out);
  });
  c.box_bytes = double(out.size());
  encode::Thumbnail t;
  c.dct_ms = ms_per_call(rounds, [&] { t = thumbnailer.make(jpeg, size, w / 2, small_quality); });
  c.dct_bytes = double(t.jpeg.size());
  return c;
}

}  // namespace litstream::bench
