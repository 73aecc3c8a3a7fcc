// Test-only faults that make the renderer's real recovery code run where a real fault cannot
// be caused (llvmpipe never loses its context). Read once at start from
// LITSTREAM_FAULT_INJECT, a comma-separated list:
//   context-lost-after:N  after N frames rendered, the next one reports a lost GL context
//                         (once); the renderer is then torn down and rebuilt for real
//   recreate-fails:M      the next M rebuilds of the renderer fail (as if no EGL display
//                         worked); enough of them make the server give up and exit
//   hang-own-shader       a frame drawn with a room's own shader never returns, as if it
//                         hung inside the driver (the render thread sleeps for good)
// Never set it in production: the server logs a warning when it is set.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace litstream::stream {

inline constexpr const char* kFaultInjectEnv = "LITSTREAM_FAULT_INJECT";

class FaultInjection {
 public:
  FaultInjection() = default;
  // Throws std::invalid_argument naming the part it does not understand.
  static FaultInjection parse(std::string_view spec);

  bool active() const { return lose_after_ >= 0 || recreate_failures_ > 0 || hang_own_shader_; }
  std::string describe() const;  // for the log

  // After every frame rendered: true exactly once, for the frame after N good ones.
  bool lose_context_now();
  // Before every rebuild of the renderer: true while injected failures are left.
  bool fail_recreate_now();
  bool hang_own_shader() const { return hang_own_shader_; }

 private:
  std::int64_t lose_after_ = -1;  // frames still to render before the loss; < 0: none
  std::int64_t recreate_failures_ = 0;
  bool hang_own_shader_ = false;
};

}  // namespace litstream::stream
