#!/usr/bin/env bash
# RenderPlan skips (docs/performance.md): each skip's saving on a scene that
# does not need the skipped feature, and what switching it off costs on the
# showcase, which needs them all; median render time of REPEATS runs, on and off
# interleaved (diffuse-spheres at 960x720, the showcase at 640x480, 2 threads).
# Writes bench/results/plan-skips-SHA.csv and prints a Markdown table.
# usage: bench/plan-skips.sh [REPEATS]   (default 11)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-11}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
exec python3 - "$repeats" "$sha" <<'PY'
import json, os, statistics, subprocess, sys, tempfile
repeats, sha = int(sys.argv[1]), sys.argv[2]
tmp = tempfile.mkdtemp()
spheres = json.load(open("scenes/diffuse-spheres.json"))
unlit = dict(spheres, lights=[])
few = dict(spheres, objects=[{"type": "plane", "point": [0, -3.6, 0], "normal": [0, 1, 0],
                              "material": "clay"}])
for name, scene in (("unlit", unlit), ("few", few)):
    json.dump(scene, open(f"{tmp}/{name}.json", "w"))

SIZE = {"showcase.json": ("640", "480")}  # others: 960 x 720, so a render takes tens of ms

def run(scene, off):
    stats = f"{tmp}/s.json"
    w, h = SIZE.get(os.path.basename(scene), ("960", "720"))
    cmd = ["build/release/whitted", "render", scene, "-o", f"{tmp}/x.exr", "-q",
           "--threads", "2", "--width", w, "--height", h, "--stats", stats]
    if off:
        cmd += ["--plan-off", off]
    subprocess.run(cmd, check=True)
    s = json.load(open(stats))
    return s["time_s"]["render"], s["rays"]["total"]

def compare(scene, off):
    """On and off interleaved, so drift in the machine's speed hits both alike."""
    on_t, off_t = [], []
    for _ in range(repeats):
        t, on_rays = run(scene, "")
        on_t.append(t)
        t, off_rays = run(scene, off)
        off_t.append(t)
    return statistics.median(on_t), statistics.median(off_t), on_rays, off_rays

rows = []
cases = [
    ("back-lights", "scenes/diffuse-spheres.json", "scenes/showcase.json"),
    ("reflection", "scenes/diffuse-spheres.json", "scenes/showcase.json"),
    ("refraction", "scenes/diffuse-spheres.json", "scenes/showcase.json"),
    ("shadow-rays", f"{tmp}/unlit.json", "scenes/showcase.json"),
    ("brute-force", f"{tmp}/few.json", "scenes/showcase.json"),
    ("back-lights,shadow-rays,brute-force", "scenes/diffuse-spheres.json", "scenes/showcase.json"),
    ("all", "scenes/diffuse-spheres.json", "scenes/showcase.json"),
]
names = {"unlit.json": "diffuse-spheres, no lights", "few.json": "one plane, nothing bounded"}
for skip, lean, full in cases:
    for role, scene in (("does not need it", lean), ("needs it (showcase)", full)):
        on_s, off_s, on_rays, off_rays = compare(scene, skip)
        base = os.path.basename(scene)
        rows.append(dict(skip=skip, scene=names.get(base, base), role=role, on_s=on_s,
                         off_s=off_s, on_rays=on_rays, off_rays=off_rays,
                         off_over_on=off_s / on_s))
out = f"bench/results/plan-skips-{sha}.csv"
with open(out, "w") as f:
    f.write("skip,scene,role,on_render_s,off_render_s,on_rays,off_rays,off_over_on\n")
    for r in rows:
        f.write("{skip},{scene},{role},{on_s:.5f},{off_s:.5f},{on_rays},{off_rays},{off_over_on:.3f}\n"
                .format(**r).replace("back-lights,shadow-rays,brute-force",
                                     "back-lights+shadow-rays+brute-force"))
print(f"wrote {out} (median of {repeats}, 2 threads)\n")
print("| skip switched off | scene | role | on (s) | off (s) | off / on | rays on | rays off |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| {skip} | {scene} | {role} | {on_s:.4f} | {off_s:.4f} | {off_over_on:.2f}x | {on_rays} | {off_rays} |"
          .format(**r))
PY
