#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in the sanitizer tree
# (scripts/build.sh --sanitize: clang, ASan + UBSan, build-asan/) and runs
# each for SECONDS (default 60), seeded from tests/fuzz/corpus and the real
# DICOM files of ../shared/data. Prints a markdown table per target:
# executions, corpus size, crashes. Exits 1 if any target crashed; the
# crashing inputs are left in build-asan/fuzz/artifacts/ to become
# regressions (tests/fuzz/regressions/<target>/). FUZZ_SEED (default 1)
# fixes libFuzzer's seed so that a CI run explores the same inputs each
# time; set it to 0 for a fresh random seed when hunting.
set -euo pipefail
seconds="${1:-60}"
root="$(cd "$(dirname "$0")/.." && pwd)"
tree="${ASAN_BUILD_DIR:-$root/build-asan}"
build="$tree/fuzz"
shared="$root/../shared/data"
"$root/scripts/build.sh" --sanitize fuzzers >/dev/null
targets=$(cd "$tree/tests/fuzz" && ls -- *-fuzzer | sed 's/-fuzzer$//' | sort)

# One target per core at a time: libFuzzer runs on one thread.
run_target() {
  local t="$1" corpus="$build/corpus/$1" artifacts="$build/artifacts/$1" log="$build/$1.log" rc seeds=()
  mkdir -p "$corpus" "$artifacts"
  cp -r "$root/tests/fuzz/corpus/$t/." "$corpus/" 2>/dev/null || true
  [ -d "$root/tests/fuzz/regressions/$t" ] && seeds+=("$root/tests/fuzz/regressions/$t")
  case "$t" in dicom*) [ -d "$shared/dicom" ] && seeds+=("$shared/dicom") ;; esac
  set +e
  ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$root/tests/sanitizer/lsan.supp":print_suppressions=0 \
    "$tree/tests/fuzz/$t-fuzzer" "$corpus" "${seeds[@]}" \
    -max_total_time="$seconds" -seed="${FUZZ_SEED:-1}" -print_final_stats=1 -rss_limit_mb=1536 -timeout=10 \
    -artifact_prefix="$artifacts/" >"$log" 2>&1
  rc=$?
  set -e
  local execs crashes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -type f | wc -l)
  echo "| $t | $seconds | ${execs:-?} | $(find "$corpus" -type f | wc -l) | $crashes |" >"$build/$t.row"
  rm -f "$build/$t.failed"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    echo "fuzz: $t failed (exit $rc); see $log and $artifacts" >"$build/$t.failed"
  fi
}

for t in $targets; do
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
  run_target "$t" &
done
wait

echo "| target | seconds | executions | corpus files | crashes |"
echo "|---|---:|---:|---:|---:|"
failed=0
for t in $targets; do
  cat "$build/$t.row"
  if [ -f "$build/$t.failed" ]; then
    cat "$build/$t.failed" >&2
    failed=1
  fi
done
exit "$failed"
