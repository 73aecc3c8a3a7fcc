#!/usr/bin/env bash
# Configures and builds litstream into build/ (or $LITSTREAM_BUILD_DIR).
# RelWithDebInfo by default, with line tables only (-g1): stack traces and profiles still name
# the file and line, and the build takes about a fifth less CPU than with full debug info
# (measured on net/websocket_session.cpp: 41.5 s with -g, 32.4 s with -g1, g++ 12).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${LITSTREAM_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo} \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
