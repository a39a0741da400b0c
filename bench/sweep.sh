#!/usr/bin/env bash
# Run time against error (docs/performance.md): `whitted sweep` over NUMERICS.md
# 2.3's default knob axes on the showcase, the diffuse spheres (few edges) and two
# SPD scenes, each against its NUMERICS.md 2.1 reference (256 spp, depth 32, no
# cutoff). Writes
# bench/results/sweep-SCENE-SHA.{csv,png} and prints, per scene, the adaptive
# settings that reach 16-sample uniform AA's FLIP and their time against it.
# usage: bench/sweep.sh [SIZE] [REPEATS]   (default 256 pixels wide, 3 repeats)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-256}
repeats=${2:-3}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
spd=../shared/scenes/spd
for scene in scenes/showcase.json scenes/diffuse-spheres.json $spd/balls-s4.nff $spd/teapot-s12.nff; do
  name=$(basename "${scene%.*}")
  height=$size
  case $name in showcase | diffuse-spheres) height=$((size * 3 / 4)) ;; esac
  echo "== $name (${size}x${height})"
  build/release/whitted sweep "$scene" --width "$size" --height "$height" --repeats "$repeats" \
    --threads 2 --csv "bench/results/sweep-$name-$sha.csv" \
    --plot "bench/results/sweep-$name-$sha.png" -q
done
python3 - "$sha" <<'PY'
import csv, sys
sha = sys.argv[1]
for name in ("showcase", "diffuse-spheres", "balls-s4", "teapot-s12"):
    rows = list(csv.DictReader(open(f"bench/results/sweep-{name}-{sha}.csv")))
    u16 = next(r for r in rows if r["config"] == "uniform:16 bvh")
    target, t16 = float(u16["flip_mean"]), float(u16["render_s"])
    print(f"\n{name}: uniform:16 FLIP {target:.5f} in {t16:.4f} s")
    hits = [r for r in rows if r["aa"] == "adaptive" and float(r["flip_mean"]) <= target]
    for r in sorted(hits, key=lambda r: float(r["render_s"])):
        print(f"  {r['config']:<24} FLIP {float(r['flip_mean']):.5f} in "
              f"{float(r['render_s']):.4f} s = {float(r['render_s']) / t16:.2f}x uniform:16")
    if not hits:
        best = min((r for r in rows if r["aa"] == "adaptive"), key=lambda r: float(r["flip_mean"]))
        print(f"  no adaptive setting reaches it; best {best['config']} FLIP {best['flip_mean']}")
PY
