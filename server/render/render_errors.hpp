// The ways a frame can fail that its caller must tell apart: the frame's own parameters cannot
// be drawn (the renderer is fine), or the GL context is gone (the renderer must be rebuilt).
// Anything else a frame throws is a plain std::runtime_error: cause unknown.
#pragma once

#include <stdexcept>
#include <string>

namespace litstream::render {

// Explained by the frame's parameters, e.g. its texture file cannot be read or decoded. Other
// parameters render as before; the same parameters fail the same way until they (or the
// file) change.
class FrameInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The GL context was lost or reset (GL_KHR_robustness reset status, GL_CONTEXT_LOST,
// EGL_CONTEXT_LOST): no frame can be drawn until the renderer is created again.
class ContextLostError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace litstream::render
