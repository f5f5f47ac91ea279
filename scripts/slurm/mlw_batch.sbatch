#!/bin/bash
# One task of an mlw_batch job array: shard $SLURM_ARRAY_TASK_ID of N of a batch folder that `mlw_batch plan` wrote.
#
#   sbatch --array=0-$((N - 1))%K scripts/slurm/mlw_batch.sbatch BATCH N [mlw_batch run flags ...]
#
# N shards (item k goes to shard k mod N), at most K running at once. Resubmitting the same command after a
# failure, a timeout or a killed node redoes only the items without a record; `mlw_batch collect --batch BATCH`
# merges the results. The batch folder must be on a file system every node sees.
#
# Resource requests, per task, from measured costs (README "Batch runs on a cluster"): a static fit of the default
# model took 18-21 s wall (8 s of CPU) on 2 shared cores with a peak of 315 MB resident; a tracked BU-4DFE frame
# 12-50 s. 2,500 BU-3DFE scans in 50 shards are 50 fits (under 20 minutes) per task; 606 BU-4DFE sequences of 100
# frames in 606 shards are one sequence (up to 1.5 hours) per task. Set --time for the longest shard with a
# margin (override on the sbatch line), and the plan's --threads to --cpus-per-task (results are reproducible for
# one thread count).
#SBATCH --job-name=mlw_batch
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=mlw_batch_%A_%a.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-\$((N - 1)) $0 BATCH N [mlw_batch run flags ...]" >&2
  exit 1
fi
batch="$1"
shards="$2"
shift 2
# MLW_BATCH: the mlw_batch executable (default: the one on PATH).
exec "${MLW_BATCH:-mlw_batch}" run --batch "$batch" --shards "$shards" "$@"
