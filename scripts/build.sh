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
# A new build folder is a unity build (CMake's batches of 8 files): 400 CPU-s instead of 777 for
# the server and the tests (g++ 12, 2 cores, no ccache). An existing folder keeps its setting;
# LITSTREAM_UNITY=0 builds file by file, for quick rebuilds of one changed file. (That every
# source compiles on its own is checked by the TSan build: scripts/sanitize.sh.)
unity=()
if [ -n "${LITSTREAM_UNITY:-}" ]; then
  unity=(-DCMAKE_UNITY_BUILD=$([ "$LITSTREAM_UNITY" = 1 ] && echo ON || echo OFF))
elif [ ! -f "$build_dir/CMakeCache.txt" ]; then
  unity=(-DCMAKE_UNITY_BUILD=ON)
fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo} \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "${unity[@]}" "${launcher[@]}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
