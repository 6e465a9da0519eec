#!/usr/bin/env bash
# The main job: install what is missing, build Release, run the demo pipeline on data/.
# Extra arguments go to `imgtool demo` (e.g. --json, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
exec build/release/apps/imgtool demo --data data --out out/demo "$@"
