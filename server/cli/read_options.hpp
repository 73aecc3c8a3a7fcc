// What every subcommand does with its command line: read the options, answer --help, check
// them, and say what is wrong with the usage when they are bad.
#pragma once

#include <boost/program_options.hpp>
#include <functional>
#include <optional>
#include <string_view>

namespace litstream::cli {

// `store` puts the parsed options into `vm` (a command line, the environment, ...). Returns
// nullopt to go on, or the exit status: 0 after printing --help, 2 after a bad option
// ("litstream COMMAND: what is wrong" and the usage on stderr).
std::optional<int> read_options(std::string_view command,
                                const boost::program_options::options_description& desc,
                                boost::program_options::variables_map& vm,
                                const std::function<void()>& store);

}  // namespace litstream::cli
