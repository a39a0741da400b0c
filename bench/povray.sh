#!/usr/bin/env bash
# whitted against POV-Ray 3.7 on the SPD scenes (docs/performance.md): 512 x 512,
# one ray per pixel, depth 5, no cutoff, 2 threads. Each NFF file goes through
# bench/nff2pov.py; POV-Ray's own "Trace Time" line is compared with whitted's
# render phase (--stats time_s.render), median of REPEATS runs each, interleaved.
# Also records each renderer's ray counts, so the workloads can be compared.
# Installs POV-Ray (Debian package povray) when it is missing.
# Writes bench/results/povray-SHA.csv and prints a Markdown table.
# usage: bench/povray.sh [REPEATS] [ACCEL]   (default 5, bvh8)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-5}
accel=${2:-bvh8}
sha=$(git rev-parse --short HEAD)
if ! command -v povray >/dev/null; then
  ./scripts/install-deps.sh --with-povray
fi
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
exec python3 - "$repeats" "$accel" "$sha" <<'PY'
import json, os, re, statistics, subprocess, sys, tempfile
repeats, accel, sha = int(sys.argv[1]), sys.argv[2], sys.argv[3]
tmp = tempfile.mkdtemp()
scenes = ["balls-s4", "gears-s4", "mount-s6", "rings-s7", "teapot-s12", "tetra-s6", "tree-s11"]

def povray(pov):
    r = subprocess.run(["povray", f"+I{pov}", f"+O{tmp}/p.png", "+W512", "+H512", "+WT2", "-A",
                        "-D", "+FN", "-GR"], capture_output=True, text=True, check=True)
    log = r.stderr + r.stdout
    t = float(re.search(r"Trace Time:.*\(([0-9.]+) seconds\)", log).group(1))
    rays = int(re.search(r"Rays:\s+(\d+)", log).group(1))
    shadow = int(re.search(r"Shadow Ray Tests:\s+(\d+)", log).group(1))
    return t, rays + shadow

def whitted(nff):
    stats = f"{tmp}/s.json"
    subprocess.run(["build/release/whitted", "render", nff, "-o", f"{tmp}/w.png", "-q",
                    "--width", "512", "--height", "512", "--threads", "2", "--aa", "none",
                    "--max-depth", "5", "--min-contribution", "0", "--accel", accel,
                    "--stats", stats], check=True)
    s = json.load(open(stats))
    return s["time_s"]["render"], s["rays"]["total"]

rows = []
for name in scenes:
    nff = f"../shared/scenes/spd/{name}.nff"
    pov = f"{tmp}/{name}.pov"
    subprocess.run(["python3", "bench/nff2pov.py", nff, pov], check=True)
    pt, wt = [], []
    for _ in range(repeats):
        t, prays = povray(pov)
        pt.append(t)
        t, wrays = whitted(nff)
        wt.append(t)
    rows.append((name, statistics.median(pt), statistics.median(wt), prays, wrays))

path = f"bench/results/povray-{sha}.csv"
with open(path, "w") as f:
    f.write("commit,scene,accel,povray_trace_s,whitted_render_s,speedup,povray_rays,whitted_rays\n")
    for name, p, w, pr, wr in rows:
        f.write(f"{sha},{name},{accel},{p:.4f},{w:.4f},{p / w:.2f},{pr},{wr}\n")
print(f"| scene | POV-Ray 3.7 trace (s) | whitted {accel} render (s) | POV-Ray / whitted | rays POV-Ray / whitted |")
print("|---|---:|---:|---:|---|")
for name, p, w, pr, wr in rows:
    print(f"| {name} | {p:.3f} | {w:.3f} | {p / w:.1f}x | {pr:,} / {wr:,} |")
print(f"(median of {repeats}; {path})")
PY
