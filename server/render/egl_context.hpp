// A headless EGL display + OpenGL ES 3.0 context, current on the creating thread. Tries EGL
// devices (real GPU first), then Mesa's surfaceless platform, then the default display.
#pragma once

#include <EGL/egl.h>

#include <string>

namespace litstream::render {

class EglContext {
 public:
  // Throws std::runtime_error listing every path tried and why it failed.
  // LITSTREAM_EGL_DEVICE=N (read here, once per context) forces EGL device N.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  const std::string& path() const { return path_; }  // which path was taken, for logs

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;  // a 1x1 pbuffer, only without surfaceless contexts
  std::string path_;
};

}  // namespace litstream::render
