#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a passing test suite: installs what is missing
# (Debian packages, the pinned npm packages of the browser tests), then, the quickest checks
# first so that a failure shows early:
#   1. the format check (scripts/check-format.sh, seconds);
#   2. the plain build (build/, warnings are errors) and every ctest test of it but the
#      container image: unit first, then integration, browser, manifests, bench;
#   3. the container image test (podman builds docker/Dockerfile), in the background while
#      4. builds: the ASan + UBSan build that also holds the fuzzers, and the TSan build
#      (scripts/sanitize.sh; these only compile, so they do not disturb the image test's
#      checks, and the image's downloads overlap the compiles);
#   5. the fuzzers, each for a bounded time, from build-asan;
#   6. the unit, integration and browser tests under ASan+UBSan, then under TSan.
# Every stage's time is printed, and a summary at the end. LITSTREAM_SKIP_FUZZ=1 /
# LITSTREAM_SKIP_SANITIZE=1 leave those parts out. Arguments go to the plain build's ctest
# (e.g. -L unit, or -LE container to skip the image build); with arguments that ctest runs in
# one go, the image test in it (if selected) as before.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
t_start=$(date +%s)
timings=()
t_stage=$t_start
stage_done() {  # NAME: records the time since the last stage
  local now
  now=$(date +%s)
  timings+=("$(printf '%-28s %5d s' "$1" $((now - t_stage)))")
  echo "test.sh: $1 done in $((now - t_stage)) s ($((now - t_start)) s so far)"
  t_stage=$now
}
# Every ctest run's summary ("N% tests passed, F tests failed out of T") goes to this file;
# the last line of the script adds them up ("test.sh: P passed, F failed"), the closing line
# CI's runner reads.
ctest_summaries=$(mktemp)
count_ctest() { grep -Eo '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$@" >> "$ctest_summaries" || true; }
summary() {
  echo "test.sh: stage times"
  printf '  %s\n' "${timings[@]}"
  echo "test.sh: total $(($(date +%s) - t_start)) s"
  awk '{failed += $4; total += $NF} END {printf "test.sh: %d passed, %d failed\n", total - failed, failed}' \
    "$ctest_summaries"
}

scripts/install-deps.sh test
(cd tests/e2e && { [ -d node_modules ] || npm ci --no-audit --no-fund --silent; })
stage_done "packages"

scripts/check-format.sh
stage_done "format check"

# --- the plain build -------------------------------------------------------------------------
# Warnings are errors. A build folder that exists already (scripts/serve.sh made it) keeps its
# configuration, so nothing is compiled twice; LITSTREAM_WERROR=ON|OFF sets it either way.
build_dir=${LITSTREAM_BUILD_DIR:-build}
werror=()
if [ -n "${LITSTREAM_WERROR:-}" ]; then
  werror=(-DLITSTREAM_WERROR="$LITSTREAM_WERROR")
elif [ ! -f "$build_dir/CMakeCache.txt" ]; then
  werror=(-DLITSTREAM_WERROR=ON)
elif ! grep -q '^LITSTREAM_WERROR:BOOL=ON' "$build_dir/CMakeCache.txt"; then
  echo "test.sh: note: $build_dir/ was configured without LITSTREAM_WERROR; its warnings are not errors" >&2
fi
LITSTREAM_BUILD_DIR=$build_dir scripts/build.sh "${werror[@]}"
stage_done "plain build"

plain_ctest() {
  local log
  log=$(mktemp)
  (cd "$build_dir" && ctest --output-on-failure --timeout 3000 -j2 "$@") 2>&1 | tee "$log"
  local status=${PIPESTATUS[0]}
  count_ctest "$log"
  rm -f "$log"
  return "$status"
}
container_pid=""
if [ $# -gt 0 ]; then
  plain_ctest "$@"
  stage_done "plain ctest $*"
else
  plain_ctest -L unit
  stage_done "plain: unit"
  plain_ctest -LE 'unit|container'
  stage_done "plain: integration, e2e, ..."

  # The image test in the background: its own process group, stopped if this script ends
  # first. Its result is waited for after the sanitizer builds.
  container_log=$root/$build_dir/container-image.log
  setsid -w bash -c 'cd "$1" && exec ctest --output-on-failure --timeout 3000 -L container' \
    _ "$build_dir" >"$container_log" 2>&1 &
  container_pid=$!
  trap '[ -n "$container_pid" ] && kill -TERM -- "-$container_pid" 2>/dev/null; true' EXIT
  echo "test.sh: container image test started in the background (log: $container_log)"
fi

wait_container() {
  [ -n "$container_pid" ] || return 0
  local status=0
  wait "$container_pid" || status=$?
  container_pid=""
  grep -E 'test_container: (PASS|FAIL|SKIP)|tests passed|Test +#' "$container_log" || true
  if [ $status -ne 0 ]; then
    tail -n 60 "$container_log"
    echo "test.sh: the container image test failed (log: $container_log)" >&2
    exit 1
  fi
  count_ctest "$container_log"
  stage_done "container image (wait)"
}

# --- the sanitizer builds (the fuzzers are part of the address one) ---------------------------
fuzz=1
[ "${LITSTREAM_SKIP_FUZZ:-0}" = 1 ] && fuzz=0
sanitize=1
[ "${LITSTREAM_SKIP_SANITIZE:-0}" = 1 ] && sanitize=0
asan_dir=${LITSTREAM_ASAN_DIR:-build-asan}
if [ $sanitize = 1 ] || [ $fuzz = 1 ]; then
  LITSTREAM_SANITIZE_FUZZERS=$fuzz LITSTREAM_SANITIZE_BUILD_ONLY=1 scripts/sanitize.sh address
  stage_done "build: asan+ubsan+fuzzers"
fi
if [ $sanitize = 1 ]; then
  LITSTREAM_SANITIZE_BUILD_ONLY=1 scripts/sanitize.sh thread
  stage_done "build: tsan"
fi
wait_container

# --- the fuzzers ----------------------------------------------------------------------------
if [ $fuzz = 1 ]; then
  # Two at a time (one core each). Their output is long: kept in fuzz.log, shown whole only
  # when one fails.
  if ! (cd "$asan_dir" && ctest -L fuzz -j2 -V > fuzz.log 2>&1); then
    tail -n 300 "$asan_dir/fuzz.log"
    exit 1
  fi
  grep -E '^[0-9]+: Done [0-9]+ runs|tests passed' "$asan_dir/fuzz.log"
  count_ctest "$asan_dir/fuzz.log"
  stage_done "fuzzers"
fi

# --- the suite against the sanitized builds (any report fails) -------------------------------
if [ $sanitize = 1 ]; then
  LITSTREAM_SANITIZE_FUZZERS=$fuzz scripts/sanitize.sh address
  count_ctest "${LITSTREAM_ASAN_DIR:-build-asan}/sanitize-ctest.log"
  stage_done "tests: asan+ubsan"
  scripts/sanitize.sh thread
  count_ctest "${LITSTREAM_TSAN_DIR:-build-tsan}/sanitize-ctest.log"
  stage_done "tests: tsan"
fi
summary
