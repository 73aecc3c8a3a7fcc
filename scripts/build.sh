#!/usr/bin/env bash
# Configures and builds litstream into build/ (or $LITSTREAM_BUILD_DIR).
# RelWithDebInfo by default, with line tables only (-g1): stack traces and profiles still name
# the file and line, and the build takes about a fifth less CPU than with full debug info
# (measured on net/websocket_session.cpp: 41.5 s with -g, 32.4 s with -g1, g++ 12).
# Where ccache is installed (scripts/test.sh installs it), compiles go through it, with paths
# hashed relative to the checkout, so another clone on the same machine reuses the objects.
# Its depend mode takes a compile's headers from the compiler's own -MD list instead of running
# the preprocessor first, so an empty cache (a fresh machine) costs nothing extra: building
# litstream_net took 379 CPU-s through ccache's default mode, 344 without ccache, 331 in depend
# mode (g++ 12, 2 cores, empty caches).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${LITSTREAM_BUILD_DIR:-build}
launcher=()
if command -v ccache >/dev/null; then
  # Through env, so that a later `cmake --build` by hand hashes the same way.
  launcher=("-DCMAKE_CXX_COMPILER_LAUNCHER=env;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;CCACHE_DEPEND=1;ccache")
fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo} \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
