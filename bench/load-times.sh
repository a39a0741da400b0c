#!/usr/bin/env bash
# Scene load times (docs/performance.md, issue "real scenes"): time_s.load of
# `whitted render --stats` (parse, convert, rebase; no build, an 8 x 8 image) for
# a 1,002,528-triangle OBJ (a displaced grid written here), the shared meshes and
# every shared glTF sample model, median of REPEATS.
# Writes bench/results/load-SHA.csv and prints a Markdown table.
# usage: bench/load-times.sh [REPEATS]   (default 5; WHITTED=path skips the build)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-5}
sha=$(git rev-parse --short HEAD)
if [ -z "${WHITTED:-}" ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target whitted >/dev/null
  WHITTED=build/release/whitted
fi
mkdir -p bench/results
exec python3 - "$repeats" "$sha" "$WHITTED" <<'PY'
import glob, json, math, os, statistics, subprocess, sys, tempfile
repeats, sha, whitted = int(sys.argv[1]), sys.argv[2], sys.argv[3]
tmp = tempfile.mkdtemp()
grid = f"{tmp}/grid-1m.obj"
n = 708
with open(grid, "w") as f:
    for j in range(n + 1):
        for i in range(n + 1):
            x, z = i / n, j / n
            f.write("v %.6f %.6f %.6f\n" % (x, 0.05 * math.sin(12 * x) * math.cos(9 * z), z))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            f.write("f %d %d %d\nf %d %d %d\n" % (a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2))
scenes = [grid] + sorted(glob.glob("../shared/scenes/meshes/*.obj") + glob.glob("../shared/scenes/meshes/*.ply")
                         + glob.glob("../shared/scenes/meshes/*.glb"))
scenes += sorted(glob.glob("../shared/scenes/gltf-samples/*/glTF*/*.gltf"))
rows = []
for scene in scenes:
    times, tris = [], 0
    for _ in range(repeats):
        stats = f"{tmp}/s.json"
        subprocess.run([whitted, "render", scene, "-o", f"{tmp}/x.exr", "-q", "--width", "8",
                        "--height", "8", "--stats", stats], check=True, stderr=subprocess.DEVNULL)
        s = json.load(open(stats))
        times.append(s["time_s"]["load"])
        tris = s["primitives"]["triangles"]
    name = "grid-1m.obj (generated)" if scene == grid else os.path.relpath(scene, "../shared/scenes")
    rows.append((name, tris, statistics.median(times)))
with open(f"bench/results/load-{sha}.csv", "w") as f:
    f.write("scene,triangles,load_s_median\n")
    for r in rows:
        f.write(f"{r[0]},{r[1]},{r[2]:.4f}\n")
print("| scene | triangles | load s (median of %d) |" % repeats)
print("|---|---:|---:|")
for r in rows:
    print(f"| {r[0]} | {r[1]} | {r[2]:.3f} |")
PY
