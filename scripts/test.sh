#!/usr/bin/env bash
# The README's test command.
#   scripts/test.sh         the whole suite, what CI runs:
#     1. a short fuzz pass over every parser (scripts/fuzz.sh, FUZZ_SECONDS each),
#     2. the whole suite built with AddressSanitizer and UBSan (build-asan/),
#     3. the whole suite in the normal build (build/), whose summary ends the run.
#   scripts/test.sh --fast  the loop to run while working: builds build/ and
#                           runs the pure and gl tests (no kiosk processes).
# VOLFOCUS_QUICK=1 runs step 3 only.
# The soak test (label soak: 100,000 frames of the kiosk, 60-160 s) runs in
# the normal suite only: under the sanitizers' allocator and quarantine,
# resident memory is no measure of the kiosk's.
# The sanitizer suite runs the e2e tests (the real kiosk binary under SDL and
# Mesa) with leak detection off: at exit SDL and EGL dlclose Mesa's driver,
# whose 112 bytes of process-lifetime allocations LSan then reports from an
# "<unknown module>" that no suppression can name. Memory errors and UB are
# still fatal there; the kiosk's own growth is the soak's to measure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
jobs="$(nproc)"

fast=0
case "${1:-}" in
  "") ;;
  --fast) fast=1 ;;
  *) echo "test.sh: the only option is --fast, not '$1'." >&2; exit 64 ;;
esac

if [ "$fast" = 1 ]; then
  "$root/scripts/build.sh"
  cd "$build"
  exec ctest --output-on-failure --parallel "$jobs" -L "pure|gl"
fi

if [ "${VOLFOCUS_QUICK:-0}" != 1 ]; then
  echo "== fuzz pass (${FUZZ_SECONDS:-10} s per target)"
  "$root/scripts/fuzz.sh" "${FUZZ_SECONDS:-10}"

  echo "== sanitizer suite (ASan + UBSan)"
  # Warnings are errors in the normal build only: GCC 12 reports false
  # -Wmaybe-uninitialized inside <regex> when the sanitizers instrument it.
  BUILD_DIR="$root/build-asan" CMAKE_ARGS="-DVOLFOCUS_SANITIZE=ON -DVOLFOCUS_BUILD_BENCH=OFF -DVOLFOCUS_WERROR=OFF" \
    "$root/scripts/build.sh"
  # intercept_tls_get_addr=0: LSan's walk of dynamic TLS (which Mesa's
  # dlopened driver uses) crashed its stop-the-world tracer in one GL test
  # under ctest every time ("Tracer caught signal 11", google/sanitizers#1322).
  leak_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0
            LSAN_OPTIONS=suppressions="$root/tests/sanitizer/lsan.supp":print_suppressions=0:intercept_tls_get_addr=0
            UBSAN_OPTIONS=print_stacktrace=1)
  (cd "$root/build-asan" &&
    if ! env "${leak_env[@]}" ctest --output-on-failure --parallel "$jobs" -LE "soak|e2e" 2>&1 |
        tee leak-check.log; then
      # The tracer is also known to crash now and then at the exit of a
      # process whose tests all passed (google/sanitizers#1353). Only then do
      # the failed tests run once more; a leak report or a failing test fails
      # again, and the normal suite below runs every test anyway.
      grep -q "Tracer caught signal" leak-check.log &&
        env "${leak_env[@]}" ctest --output-on-failure --rerun-failed
    fi &&
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
    UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure --parallel "$jobs" -L e2e -LE soak)
fi

echo "== test suite"
"$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure --parallel "$jobs"
