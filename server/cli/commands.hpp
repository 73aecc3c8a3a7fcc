// The subcommands of the litstream binary; each returns the process exit code.
#pragma once

#include <filesystem>

namespace litstream::cli {

int run_render(int argc, char** argv);  // litstream render --out FILE ...
int run_serve(int argc, char** argv);   // litstream serve [--host H] [--port P] ...
int run_bench(int argc, char** argv);   // litstream bench [--json FILE] ...
// litstream shader-probe --shaders DIR: internal, the server's child (shader/probe_child.hpp)
int run_shader_probe(int argc, char** argv);

// Folder holding shaders/, web_client/ and textures/: $LITSTREAM_DATA_DIR, else the
// installed share/litstream beside the binary, else the source tree it was built from.
std::filesystem::path default_data_dir();

}  // namespace litstream::cli
