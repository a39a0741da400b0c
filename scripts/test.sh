#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 clone: installs the packages,
# builds with warnings as errors, runs the tests, then builds and runs them again
# under AddressSanitizer + UndefinedBehaviorSanitizer (the slowest SPD conformance
# cases are left to the first run), runs each fuzz target for 60 s (clang
# libFuzzer, ASan + UBSan), then checks the command-line contract with
# ../shared/tools/contract-check. .ci/run calls exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/install-deps.sh --with-browser --with-fuzz
# The report's browser test must run here, not skip.
export WHITTED_REQUIRE_BROWSER=1

echo "== format check (clang-format)"
git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror

echo "== release build with warnings as errors, and tests"
cmake --workflow --preset ci

echo "== ASan + UBSan build and tests"
cmake --workflow --preset asan

echo "== fuzz targets, 60 s each (libFuzzer, ASan + UBSan)"
./scripts/fuzz.sh --time "${WHITTED_FUZZ_SECONDS:-60}"

if [ -x ../shared/tools/contract-check ]; then
  echo "== command-line contract"
  ../shared/tools/contract-check "$PWD/build/ci/whitted"
else
  echo "== ../shared/tools/contract-check not found: contract check skipped"
fi
