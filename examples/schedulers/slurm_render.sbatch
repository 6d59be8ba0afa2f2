#!/bin/bash
# A Slurm job array: 4 tasks render one quarter of the frames each into one shared folder.
# Submit from a folder every node sees:
#   sbatch --array=0-3 examples/schedulers/slurm_render.sbatch character.gltf out/frames
# then, when all four have finished (or with --dependency=afterok:<job id> on a fifth job):
#   skinbake merge out/frames out/frames
# --shard auto reads SLURM_ARRAY_TASK_ID relative to SLURM_ARRAY_TASK_MIN (and _STEP), and the
# count from SLURM_ARRAY_TASK_COUNT, so --array=10-13 or --array=0-6:2 work as well. A failed
# task is re-run alone (sbatch --array=2 ...): --resume keeps the frames it had finished.
#SBATCH --job-name=skinbake-render
#SBATCH --cpus-per-task=2
#SBATCH --output=skinbake-%A_%a.log
set -euo pipefail
asset=${1:?usage: sbatch --array=0-3 slurm_render.sbatch ASSET OUTDIR}
outdir=${2:?usage: sbatch --array=0-3 slurm_render.sbatch ASSET OUTDIR}
exec skinbake render "$asset" "$outdir" --size 1024x1024 --shard auto --resume --quiet
