#include <unistd.h>
#include <cstdlib>

#include "cli/commands.hpp"

namespace litstream::cli {

std::filesystem::path default_data_dir() {
  if (const char* env = std::getenv("LITSTREAM_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "litstream";
    if (std::filesystem::exists(installed / "shaders", ec)) return installed;
  }
  return LITSTREAM_SOURCE_DATA_DIR;
}

}  // namespace litstream::cli
