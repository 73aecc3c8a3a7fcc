#!/usr/bin/env bash
# The unit and integration tests under a sanitizer:
#   scripts/sanitize.sh address   -> build-asan, -fsanitize=address,undefined (LSan on)
#   scripts/sanitize.sh thread    -> build-tsan, -fsanitize=thread
# Extra arguments go to ctest (e.g. -R hostile). Prints the build and test times.
# Timing assertions widen by LITSTREAM_TEST_SLOWDOWN (set here), they are not skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
kind=${1:-address}
[ $# -gt 0 ] && shift
case "$kind" in
  address) dir=${LITSTREAM_ASAN_DIR:-build-asan}; flags=address,undefined; slow=${LITSTREAM_TEST_SLOWDOWN:-3} ;;
  thread)  dir=${LITSTREAM_TSAN_DIR:-build-tsan}; flags=thread; slow=${LITSTREAM_TEST_SLOWDOWN:-5} ;;
  *) echo "usage: $0 address|thread [ctest args...]" >&2; exit 2 ;;
esac
jobs=${LITSTREAM_JOBS:-$(nproc)}

t0=$(date +%s)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLITSTREAM_SANITIZE="$flags" \
      -DLITSTREAM_BUILD_TESTS=ON -DLITSTREAM_FUZZERS=OFF >/dev/null
cmake --build "$dir" -j"$jobs"
t1=$(date +%s)

export LITSTREAM_TEST_SLOWDOWN=$slow
# Every report fails the run: halt_on_error for ASan/UBSan/TSan, exit codes non-zero.
# quarantine_size_mb: freed memory held back by ASan is bounded, so the RSS checks of the
# load tests measure our memory, not ASan's quarantine (256 MiB by default).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:quarantine_size_mb=16:detect_stack_use_after_return=1:strict_init_order=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=1"
export TSAN_OPTIONS="second_deadlock_stack=1:halt_on_error=1:history_size=4:suppressions=$root/tests/sanitizers/tsan.supp"

# Mesa dlclose()s its gallium driver (swrast_dri.so) at eglTerminate; LSan then sees its
# few hundred bytes of driver state as leaks from an unnamed module that no suppression can
# match. Pinning the driver (preloaded: never unloaded) keeps it named and its state reachable.
dri=/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so
asan_lib=$(ldd "$dir/litstream" | awk '/libasan/ {print $3}')
if [ "$kind" = address ] && [ -f "$dri" ] && [ -n "$asan_lib" ]; then
  export LD_PRELOAD="$asan_lib $dri"  # the ASan runtime must come first
fi

status=0
(cd "$dir" && ctest --output-on-failure --timeout 900 -j"$jobs" -L 'unit|integration' \
   -LE 'e2e|fuzz|container' "$@") || status=$?
t2=$(date +%s)
echo "sanitize $kind: build $((t1 - t0)) s, tests $((t2 - t1)) s, ctest exit $status"
exit $status
