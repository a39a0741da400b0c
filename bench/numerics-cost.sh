#!/usr/bin/env bash
# What the robust numerics cost: render time of each scene with --numerics
# robust, rtg6 and textbook, interleaved, median of N runs (NUMERICS.md, issue 6:
# robust must cost at most 15 % over textbook). Writes CSV to stdout.
# usage: bench/numerics-cost.sh [RUNS] [BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-7}
bin=${2:-build/release/whitted}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scenes=(scenes/showcase.json ../shared/scenes/meshes/stanford-bunny.obj)
echo "scene,numerics,runs,render_s_median,render_s_min,rays,mrays_per_s_median"
for scene in "${scenes[@]}"; do
  [ -f "$scene" ] || { echo "skip $scene (missing)" >&2; continue; }
  for i in $(seq "$runs"); do
    for n in robust rtg6 textbook; do
      "$bin" render "$scene" -o "$tmp/out.png" -q --numerics "$n" --stats "$tmp/$n-$i.json"
    done
  done
  for n in robust rtg6 textbook; do
    python3 - "$scene" "$n" "$runs" "$tmp" <<'PY'
import json, statistics, sys
scene, n, runs, tmp = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
docs = [json.load(open(f"{tmp}/{n}-{i}.json")) for i in range(1, runs + 1)]
t = [d["time_s"]["render"] for d in docs]
m = [d["mrays_per_s"] for d in docs]
rays = docs[0]["rays"]["total"]
print(f"{scene},{n},{runs},{statistics.median(t):.4f},{min(t):.4f},{rays},{statistics.median(m):.2f}")
PY
  done
done
