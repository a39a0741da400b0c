#!/usr/bin/env bash
# The numerical stress suite (NUMERICS.md N1-N18) in both builds the spec asks
# for: the default one (-O3, no FMA contraction) and -march=native with FMA
# contraction on. Writes bench/results/stress-SIZE-{default,native}-SHA.json and
# regenerates the results table in docs/numerics.md.
# usage: scripts/stress.sh [quick|full]   (default: full)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-full}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted
cmake --preset native >/dev/null
cmake --build --preset native --target whitted
mkdir -p bench/results
status=0
for build in release native; do
  out=bench/results/stress-$size-$build-$sha.json
  echo "== whitted stress --size $size ($build build)"
  build/$build/whitted stress --size "$size" --json "$out" || status=1
done
python3 scripts/stress_table.py docs/numerics.md \
  "bench/results/stress-$size-release-$sha.json" "bench/results/stress-$size-native-$sha.json"
exit $status
