#!/usr/bin/env bash
# The README's test command.
#   scripts/test.sh         the whole suite, what CI runs, in phases that
#                           print their times:
#     1. fuzz pass: the sanitizer tree's fuzz targets (scripts/fuzz.sh,
#        FUZZ_SECONDS each), built first;
#     2. sanitizer build: the rest of that tree (build-asan/: clang, ASan and
#        UBSan; scripts/build.sh --sanitize), the whole suite;
#     3. sanitizer suite: its tests, while the normal build (build/) compiles
#        beside them at the lowest CPU priority, taking what the tests leave
#        idle (the kiosk's processes wait on their frame clock);
#     4. normal build: what is left of it (nothing, unless the tests left
#        no idle time);
#     5. test suite: the whole suite in the normal build, whose summary ends
#        the run.
#   scripts/test.sh --fast  the loop to run while working: builds build/ and
#                           runs the pure and gl tests (no kiosk processes).
# VOLFOCUS_QUICK=1 runs phases 4 and 5 only.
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
asan="${ASAN_BUILD_DIR:-$root/build-asan}"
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

# Each phase prints its time as it ends; the last is ctest's own
# "Total Test time", so that ctest's summary closes the run.
phase() {
  phase_name="$1"
  phase_started=$SECONDS
  echo "== $phase_name"
}
phase_done() {
  echo "== $phase_name: $((SECONDS - phase_started)) s (the run so far: $SECONDS s)"
}

sanitizer_suite() {
  # intercept_tls_get_addr=0: LSan's walk of dynamic TLS (which Mesa's
  # dlopened driver uses) crashed its stop-the-world tracer in one GL test
  # under ctest every time ("Tracer caught signal 11", google/sanitizers#1322).
  local leak_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0
                  LSAN_OPTIONS=suppressions="$root/tests/sanitizer/lsan.supp":print_suppressions=0:intercept_tls_get_addr=0
                  UBSAN_OPTIONS=print_stacktrace=1)
  cd "$asan"
  if ! env "${leak_env[@]}" ctest --output-on-failure --parallel "$jobs" -LE "soak|e2e" 2>&1 | tee leak-check.log; then
    # The tracer is also known to crash now and then at the exit of a
    # process whose tests all passed (google/sanitizers#1353). Only then do
    # the failed tests run once more; a leak report or a failing test fails
    # again, and the normal suite below runs every test anyway.
    grep -q "Tracer caught signal" leak-check.log || return 1
    env "${leak_env[@]}" ctest --output-on-failure --rerun-failed || return 1
  fi
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure --parallel "$jobs" -L e2e -LE soak
}

if [ "${VOLFOCUS_QUICK:-0}" != 1 ]; then
  phase "fuzz pass (${FUZZ_SECONDS:-10} s per target)"
  "$root/scripts/fuzz.sh" "${FUZZ_SECONDS:-10}"
  phase_done

  phase "sanitizer build (clang, ASan + UBSan)"
  "$root/scripts/build.sh" --sanitize
  phase_done

  phase "sanitizer suite, the normal build beside it"
  mkdir -p "$build"
  nice -n 19 "$root/scripts/build.sh" >"$build/beside-sanitizer-suite.log" 2>&1 &
  normal_build=$!
  suite_status=0
  (sanitizer_suite) || suite_status=$?
  build_status=0
  wait "$normal_build" || build_status=$?
  phase_done
  if [ "$suite_status" != 0 ]; then
    echo "test.sh: the sanitizer suite failed (exit $suite_status); see the output above." >&2
    exit "$suite_status"
  fi
  if [ "$build_status" != 0 ]; then
    cat "$build/beside-sanitizer-suite.log" >&2
    echo "test.sh: the normal build failed (exit $build_status); its log is above." >&2
    exit "$build_status"
  fi
fi

phase "normal build"
"$root/scripts/build.sh"
phase_done

echo "== test suite"
cd "$build"
exec ctest --output-on-failure --parallel "$jobs"
