// libFuzzer target: client JSON text -> parse (depth-limited) -> merge patch -> validation ->
// JSON again. Any input must either be refused with a ParamError or give a document that
// reads back to the same parameters; nothing else (crash, other exception) is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "params/param_json.hpp"
#include "params/param_schema.hpp"

using namespace litstream::params;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ParamTable table(TableOptions{{"checker", "white", "kobe"}});
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json patch = parse_json_text(text);
    const Params patched = apply_merge_patch(table, Params{}, patch);
    const nlohmann::json doc = to_json(table, patched);
    if (from_json(table, doc) != patched) __builtin_trap();  // round trip must be exact
    // A PUT of the same text must not crash either.
    (void)from_json(table, patch);
  } catch (const ParamError&) {
    // refused with a path and a reason: the expected outcome for bad input
  }
  return 0;
}
