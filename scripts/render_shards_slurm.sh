#!/usr/bin/env bash
# A Slurm job array that renders frames A..B of a scene in N shards, one array task per shard;
# afterwards join the frames with `imgtool seq encode OUTDIR/frame*.png -o OUTDIR/animation.itc`
# (e.g. as a dependent job: sbatch --dependency=afterok:<jobid> ...).
#
# Submit:  SCENE=data/scenes/bounce.json RANGE=0:239 OUT=/shared/out \
#          sbatch --array=0-7 scripts/render_shards_slurm.sh        (8 shards: N = array size)
#SBATCH --job-name=imgtool-render
#SBATCH --cpus-per-task=2
#SBATCH --output=imgtool-render-%A_%a.log
set -euo pipefail
: "${SCENE:?set SCENE}" "${RANGE:?set RANGE (A:B)}" "${OUT:?set OUT (a shared folder)}"
n="${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=0-N-1)}"
i="${SLURM_ARRAY_TASK_ID:?run as a job array}"
imgtool="${IMGTOOL:-imgtool}"
mkdir -p "$OUT"
exec "$imgtool" render "$SCENE" --frames "$RANGE" --shard "$i/$n" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  -o "$OUT/frame%04d.png"
