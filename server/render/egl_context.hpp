// A headless EGL display + OpenGL ES 3.0 context, current on the creating thread. Tries EGL
// devices (real GPU first), then Mesa's surfaceless platform, then the default display. Where
// the display offers EGL_EXT_create_context_robustness the context reports GPU resets.
#pragma once

#include <EGL/egl.h>

#include <optional>
#include <string>
#include <vector>

namespace litstream::render {

class EglContext {
 public:
  // Throws std::runtime_error listing every path tried and why it failed.
  // LITSTREAM_EGL_DEVICE=N (read here, once per context) forces EGL device N.
  // `in_use`: displays that other contexts of this process hold; they are passed over (each
  // context terminates its own display when it ends).
  explicit EglContext(const std::vector<EGLDisplay>& in_use = {});
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  const std::string& path() const { return path_; }  // which path was taken, for logs
  EGLDisplay display() const { return display_; }

  // True when the context was created with reset notification (EGL_LOSE_CONTEXT_ON_RESET_EXT)
  // and GL_KHR_robustness / GL_EXT_robustness gives its reset status.
  bool detects_resets() const { return reset_status_ != nullptr; }
  // Why the context has been reset (guilty / innocent / unknown), or nothing. Cheap: one GL
  // call, or none where resets are not reported.
  std::optional<std::string> reset_reason() const;
  // After a GL error: whether EGL still accepts the context (eglMakeCurrent), or why not,
  // e.g. EGL_CONTEXT_LOST after a power-management event.
  std::optional<std::string> egl_failure() const;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;  // a 1x1 pbuffer, only without surfaceless contexts
  std::string path_;
  unsigned int (*reset_status_)() = nullptr;  // glGetGraphicsResetStatusKHR/EXT, if it works
};

// The name of an EGL error code (eglGetError), e.g. "EGL_BAD_NATIVE_WINDOW"; an unknown code
// as "EGL error 0x" and its hex value, e.g. "EGL error 0x1234".
std::string egl_error_name(EGLint error);

}  // namespace litstream::render
