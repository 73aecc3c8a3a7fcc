// EGL display selection and ES 3.0 context creation (see egl_context.hpp).
#include "render/egl_context.hpp"

#include <EGL/eglext.h>
#include <GLES3/gl3.h>
// gl2ext.h needs the types of gl3.h: its own block, so that sorting keeps it second.
#include <GLES2/gl2ext.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "log.hpp"

namespace litstream::render {

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    // Not EGL 1.5 core: from EGL_EXT_device_base, which the device path uses.
    case EGL_BAD_DEVICE_EXT: return "EGL_BAD_DEVICE_EXT";
    default: {
      char hex[32];
      std::snprintf(hex, sizeof hex, "EGL error 0x%x", static_cast<unsigned>(e));
      return hex;
    }
  }
}

namespace {

// Display set-up and tear-down, one at a time in this process: with several render threads one
// may end its context (eglTerminate) while another makes one (eglInitialize), and EGL
// implementations keep process-wide display state that such overlaps have been seen to break
// (maplibre-native#4332 serialises the same calls for the same reason).
std::mutex& display_lifecycle_mutex() {
  static std::mutex m;
  return m;
}

// True when the space-separated extension list `list` names `name` (whole words only:
// "EGL_KHR_surfaceless_context" is not found in "EGL_KHR_surfaceless_context_foo"). Used only
// to fill the flag structs below, once per string.
bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t len = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += len) {
    if ((p == list || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return true;
  }
  return false;
}

// The extensions this file acts on, read once from each extension string (as Filament's
// PlatformEGL does): client extensions (eglQueryString(EGL_NO_DISPLAY)), those of one EGL
// device, of one initialized display, and of the current GL context.
struct ClientExtensions {
  bool EXT_platform_device = false;
  bool EXT_device_enumeration = false;
  bool MESA_platform_surfaceless = false;

  static ClientExtensions query() {
    const char* list = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    ClientExtensions e;
    e.EXT_platform_device = has_extension(list, "EGL_EXT_platform_device");
    e.EXT_device_enumeration = has_extension(list, "EGL_EXT_device_enumeration");
    e.MESA_platform_surfaceless = has_extension(list, "EGL_MESA_platform_surfaceless");
    return e;
  }
};

struct DeviceExtensions {
  bool MESA_device_software = false;

  static DeviceExtensions from(const char* list) {
    DeviceExtensions e;
    e.MESA_device_software = has_extension(list, "EGL_MESA_device_software");
    return e;
  }
};

struct DisplayExtensions {
  bool KHR_surfaceless_context = false;
  bool EXT_create_context_robustness = false;

  static DisplayExtensions query(EGLDisplay display) {  // after eglInitialize
    const char* list = eglQueryString(display, EGL_EXTENSIONS);
    DisplayExtensions e;
    e.KHR_surfaceless_context = has_extension(list, "EGL_KHR_surfaceless_context");
    e.EXT_create_context_robustness = has_extension(list, "EGL_EXT_create_context_robustness");
    return e;
  }
};

struct GlExtensions {
  bool KHR_robustness = false;
  bool EXT_robustness = false;

  static GlExtensions query() {  // with a current context
    const auto* list = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
    GlExtensions e;
    e.KHR_robustness = has_extension(list, "GL_KHR_robustness");
    e.EXT_robustness = has_extension(list, "GL_EXT_robustness");
    return e;
  }
};

// One candidate display: how to get it and what to call it in the log.
struct Candidate {
  std::string name;
  EGLDisplay display = EGL_NO_DISPLAY;
};

struct DeviceFns {
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
};

DeviceFns load_device_fns() {
  DeviceFns f;
  f.query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  f.query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  f.get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  return f;
}

// EGL devices in preference order: hardware before Mesa's software device, or only the
// device LITSTREAM_EGL_DEVICE names. Appends to `failures` when the path is unusable.
std::vector<Candidate> device_candidates(const ClientExtensions& client,
                                         std::vector<std::string>& failures) {
  std::vector<Candidate> out;
  if (!client.EXT_platform_device || !client.EXT_device_enumeration) {
    failures.push_back("EGL_EXT_platform_device: not supported by the EGL client library");
    return out;
  }
  const DeviceFns f = load_device_fns();
  if (!f.query_devices || !f.get_platform_display) {
    failures.push_back("EGL_EXT_platform_device: entry points missing");
    return out;
  }
  EGLint count = 0;
  if (!f.query_devices(0, nullptr, &count) || count <= 0) {
    failures.push_back("EGL_EXT_platform_device: no devices");
    return out;
  }
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  // Mesa rescans its devices on every call, so the list can change between the two calls:
  // count becomes the number actually filled in.
  f.query_devices(count, devices.data(), &count);

  std::optional<int> forced;
  if (const char* env = std::getenv("LITSTREAM_EGL_DEVICE"); env && *env) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (*end != '\0' || n < 0 || n >= count) {
      failures.push_back("EGL_EXT_platform_device: LITSTREAM_EGL_DEVICE=" + std::string(env) +
                         " is not a device index in [0, " + std::to_string(count - 1) + "]");
      log::warn("render", failures.back());
      return out;
    }
    forced = int(n);
  }
  std::vector<Candidate> software;
  for (int i = 0; i < count; ++i) {
    if (forced && *forced != i) continue;
    // eglQueryDeviceStringEXT (EGL_EXT_device_query) may be missing: the device then counts
    // as hardware. libglvnd lists each vendor library's devices in turn, so Mesa's software
    // (llvmpipe) device can come before another vendor's GPU: devices marked
    // EGL_MESA_device_software are moved behind every other one.
    const DeviceExtensions ext = DeviceExtensions::from(
        f.query_device_string ? f.query_device_string(devices[std::size_t(i)], EGL_EXTENSIONS)
                              : nullptr);
    const bool is_software = ext.MESA_device_software;
    Candidate c;
    c.name = "EGL_EXT_platform_device #" + std::to_string(i) + (is_software ? " (software)" : "");
    c.display = f.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[std::size_t(i)], nullptr);
    if (c.display == EGL_NO_DISPLAY) {
      failures.push_back(c.name +
                         ": eglGetPlatformDisplayEXT failed: " + egl_error_name(eglGetError()));
      continue;
    }
    (is_software ? software : out).push_back(std::move(c));
  }
  for (auto& c : software) out.push_back(std::move(c));
  return out;
}

// An ES 3.0 context that reports GPU resets where the display can (the application must then
// make a new one: GL_KHR_robustness), else a plain one.
EGLContext create_es3_context(EGLDisplay display, const DisplayExtensions& ext, EGLConfig config,
                              bool& reports_resets) {
  reports_resets = false;
  if (ext.EXT_create_context_robustness) {
    // Reset notification only: robust buffer access would add bounds checks to every draw.
    const EGLint robust[] = {EGL_CONTEXT_MAJOR_VERSION,
                             3,
                             EGL_CONTEXT_MINOR_VERSION,
                             0,
                             EGL_CONTEXT_OPENGL_RESET_NOTIFICATION_STRATEGY_EXT,
                             EGL_LOSE_CONTEXT_ON_RESET_EXT,
                             EGL_NONE};
    if (EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, robust);
        ctx != EGL_NO_CONTEXT) {
      reports_resets = true;
      return ctx;
    }
    // A display may list the extension and still refuse the attribute for this config (the
    // driver cannot report resets): fall back to a plain context rather than fail the path.
    log::debug("render", "no context with reset notification: " + egl_error_name(eglGetError()));
  }
  const EGLint plain[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  return eglCreateContext(display, config, EGL_NO_CONTEXT, plain);
}

// glGetGraphicsResetStatus of the current context, when it has one and is set to report
// resets (GL_LOSE_CONTEXT_ON_RESET); null otherwise.
unsigned int (*reset_status_function())() {
  const GlExtensions ext = GlExtensions::query();
  const char* name = ext.KHR_robustness   ? "glGetGraphicsResetStatusKHR"
                     : ext.EXT_robustness ? "glGetGraphicsResetStatusEXT"
                                          : nullptr;
  if (!name) return nullptr;
  // The EGL attribute was accepted, but whether the GL context really loses itself on reset
  // is only known from GL: ask it, and take a GL error (the enum unknown) as "no".
  GLint strategy = 0;
  glGetIntegerv(GL_RESET_NOTIFICATION_STRATEGY_KHR, &strategy);
  if (glGetError() != GL_NO_ERROR || strategy != GL_LOSE_CONTEXT_ON_RESET_KHR) return nullptr;
  return reinterpret_cast<unsigned int (*)()>(eglGetProcAddress(name));
}

// Every display to try, best first: EGL devices (real GPUs before software), Mesa's surfaceless
// platform, the default display. Displays that cannot even be had are noted in `failures`.
std::vector<Candidate> candidates(std::vector<std::string>& failures) {
  // Without EGL_EXT_client_extensions the client string is NULL: no flag is set, and only the
  // default display is tried.
  const ClientExtensions client = ClientExtensions::query();
  std::vector<Candidate> out = device_candidates(client, failures);
  if (client.MESA_platform_surfaceless) {
    const DeviceFns f = load_device_fns();
    EGLDisplay d = f.get_platform_display ? f.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                                                   EGL_DEFAULT_DISPLAY, nullptr)
                                          : EGL_NO_DISPLAY;
    if (d != EGL_NO_DISPLAY) {
      out.push_back({"EGL_MESA_platform_surfaceless", d});
    } else {
      failures.push_back("EGL_MESA_platform_surfaceless: no display: " +
                         egl_error_name(eglGetError()));
    }
  } else {
    failures.push_back("EGL_MESA_platform_surfaceless: not supported by the EGL client library");
  }
  if (EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY); d != EGL_NO_DISPLAY) {
    out.push_back({"default display", d});
  } else {
    failures.push_back("default display: eglGetDisplay failed: " + egl_error_name(eglGetError()));
  }
  return out;
}

// An ES 3 context on `c`'s display, current on this thread; or nothing, with why in `failures`
// (and the display released again).
struct OpenContext {
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  // a 1x1 pbuffer, only without surfaceless contexts
  bool reports_resets = false;
};
std::optional<OpenContext> open_context(const Candidate& c, std::vector<std::string>& failures) {
  auto fail = [&](const std::string& what) {
    failures.push_back(c.name + ": " + what + ": " + egl_error_name(eglGetError()));
  };
  EGLint major = 0, minor = 0;
  if (!eglInitialize(c.display, &major, &minor)) {
    fail("eglInitialize failed");
    return std::nullopt;
  }
  // From here on a failure must release the display again.
  auto give_up = [&](const std::string& what) {
    fail(what);
    eglTerminate(c.display);
    return std::nullopt;
  };
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return give_up("eglBindAPI(EGL_OPENGL_ES_API) failed");
  const DisplayExtensions ext = DisplayExtensions::query(c.display);
  const bool surfaceless = ext.KHR_surfaceless_context;
  // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, and device and surfaceless displays have no
  // window configs: ask for no surface type at all when no surface will be made.
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   surfaceless ? 0 : EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_ES3_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (!eglChooseConfig(c.display, config_attribs, &config, 1, &num_configs) || num_configs < 1)
    return give_up("no OpenGL ES 3 config");
  OpenContext out;
  out.context = create_es3_context(c.display, ext, config, out.reports_resets);
  if (out.context == EGL_NO_CONTEXT) return give_up("eglCreateContext (ES 3.0) failed");
  if (!surfaceless) {  // without EGL_KHR_surfaceless_context, current needs a surface
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    out.surface = eglCreatePbufferSurface(c.display, config, pbuffer_attribs);
    if (out.surface == EGL_NO_SURFACE) {
      eglDestroyContext(c.display, out.context);
      return give_up("no surfaceless context and eglCreatePbufferSurface failed");
    }
  }
  if (!eglMakeCurrent(c.display, out.surface, out.surface, out.context)) {
    if (out.surface != EGL_NO_SURFACE) eglDestroySurface(c.display, out.surface);
    eglDestroyContext(c.display, out.context);
    return give_up("eglMakeCurrent failed");
  }
  return out;
}

}  // namespace

EglContext::EglContext(const std::vector<EGLDisplay>& in_use) {
  std::lock_guard lifecycle(display_lifecycle_mutex());
  std::vector<std::string> failures;
  for (const auto& c : candidates(failures)) {
    if (std::find(in_use.begin(), in_use.end(), c.display) != in_use.end()) {
      failures.push_back(c.name + ": in use by another renderer of this process");
      continue;
    }
    const auto opened = open_context(c, failures);
    if (!opened) continue;
    display_ = c.display;
    context_ = opened->context;
    surface_ = opened->surface;
    path_ = c.name + (opened->surface == EGL_NO_SURFACE ? "" : " (pbuffer)");
    if (opened->reports_resets) reset_status_ = reset_status_function();
    for (const auto& f : failures) log::debug("render", "EGL path not taken: " + f);
    return;
  }
  std::string message = "no usable EGL display for OpenGL ES 3.0; tried:";
  for (const auto& f : failures) message += "\n  " + f;
  throw std::runtime_error(message);
}

std::optional<std::string> EglContext::reset_reason() const {
  if (!reset_status_) return std::nullopt;
  switch (reset_status_()) {
    case GL_NO_ERROR: return std::nullopt;
    case GL_GUILTY_CONTEXT_RESET_KHR: return "GL context reset, caused by this context";
    case GL_INNOCENT_CONTEXT_RESET_KHR: return "GL context reset, caused by another context";
    default: return "GL context reset, cause unknown";
  }
}

std::optional<std::string> EglContext::egl_failure() const {
  if (eglMakeCurrent(display_, surface_, surface_, context_)) return std::nullopt;
  return "eglMakeCurrent failed: " + egl_error_name(eglGetError());
}

EglContext::~EglContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  std::lock_guard lifecycle(display_lifecycle_mutex());
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace litstream::render
