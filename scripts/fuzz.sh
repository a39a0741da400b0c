#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz preset: clang, ASan + UBSan) and runs each
# for a given time, two at a time on this machine's two cores.
#
#   scripts/fuzz.sh [--time SECONDS] [--jobs N] [--ci] [TARGET...]
#
# TARGET: json nff obj ply gltf render_cli (default: all). --time is per target
# (default 60). The corpus grows in build/fuzz/corpus/TARGET across runs and is
# seeded from scripts/fuzz_seeds.py; crashes, hangs (10 s) and out-of-memory
# inputs land in build/fuzz/findings/TARGET/. Each run appends
# "date,commit,target,seconds,execs,findings" to build/fuzz/runs.csv (seconds as
# run: libFuzzer stops at its first finding). Exits 1
# when any target found something: turn each finding into a file in
# tests/data/fuzz/ (the regression test replays them all).
set -euo pipefail
cd "$(dirname "$0")/.."

time_s=60
jobs=2
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) time_s="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --ci) shift ;;  # accepted for clarity in .ci logs; CI is just --time 60
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=(json nff obj ply gltf render_cli)

./scripts/install-deps.sh --with-fuzz
cmake --preset fuzz >/dev/null
cmake --build build/fuzz

out=build/fuzz
rm -rf "$out/seeds"
python3 scripts/fuzz_seeds.py "$out/seeds" >/dev/null
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
[ -f "$out/runs.csv" ] || echo "date,commit,target,seconds,execs,findings" >"$out/runs.csv"

run_one() {
  local t="$1"
  local corpus="$out/corpus/$t" findings="$out/findings/$t" log="$out/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$out/logs"
  # Seeds first, then the kept corpus, so new coverage is written to the corpus.
  local rc=0 start=$SECONDS
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" \
    UBSAN_OPTIONS="print_stacktrace=1" \
    "$out/fuzz/${t}_fuzzer" "$corpus" "$out/seeds/$t" \
    -max_total_time="$time_s" -timeout=10 -rss_limit_mb=4096 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1 || rc=$?
  local elapsed=$((SECONDS - start)) execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  local found
  found=$(find "$findings" -type f | wc -l)
  echo "$(date -u +%FT%TZ),$commit,$t,$elapsed,${execs:-0},$found" >>"$out/runs.csv"
  printf 'fuzz %-10s %5d s  %10s execs  exit %d  findings %d  (%s)\n' \
    "$t" "$elapsed" "${execs:-?}" "$rc" "$found" "$log"
  return $((rc != 0 || found != 0))
}

status=0
pids=()
for t in "${targets[@]}"; do
  [ -x "$out/fuzz/${t}_fuzzer" ] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ $status -eq 0 ] || echo "fuzz.sh: findings above; see build/fuzz/findings/" >&2
exit $status
