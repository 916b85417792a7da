#!/usr/bin/env bash
# One shard of a `remora campaign` per task of a Slurm job array: task K of an array 1-N runs
# shard K/N into OUT/shard-K. campaign-merge.sbatch, submitted as a job that depends on the
# array (submit.sh does both), combines the shards.
#
#   sbatch --array=1-N campaign.sbatch SCENARIO.yaml OUT [remora campaign options...]
#
# OUT must be on a file system every node sees. The `remora` run is $REMORA (default: the one
# on PATH); sbatch passes the submitting shell's environment to the job.
#SBATCH --job-name=remora-campaign
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=1-N campaign.sbatch SCENARIO.yaml OUT [remora campaign options...]" >&2
  exit 2
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "campaign.sbatch: not a task of a job array (submit it with sbatch --array=1-N)" >&2
  exit 2
fi
min="${SLURM_ARRAY_TASK_MIN:-}" max="${SLURM_ARRAY_TASK_MAX:-}" count="${SLURM_ARRAY_TASK_COUNT:-}"
if [ "$min" != 1 ] || [ "$max" != "$count" ]; then
  echo "campaign.sbatch: the array must be 1-N, got $min-$max with $count tasks" >&2
  exit 2
fi
scenario="$1" out="$2"
shift 2
k="${SLURM_ARRAY_TASK_ID}" n="${SLURM_ARRAY_TASK_COUNT}"
# --resume: a task that is requeued (node failure, preemption) keeps the rows it already wrote.
exec "${REMORA:-remora}" campaign "$scenario" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
     --shard "$k/$n" --resume --quiet --out "$out/shard-$k"
