#include "cli/option_list.hpp"

#include <algorithm>

namespace litstream::cli {

std::vector<std::string> split_list(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const auto& v : values) {
    std::size_t i = 0;
    while (i < v.size()) {
      const std::size_t end = std::min(v.find(',', i), v.size());
      std::string item = v.substr(i, end - i);
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) out.push_back(std::move(item));
      i = end + 1;
    }
  }
  return out;
}

}  // namespace litstream::cli
