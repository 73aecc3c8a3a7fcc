// List options: each value of a repeatable option may itself be a comma list (an environment
// variable gives one string), so "a, b" "c" is the list a b c.
#pragma once

#include <string>
#include <vector>

namespace litstream::cli {

// The items of every value, split at commas, blanks around them trimmed, empty ones dropped.
std::vector<std::string> split_list(const std::vector<std::string>& values);

}  // namespace litstream::cli
