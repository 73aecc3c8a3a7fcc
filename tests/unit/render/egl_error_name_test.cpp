// EGL error names as they appear in logs and exceptions: every EGL 1.5 error by name, any
// other code as its hex value. No display needed.
#include <gtest/gtest.h>

#include "render/egl_context.hpp"

namespace litstream::render {
namespace {

TEST(EglErrorName, NamesEveryEgl15Error) {
  const std::pair<EGLint, const char*> errors[] = {
      {0x3000, "EGL_SUCCESS"},           {0x3001, "EGL_NOT_INITIALIZED"},
      {0x3002, "EGL_BAD_ACCESS"},        {0x3003, "EGL_BAD_ALLOC"},
      {0x3004, "EGL_BAD_ATTRIBUTE"},     {0x3005, "EGL_BAD_CONFIG"},
      {0x3006, "EGL_BAD_CONTEXT"},       {0x3007, "EGL_BAD_CURRENT_SURFACE"},
      {0x3008, "EGL_BAD_DISPLAY"},       {0x3009, "EGL_BAD_MATCH"},
      {0x300A, "EGL_BAD_NATIVE_PIXMAP"}, {0x300B, "EGL_BAD_NATIVE_WINDOW"},
      {0x300C, "EGL_BAD_PARAMETER"},     {0x300D, "EGL_BAD_SURFACE"},
      {0x300E, "EGL_CONTEXT_LOST"},
  };
  for (const auto& [code, name] : errors) EXPECT_EQ(egl_error_name(code), name) << code;
  EXPECT_EQ(egl_error_name(0x322B), "EGL_BAD_DEVICE_EXT");  // the device path can raise it
}

TEST(EglErrorName, UnknownCodeInHex) {
  EXPECT_EQ(egl_error_name(0x1234), "EGL error 0x1234");
  EXPECT_EQ(egl_error_name(0x300F), "EGL error 0x300f");
  EXPECT_EQ(egl_error_name(0), "EGL error 0x0");
}

}  // namespace
}  // namespace litstream::render
