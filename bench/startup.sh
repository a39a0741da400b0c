#!/usr/bin/env bash
# Process start-up + load + build (+ a 1x1 render) of a 10-primitive scene,
# wall time, median of RUNS runs (docs/performance.md; issue target: < 50 ms).
# usage: bench/startup.sh [RUNS]   (default 21)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-21}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
exec python3 - "$runs" "$sha" <<'PY'
import json, statistics, subprocess, sys, tempfile, time
runs, sha = int(sys.argv[1]), sys.argv[2]
tmp = tempfile.mkdtemp()
scene = json.load(open("scenes/diffuse-spheres.json"))
scene["objects"] = scene["objects"][:10]
json.dump(scene, open(f"{tmp}/ten.json", "w"))
rows = []
for accel in ("bvh", "embree"):
    walls = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(["build/release/whitted", "render", f"{tmp}/ten.json", "-o", f"{tmp}/x.png",
                        "--width", "1", "--height", "1", "-q", "--threads", "2",
                        "--accel", accel, "--stats", f"{tmp}/s.json"], check=True)
        walls.append(time.perf_counter() - t0)
    s = json.load(open(f"{tmp}/s.json"))
    rows.append((accel, statistics.median(walls), min(walls), s["time_s"]["load"],
                 s["time_s"]["build"]))
out = f"bench/results/startup-{sha}.csv"
with open(out, "w") as f:
    f.write("accel,wall_median_s,wall_min_s,load_s,build_s\n")
    for r in rows:
        f.write("%s,%.5f,%.5f,%.6f,%.6f\n" % r)
print(f"wrote {out}")
for accel, med, lo, load, build in rows:
    print(f"{accel:>7}: wall median {med * 1e3:.1f} ms (min {lo * 1e3:.1f}), "
          f"load {load * 1e3:.2f} ms, build {build * 1e3:.3f} ms")
PY
