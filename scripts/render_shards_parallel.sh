#!/usr/bin/env bash
# Renders frames A..B of a scene in N shards with GNU parallel (Debian's `parallel`), locally
# or over ssh hosts, then joins them into one sequence file with the sequence coder.
#
# Usage: scripts/render_shards_parallel.sh SCENE A:B N OUTDIR [parallel options, e.g. -S host1,host2]
#   OUTDIR/frame%04d.png   the frames (each written by exactly one shard, identical whoever made it)
#   OUTDIR/animation.itc   the frames coded losslessly as one sequence (imgtool seq encode)
# With -S hosts, every host needs imgtool at the same path ($IMGTOOL, default build/release/apps/imgtool)
# and OUTDIR on a shared file system (or add --return/--transfer options of parallel).
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 SCENE A:B N OUTDIR [parallel options]" >&2
  exit 2
fi
scene="$1" range="$2" n="$3" out="$4"
shift 4
imgtool="${IMGTOOL:-$(cd "$(dirname "$0")/.." && pwd)/build/release/apps/imgtool}"
mkdir -p "$out"
seq 0 $((n - 1)) | parallel --will-cite --halt now,fail=1 "$@" \
  "$imgtool" render "$scene" --frames "$range" --shard {}/"$n" -o "$out/frame%04d.png"
"$imgtool" seq encode "$out"/frame*.png -o "$out/animation.itc"
