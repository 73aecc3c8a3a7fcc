#include "cli/read_options.hpp"

#include <iostream>

namespace litstream::cli {

namespace po = boost::program_options;

std::optional<int> read_options(std::string_view command, const po::options_description& desc,
                                po::variables_map& vm, const std::function<void()>& store) {
  try {
    store();
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    po::notify(vm);  // after --help: a missing required option must not hide the help
  } catch (const po::error& e) {
    std::cerr << "litstream " << command << ": " << e.what() << "\n" << desc << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace litstream::cli
