#!/usr/bin/env bash
# Spatial splits against the default binned SAH (docs/performance.md): `whitted
# bench` of bvh8 with and without `bvh8.spatial_splits`, each run beside Embree
# HIGH so the ratios come from the same run, on the shared meshes. Writes
# bench/results/sbvh-SHA.csv and prints a Markdown table.
# usage: bench/sbvh.sh [REPS] [BUDGET]   (defaults 5 and the build's default)
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-5}
budget=${2:-}
sha=$(git rev-parse --short HEAD)
cmake --preset release >/dev/null
cmake --build --preset release --target whitted >/dev/null
mkdir -p bench/results
exec python3 - "$reps" "$sha" "$budget" <<'PY'
import csv, subprocess, sys, tempfile
reps, sha, budget = sys.argv[1], sys.argv[2], sys.argv[3]
tmp = tempfile.mkdtemp()
meshes = ["stanford-bunny.obj", "dragon-100k.ply", "dragon-attenuation.glb", "teapot.obj"]
sets = ["camera", "shadow", "secondary", "random"]

def bench(split):
    out = f"{tmp}/b.csv"
    cmd = ["build/release/whitted", "bench", *[f"../shared/scenes/meshes/{m}" for m in meshes],
           "--accel", "bvh8,embree", "--reps", reps, "--csv", out]
    if split:
        cmd += ["--accel-opt", "bvh8.spatial_splits=true"]
        if budget:
            cmd += ["--accel-opt", f"bvh8.split_budget={budget}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return list(csv.DictReader(open(out)))

rows = []
for split in (False, True):
    runs = bench(split)
    for r in runs:
        if r["accel"] != "bvh8":
            continue
        e = next(x for x in runs if x["scene"] == r["scene"] and x["accel"] == "embree")
        rows.append({"mesh": r["scene"].split("/")[-1].split(".")[0],
                     "build": "sbvh" if split else "binned",
                     "build_ms": float(r["build_ms"]), "bytes_per_prim": float(r["bytes_per_prim"]),
                     "sah_cost": float(r["sah_cost"]),
                     **{f"{s}_mrays": float(r[f"{s}_mrays"]) for s in sets},
                     **{f"{s}_vs_embree": float(r[f"{s}_mrays"]) / float(e[f"{s}_mrays"]) for s in sets},
                     "embree_build_ms": float(e["build_ms"])})
path = f"bench/results/sbvh-{sha}.csv"
with open(path, "w") as f:
    w = csv.DictWriter(f, fieldnames=["commit", *rows[0].keys()])
    w.writeheader()
    for r in rows:
        w.writerow({"commit": sha, **r})
print(f"written {path}\n")
print("| mesh | build | build ms | B/tri | SAH | " + " | ".join(sets) + " |")
print("|---|---|---:|---:|---:|" + "---:|" * len(sets))
for r in sorted(rows, key=lambda r: (r["mesh"], r["build"])):
    cells = " | ".join(f"{r[s + '_mrays']:.2f} ({r[s + '_vs_embree']:.2f})" for s in sets)
    print(f"| {r['mesh']} | {r['build']} | {r['build_ms']:.1f} | {r['bytes_per_prim']:.1f} | "
          f"{r['sah_cost']:.2f} | {cells} |")
PY
