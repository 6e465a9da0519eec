#!/usr/bin/env bash
# Bounded fuzzing of every decoder: installs what is missing, builds the libFuzzer targets
# (preset `fuzz`: clang, coverage + ASan + UBSan, only the fuzz_<target> executables and their
# libraries), then runs each fuzzer for SECONDS on a copy of its seed corpus and its regression
# inputs in build/fuzz/runs/<target>/corpus (tests/fuzz/corpus is never modified).
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET [TARGET...]]   (default 60 s, every target;
# FUZZ_SEED=N picks the libFuzzer seed, default 1; .ci/run derives it from the commit hash and
# prints it, so a CI finding replays with the same FUZZ_SEED)
#
# A crash, sanitizer report, leak, timeout (> 10 s per input) or out-of-memory (> 2048 MB) is
# copied into tests/fuzz/regressions/<target>/, which CTest replays in every build
# (fuzz.<target>.replay), and the script exits 1 after the remaining targets have run.
# Logs: build/fuzz/runs/<target>/fuzz.log.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
seed="${FUZZ_SEED:-1}"
if ! [[ "$seed" =~ ^[1-9][0-9]*$ ]] || [ "$seed" -gt 4294967295 ]; then
  echo "fuzz.sh: FUZZ_SEED must be a positive integer below 2^32 (got '$seed')" >&2
  exit 2
fi
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (a positive integer, default 60)" >&2
  exit 2
fi
targets=(container sequence huffman rle diff ctx deflate jpeg scene image_io pnm_png)
if [ $# -gt 1 ]; then
  shift
  targets=("$@")
fi

bash scripts/deps.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"

# OpenImageIO's known longjmp leak (tests/lsan.supp) is not a finding.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
summary=()
for t in "${targets[@]}"; do
  exe="build/fuzz/tests/fuzz/fuzz_$t"
  work="build/fuzz/runs/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  find "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" -type f ! -name '.*' ! -name 'README*' \
    -exec cp {} "$work/corpus/" \; 2>/dev/null || true
  seeds="$(find "$work/corpus" -type f | wc -l)"
  echo "fuzz: fuzz_$t for ${seconds} s, seed $seed, from $seeds inputs (log: $work/fuzz.log)" >&2
  rc=0
  "$exe" -seed="$seed" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/fuzz.log" 2>&1 || rc=$?

  # The last status line: "#N  DONE|pulse|NEW  cov: C ft: F corp: U/S ... exec/s: E rss: R".
  status="$(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -n 1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -n 1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/fuzz.log" | tail -n 1)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$status")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$status")"
  corp="$(sed -n 's/.* corp: \([0-9]*\/[0-9A-Za-z]*\).*/\1/p' <<<"$status")"
  summary+=("$(printf '%-10s execs %-10s exec/s %-7s cov %-6s ft %-6s corpus %s' \
    "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}")")

  found=()
  for f in "$work"/artifacts/crash-* "$work"/artifacts/leak-* "$work"/artifacts/timeout-* \
           "$work"/artifacts/oom-*; do
    [ -e "$f" ] || continue
    cp "$f" "tests/fuzz/regressions/$t/"
    found+=("tests/fuzz/regressions/$t/$(basename "$f")")
  done
  if [ "$rc" -ne 0 ] || [ ${#found[@]} -gt 0 ]; then
    failed+=("$t")
    echo "fuzz: fuzz_$t FAILED (exit $rc); the report, from $work/fuzz.log:" >&2
    # The first report and its stack (up to 30 lines), then the sanitizer's summary line.
    start="$(grep -n -m 1 -E '==[0-9]+==ERROR|runtime error:|fuzz invariant violated|deadly signal|ERROR: libFuzzer' \
      "$work/fuzz.log" | cut -d: -f1 || true)"
    if [ -n "$start" ]; then sed -n "${start},$((start + 29))p" "$work/fuzz.log" >&2; fi
    grep -E '^SUMMARY:|Test unit written' "$work/fuzz.log" >&2 || true
    for f in "${found[@]}"; do
      echo "fuzz: kept $f ($(stat -c %s "$f") bytes): CTest's fuzz.$t.replay fails until the" \
           "decoder is fixed" >&2
    done
  fi
done

echo "fuzz: ${seconds} s per target, seed $seed (replay: FUZZ_SEED=$seed bash scripts/fuzz.sh $seconds TARGET)" >&2
printf 'fuzz: %s\n' "${summary[@]}" >&2
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (crash inputs are in tests/fuzz/regressions/<target>/)" >&2
  exit 1
fi
echo "fuzz: no crashes" >&2
