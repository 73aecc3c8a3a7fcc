// The offscreen framebuffer: RGBA8 + depth24 renderbuffers, optionally multisampled and
// resolved with glBlitFramebuffer. Recreated only when the size or sample count changes.
#pragma once

#include "render/gl_handles.hpp"

namespace litstream::render {

class RenderTarget {
 public:
  // Makes sure the buffers match; binds the framebuffer to draw into. Samples above
  // GL_MAX_SAMPLES are clamped. Throws std::runtime_error when the FBO is incomplete.
  void begin(int width, int height, int samples);
  // Resolves multisampling (if any) and binds the single-sample FBO for glReadPixels.
  void resolve();

  int samples() const { return samples_; }

 private:
  void rebuild(int width, int height, int samples);

  int width_ = 0, height_ = 0, samples_ = -1;
  GlFramebuffer resolved_fbo_;
  GlRenderbuffer resolved_colour_, resolved_depth_;
  GlFramebuffer msaa_fbo_;
  GlRenderbuffer msaa_colour_, msaa_depth_;
};

}  // namespace litstream::render
