#!/usr/bin/env bash
# Regenerates the structure comparison of docs/accelerators.md: every structure
# on the fixed scene set, BENCH_RAYS.md ray sets, raw output in bench/results/
# named by commit. Usage: scripts/bench-structures.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release}/whitted"
sha=$(git rev-parse --short HEAD)
shared=../shared/scenes
out=bench/results/structures-$sha
mkdir -p bench/results
"$bin" bench "$shared/meshes/stanford-bunny.obj" "$shared/meshes/dragon-100k.ply" \
  "$shared/spd/balls-s4.nff" "$shared/spd/rings-s7.nff" "$shared/spd/tetra-s6.nff" "$shared/spd/gears-s4.nff" \
  "$shared/spd/teapot-s12.nff" scenes/teapot-stadium.json \
  --accel bvh,kdtree,octree,grid,embree --reps 3 --json "$out.json" --csv "$out.csv" 2>/dev/null | tee "$out.txt"
echo "wrote $out.{txt,csv,json}"
