#!/usr/bin/env bash
# From a fresh Debian 12 clone: installs the packages, builds the release binary
# and renders scenes/showcase.json to out/showcase.exr (linear) and out/showcase.png (sRGB).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release -DWHITTED_BUILD_TESTS=OFF -DWHITTED_BUILD_BENCH=OFF
cmake --build --preset release --target whitted
mkdir -p out
./build/release/whitted render scenes/showcase.json -o out/showcase.exr --stats out/showcase-stats.json
./build/release/whitted render scenes/showcase.json -o out/showcase.png --quiet
echo "wrote $PWD/out/showcase.exr, $PWD/out/showcase.png and $PWD/out/showcase-stats.json"
