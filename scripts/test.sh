#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a passing test suite: installs what is missing
# (Debian packages, the pinned npm packages of the browser tests), builds, runs the fuzzers for
# a bounded time (a clang build), runs the unit, integration and browser tests under ASan+UBSan
# and under TSan (scripts/sanitize.sh), then every ctest test: unit, integration, browser,
# container. LITSTREAM_SKIP_FUZZ=1 / LITSTREAM_SKIP_SANITIZE=1 leave those parts out.
# Arguments go to the final ctest (e.g. -L unit, or -LE container to skip the image build).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
(cd tests/e2e && { [ -d node_modules ] || npm ci --no-audit --no-fund --silent; })

if [ "${LITSTREAM_SKIP_FUZZ:-0}" != 1 ]; then
  fuzz_dir=${LITSTREAM_FUZZ_DIR:-build-fuzz}
  CC=clang CXX=clang++ cmake -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLITSTREAM_FUZZERS=ON -DLITSTREAM_BUILD_TESTS=OFF >/dev/null
  cmake --build "$fuzz_dir" -j"$(nproc)"
  # The fuzzers' own output is long: kept in fuzz.log, shown whole only when one fails.
  if ! (cd "$fuzz_dir" && ctest -L fuzz -V > fuzz.log 2>&1); then
    tail -n 300 "$fuzz_dir/fuzz.log"
    exit 1
  fi
  grep -E '^[0-9]+: Done [0-9]+ runs|tests passed' "$fuzz_dir/fuzz.log"
fi

if [ "${LITSTREAM_SKIP_SANITIZE:-0}" != 1 ]; then
  # The suite again against sanitized builds (build-asan, build-tsan): any report fails.
  scripts/sanitize.sh address
  scripts/sanitize.sh thread
fi

scripts/build.sh
cd "${LITSTREAM_BUILD_DIR:-build}"
ctest --output-on-failure --timeout 3000 -j2 "$@"
