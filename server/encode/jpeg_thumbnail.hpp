// A small copy of a JPEG for the teacher's grid: decoded straight to 1/2, 1/4 or 1/8 of its size
// (TurboJPEG's DCT scaling: the full-size picture is never made), then encoded again. One
// thumbnailer per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace litstream::encode {

struct Thumbnail {
  std::vector<std::uint8_t> jpeg;
  int width = 0;
  int height = 0;
};

class JpegThumbnailer {
 public:
  JpegThumbnailer();
  ~JpegThumbnailer();
  JpegThumbnailer(const JpegThumbnailer&) = delete;
  JpegThumbnailer& operator=(const JpegThumbnailer&) = delete;

  // The largest scale of 1/2, 1/4, 1/8 that is at most `max_width` wide (1/8 if none is), at
  // `quality`. Throws std::runtime_error on a JPEG that does not decode.
  Thumbnail make(const std::uint8_t* jpeg, std::size_t size, int max_width, int quality);

 private:
  void* decoder_;  // tjhandle
  void* encoder_;  // tjhandle
  std::vector<std::uint8_t> pixels_;
};

}  // namespace litstream::encode
