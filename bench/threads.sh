#!/usr/bin/env bash
# Thread scaling of full renders (docs/performance.md): render phase time with 1
# and 2 threads (median of REPEATS, interleaved) for the SPD scenes at 512 x 512
# (one ray per pixel, depth 5) and the showcase at 1024 x 768 with 4 spp.
# Writes bench/results/threads-SHA.csv and prints a Markdown table.
# usage: bench/threads.sh [REPEATS]   (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-5}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
exec python3 - "$repeats" "$sha" <<'PY'
import json, statistics, subprocess, sys, tempfile
repeats, sha = int(sys.argv[1]), sys.argv[2]
tmp = tempfile.mkdtemp()
jobs = [(f"../shared/scenes/spd/{s}.nff", ["--width", "512", "--height", "512", "--aa", "none"])
        for s in ["balls-s4", "gears-s4", "mount-s6", "rings-s7", "teapot-s12", "tetra-s6", "tree-s11"]]
jobs.append(("scenes/showcase.json", ["--width", "1024", "--height", "768", "--spp", "4"]))

def render(scene, opts, threads):
    stats = f"{tmp}/s.json"
    subprocess.run(["build/release/whitted", "render", scene, "-o", f"{tmp}/x.png", "-q",
                    "--threads", str(threads), "--stats", stats] + opts, check=True)
    return json.load(open(stats))["time_s"]["render"]

rows = []
for scene, opts in jobs:
    one, two = [], []
    for _ in range(repeats):
        one.append(render(scene, opts, 1))
        two.append(render(scene, opts, 2))
    rows.append((scene.split("/")[-1], statistics.median(one), statistics.median(two)))
path = f"bench/results/threads-{sha}.csv"
with open(path, "w") as f:
    f.write("commit,scene,render_s_1_thread,render_s_2_threads,speedup\n")
    for name, a, b in rows:
        f.write(f"{sha},{name},{a:.4f},{b:.4f},{a / b:.3f}\n")
print("| scene | 1 thread (s) | 2 threads (s) | speed-up |")
print("|---|---:|---:|---:|")
for name, a, b in rows:
    print(f"| {name} | {a:.3f} | {b:.3f} | {a / b:.2f}x |")
print(f"(median of {repeats}; {path})")
PY
