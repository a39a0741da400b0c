#!/usr/bin/env bash
# Renders every scene of scenes/ and seven SPD scenes with an older build and
# this one (float EXR, 256 x 192, each scene's own sampling) and compares every
# pixel exactly (whitted diff --fail 0 --warn 0): speed work must change none.
# usage: bench/identical.sh OLD_WHITTED   (e.g. a build of an earlier commit)
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: bench/identical.sh OLD_WHITTED}
tmp=$(mktemp -d)
for s in scenes/*.json ../shared/scenes/spd/{balls-s4,gears-s4,mount-s6,rings-s7,teapot-s12,tetra-s6,tree-s11}.nff; do
  n=$(basename $s)
  "$old" render $s -o $tmp/old-$n.exr --width 256 --height 192 -q 2>/dev/null
  ./build/release/whitted render $s -o $tmp/new-$n.exr --width 256 --height 192 -q 2>/dev/null
  r=$(./build/release/whitted diff $tmp/old-$n.exr $tmp/new-$n.exr --fail 0 --warn 0 2>&1 | grep -E "Max error|PASS|FAIL" | tr '\n' ' ')
  echo "$n: $r"
done
