#!/usr/bin/env bash
# The tests: install what is missing, build, run the whole CTest suite.
# Usage: scripts/test.sh            Release build (build/release)
#        scripts/test.sh --sanitize AddressSanitizer + UBSan build (build/asan)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=release
if [ "${1:-}" = "--sanitize" ]; then preset=asan; fi
bash scripts/build.sh "$preset"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
jobs="$(nproc 2>/dev/null || echo 2)"
ctest --preset "$preset" -j "$jobs"
