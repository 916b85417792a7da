#!/usr/bin/env bash
# A campaign in 2 shards run by GNU parallel (the command docs/campaign.md gives), merged, equals
# the unsharded campaign byte for byte. Usage: campaign_parallel.sh REMORA SCENARIO WORKDIR
set -euo pipefail
remora="$1" scenario="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
args=(--runs 6 --controllers asmc,smc --seed 3 --quiet)
parallel --will-cite --halt now,fail=1 \
  "$remora" campaign "$scenario" "${args[@]}" --shard {}/2 --out "$work/shard{}" ::: 1 2 >/dev/null
"$remora" campaign-merge "$work/shard1" "$work/shard2" --out "$work/merged" >/dev/null
"$remora" campaign "$scenario" "${args[@]}" --out "$work/all" >/dev/null
for f in runs.csv summary.json campaign.json; do
  cmp "$work/all/$f" "$work/merged/$f"
done
echo "GNU parallel: 2 shards merged equal the unsharded campaign"
