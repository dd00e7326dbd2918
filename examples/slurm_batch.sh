#!/bin/bash
# A Slurm job array over one folder of models: task i of n runs `meshscope batch` on shard i/n
# (files i, i+n, … of the sorted list), so the tasks split the folder with nothing left out or
# done twice. Outputs are written under a temporary name and renamed, so a resubmitted array
# (or one task retried after a node failure) skips what is already complete.
#
#   sbatch --array=0-15 examples/slurm_batch.sh simplify /data/models /data/out --ratio 0.1
#
# Each task prints one JSON line per file to its slurm-%A_%a.out; a bad file is a failed line,
# and the task's exit code is non-zero only if the run itself failed (Slurm's retry is for that).
#SBATCH --job-name=meshscope-batch
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

OP=${1:?usage: slurm_batch.sh simplify|check|stats|bounds IN_DIR_OR_MANIFEST OUT_DIR [batch options]}
IN=${2:?input folder or manifest}
OUT=${3:?output folder}
shift 3

# The repo (with `npm run build` done) as seen from the compute nodes.
MESHSCOPE=${MESHSCOPE:-$(dirname "$0")/../cli/meshscope.mjs}

exec node "$MESHSCOPE" batch "$OP" "$IN" -o "$OUT" \
  --shard "${SLURM_ARRAY_TASK_ID:?run under sbatch --array}/${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --timeout "${MESHSCOPE_TIMEOUT:-600}" "$@"
