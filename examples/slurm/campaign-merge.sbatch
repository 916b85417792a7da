#!/usr/bin/env bash
# Merges the N shard folders OUT/shard-1 … OUT/shard-N of campaign.sbatch into OUT (runs.csv,
# summary.json, campaign.json: the same bytes as the unsharded campaign). Submitted by
# submit.sh with --dependency=afterok on the array, so it starts only when every shard succeeded.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID campaign-merge.sbatch OUT N
#SBATCH --job-name=remora-campaign-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --dependency=afterok:ARRAY_JOB_ID campaign-merge.sbatch OUT N" >&2
  exit 2
fi
out="$1" n="$2"
shards=()
for ((k = 1; k <= n; ++k)); do shards+=("$out/shard-$k"); done
exec "${REMORA:-remora}" campaign-merge "${shards[@]}" --out "$out"
