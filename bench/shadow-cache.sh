#!/usr/bin/env bash
# The shadow cache's saving (docs/performance.md): render phase time with the
# cache on and off (--plan-off shadow-cache), median of REPEATS interleaved, on
# the SPD scenes at 512 x 512, 1 ray per pixel, 2 threads, and its hit count.
# Writes bench/results/shadow-cache-SHA.csv and prints a Markdown table.
# usage: bench/shadow-cache.sh [REPEATS]   (default 5)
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
scenes = ["balls-s4", "gears-s4", "mount-s6", "rings-s7", "teapot-s12", "tetra-s6", "tree-s11"]

def render(name, off):
    stats = f"{tmp}/s.json"
    cmd = ["build/release/whitted", "render", f"../shared/scenes/spd/{name}.nff", "-o", f"{tmp}/x.png",
           "-q", "--width", "512", "--height", "512", "--aa", "none", "--threads", "2", "--stats", stats]
    if off:
        cmd += ["--plan-off", "shadow-cache"]
    subprocess.run(cmd, check=True)
    s = json.load(open(stats))
    return s["time_s"]["render"], s["rays"]["shadow"], s["hits"]["shadow_cache"]

rows = []
for name in scenes:
    on, off = [], []
    for _ in range(repeats):
        t, shadow, hits = render(name, False)
        on.append(t)
        off.append(render(name, True)[0])
    rows.append((name, statistics.median(on), statistics.median(off), shadow, hits))
path = f"bench/results/shadow-cache-{sha}.csv"
with open(path, "w") as f:
    f.write("commit,scene,render_s_on,render_s_off,off_over_on,shadow_rays,cache_hits\n")
    for name, a, b, sr, h in rows:
        f.write(f"{sha},{name},{a:.4f},{b:.4f},{b / a:.3f},{sr},{h}\n")
print("| scene | cache on (s) | off (s) | off / on | shadow rays | answered by the cache |")
print("|---|---:|---:|---:|---:|---:|")
for name, a, b, sr, h in rows:
    print(f"| {name} | {a:.3f} | {b:.3f} | {b / a:.2f}x | {sr:,} | {h:,} ({100 * h / sr:.0f} %) |")
print(f"(median of {repeats}; {path})")
PY
