#include "encode/jpeg_encoder.hpp"

#include <turbojpeg.h>

#include <stdexcept>
#include <string>

namespace litstream::encode {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (!handle_) throw std::runtime_error(std::string("tjInitCompress: ") + tjGetErrorStr2(nullptr));
}

JpegEncoder::~JpegEncoder() { tjDestroy(static_cast<tjhandle>(handle_)); }

void JpegEncoder::encode(const std::uint8_t* rgba, int width, int height, int quality,
                         bool bottom_up, std::vector<std::uint8_t>& out) {
  // Compress straight into `out`, sized for the worst case once, so no frame allocates.
  const unsigned long bound = tjBufSize(width, height, TJSAMP_420);
  if (out.size() < bound) out.resize(bound);
  unsigned char* dest = out.data();
  unsigned long size = bound;
  const int flags = TJFLAG_NOREALLOC | TJFLAG_FASTDCT | (bottom_up ? TJFLAG_BOTTOMUP : 0);
  if (tjCompress2(static_cast<tjhandle>(handle_), rgba, width, 0, height, TJPF_RGBA, &dest, &size,
                  TJSAMP_420, quality, flags) != 0) {
    throw std::runtime_error(std::string("JPEG encode failed: ") +
                             tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  }
  out.resize(size);
}

}  // namespace litstream::encode
