#!/usr/bin/env bash
# Installs the Debian 12 packages whitted builds, tests and benchmarks with.
# Idempotent: packages already present are left alone, and apt is only consulted
# when something is missing, so a second run costs a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
  libtinygltf-dev libglm-dev libtbb-dev nlohmann-json3-dev libcli11-dev
  libtinyobjloader-dev libgtest-dev libgmock-dev libbenchmark-dev
  libdraco-dev libmeshoptimizer-dev
  fonts-dejavu-core
)

for arg in "$@"; do
  case "$arg" in
    # The HTML regression report is checked in a real browser; only the test
    # command asks for it, so rendering does not pull Chromium in.
    --with-browser) packages+=(chromium chromium-driver) ;;
    # The fuzz targets are built with clang's libFuzzer (scripts/fuzz.sh).
    --with-fuzz) packages+=(clang libclang-rt-14-dev) ;;
    # POV-Ray 3.7, the reference renderer of bench/povray.sh.
    --with-povray) packages+=(povray) ;;
    *) echo "install-deps: unknown option $arg (expected --with-browser, --with-fuzz, --with-povray)" >&2; exit 2 ;;
  esac
done


missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
