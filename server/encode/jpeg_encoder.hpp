// JPEG encoding with TurboJPEG: one handle per encoder (one encoder per thread).
#pragma once

#include <cstdint>
#include <vector>

namespace litstream::encode {

class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Encodes RGBA8 pixels into `out` (reused; 4:2:0 chroma). `bottom_up`: rows are stored
  // bottom first, as GL reads them back, and are flipped by TurboJPEG, not copied.
  void encode(const std::uint8_t* rgba, int width, int height, int quality, bool bottom_up,
              std::vector<std::uint8_t>& out);

 private:
  void* handle_;  // tjhandle
};

}  // namespace litstream::encode
