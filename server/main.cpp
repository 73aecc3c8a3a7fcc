// litstream: command line entry; dispatches to the subcommands in cli/.
#include <cstring>
#include <iostream>
#include <string_view>

#include "cli/commands.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: litstream <command> [options]\n"
         "  serve    stream the animated, lit scene over HTTP/WebSocket\n"
         "  render   write one frame to a PNG or JPEG file\n"
         "  bench    measure render, encode and streaming performance\n"
         "  version  print the version (also --version)\n"
         "Run 'litstream <command> --help' for the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string_view command = argv[1];
  // Each subcommand parses its own options; argv[1] becomes its program name.
  if (command == "serve") return litstream::cli::run_serve(argc - 1, argv + 1);
  if (command == "render") return litstream::cli::run_render(argc - 1, argv + 1);
  if (command == "bench") return litstream::cli::run_bench(argc - 1, argv + 1);
  if (command == "shader-probe") return litstream::cli::run_shader_probe(argc - 1, argv + 1);
  if (command == "--help" || command == "-h" || command == "help") {
    usage(std::cout);
    return 0;
  }
  if (command == "--version" || command == "version") {
    std::cout << "litstream " LITSTREAM_VERSION "\n";  // project(VERSION), from the build
    return 0;
  }
  std::cerr << "litstream: unknown command '" << command << "'\n";
  usage(std::cerr);
  return 2;
}
