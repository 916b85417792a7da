#!/usr/bin/env bash
# Submits a `remora campaign` to Slurm in N shards: the job array of campaign.sbatch (one shard
# per task), then campaign-merge.sbatch as a job that runs once every task succeeded. Prints the
# two job ids ("ARRAY_ID MERGE_ID"); the merged runs.csv and summary.json land in OUT, the shards
# in OUT/shard-K, Slurm's logs in OUT/slurm-*.out.
#
#   examples/slurm/submit.sh N SCENARIO.yaml OUT [remora campaign options...]
#   e.g. REMORA=$PWD/build/runtime/remora examples/slurm/submit.sh 4 \
#          runtime/app/scenarios/S3.yaml out/s3 --runs 1000 --seed 2019
#
# Extra sbatch options (partition, time limit, account) go in SBATCH_OPTIONS, e.g.
# SBATCH_OPTIONS="--partition=batch --time=01:00:00".
set -euo pipefail
if [ $# -lt 3 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 N SCENARIO.yaml OUT [remora campaign options...]  (N: shards, >= 1)" >&2
  exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
n="$1" scenario="$2" out="$3"
shift 3
if [ ! -f "$scenario" ]; then echo "$0: $scenario: no such scenario file" >&2; exit 2; fi
mkdir -p "$out"
read -r -a extra <<<"${SBATCH_OPTIONS:-}"
array_id="$(sbatch --parsable "${extra[@]}" --array="1-$n" --output="$out/slurm-%A_%a.out" \
              "$here/campaign.sbatch" "$scenario" "$out" "$@")"
array_id="${array_id%%;*}"  # --parsable prints JOBID[;CLUSTER]
merge_id="$(sbatch --parsable "${extra[@]}" --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
              --output="$out/slurm-%j-merge.out" "$here/campaign-merge.sbatch" "$out" "$n")"
merge_id="${merge_id%%;*}"
echo "$array_id $merge_id"
