#!/usr/bin/env bash
# Render time of this build against an older one (docs/performance.md): the
# render phase (time_s.render) of seven SPD scenes at 512 x 512 (one ray per
# pixel) and the showcase at 1024 x 768 with 4 spp, 2 threads, median of REPEATS,
# the two builds interleaved. Writes bench/results/versus-OLDSHA-SHA.csv.
# usage: bench/versus.sh OLD_WHITTED OLD_SHA [REPEATS]   (WHITTED=path: this build)
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: bench/versus.sh OLD_WHITTED OLD_SHA [REPEATS]}
old_sha=${2:?usage: bench/versus.sh OLD_WHITTED OLD_SHA [REPEATS]}
repeats=${3:-5}
sha=$(git rev-parse --short HEAD)
if [ -z "${WHITTED:-}" ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target whitted >/dev/null
  WHITTED=build/release/whitted
fi
mkdir -p bench/results
exec python3 - "$old" "$WHITTED" "$repeats" "bench/results/versus-$old_sha-$sha.csv" <<'PY'
import json, statistics, subprocess, sys, tempfile
old, new, repeats, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
tmp = tempfile.mkdtemp()
jobs = [(f"../shared/scenes/spd/{s}.nff", ["--width", "512", "--height", "512", "--aa", "none"])
        for s in ["balls-s4", "gears-s4", "mount-s6", "rings-s7", "teapot-s12", "tetra-s6", "tree-s11"]]
jobs.append(("scenes/showcase.json", ["--width", "1024", "--height", "768", "--spp", "4"]))
def render(binary, scene, opts):
    stats = f"{tmp}/s.json"
    subprocess.run([binary, "render", scene, "-o", f"{tmp}/x.exr", "-q", "--threads", "2",
                    "--stats", stats] + opts, check=True, stderr=subprocess.DEVNULL)
    return json.load(open(stats))["time_s"]["render"]
rows = []
for scene, opts in jobs:
    a, b = [], []
    for _ in range(repeats):
        a.append(render(old, scene, opts))
        b.append(render(new, scene, opts))
    rows.append((scene.split("/")[-1], statistics.median(a), statistics.median(b)))
with open(out, "w") as f:
    f.write("scene,old_render_s,new_render_s,new_over_old\n")
    for s, a, b in rows:
        f.write(f"{s},{a:.4f},{b:.4f},{b / a:.3f}\n")
print("| scene | old s | new s | new / old |")
print("|---|---:|---:|---:|")
for s, a, b in rows:
    print(f"| {s} | {a:.3f} | {b:.3f} | {b / a:.3f} |")
PY
