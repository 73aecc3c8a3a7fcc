#include "encode/jpeg_thumbnail.hpp"

#include <turbojpeg.h>

#include <stdexcept>
#include <string>

namespace litstream::encode {

JpegThumbnailer::JpegThumbnailer() : decoder_(tjInitDecompress()), encoder_(tjInitCompress()) {
  if (!decoder_ || !encoder_) {
    if (decoder_) tjDestroy(static_cast<tjhandle>(decoder_));
    if (encoder_) tjDestroy(static_cast<tjhandle>(encoder_));
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(nullptr));
  }
}

JpegThumbnailer::~JpegThumbnailer() {
  tjDestroy(static_cast<tjhandle>(decoder_));
  tjDestroy(static_cast<tjhandle>(encoder_));
}

Thumbnail JpegThumbnailer::make(const std::uint8_t* jpeg, std::size_t size, int max_width,
                                int quality) {
  const auto dec = static_cast<tjhandle>(decoder_);
  int width = 0, height = 0, subsampling = 0, colourspace = 0;
  if (tjDecompressHeader3(dec, jpeg, static_cast<unsigned long>(size), &width, &height,
                          &subsampling, &colourspace) != 0)
    throw std::runtime_error(std::string("thumbnail: not a JPEG: ") + tjGetErrorStr2(dec));
  int denom = 2;  // the DCT scalings every TurboJPEG has: 1/2, 1/4, 1/8
  while (denom < 8 && TJSCALED(width, (tjscalingfactor{1, denom})) > max_width) denom *= 2;
  const tjscalingfactor scale{1, denom};
  Thumbnail t;
  t.width = TJSCALED(width, scale);
  t.height = TJSCALED(height, scale);
  pixels_.resize(static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) * 3);
  if (tjDecompress2(dec, jpeg, static_cast<unsigned long>(size), pixels_.data(), t.width, 0,
                    t.height, TJPF_RGB, TJFLAG_FASTDCT) != 0)
    throw std::runtime_error(std::string("thumbnail: decode failed: ") + tjGetErrorStr2(dec));
  const auto enc = static_cast<tjhandle>(encoder_);
  unsigned char* out = nullptr;
  unsigned long out_size = 0;
  if (tjCompress2(enc, pixels_.data(), t.width, 0, t.height, TJPF_RGB, &out, &out_size, TJSAMP_420,
                  quality, TJFLAG_FASTDCT) != 0) {
    tjFree(out);
    throw std::runtime_error(std::string("thumbnail: encode failed: ") + tjGetErrorStr2(enc));
  }
  t.jpeg.assign(out, out + out_size);
  tjFree(out);
  return t;
}

}  // namespace litstream::encode
