#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz preset: clang, ASan + UBSan) and runs each
# for a given time, two at a time on this machine's two cores.
#
#   scripts/fuzz.sh [--time SECONDS] [--jobs N] [TARGET[=SECONDS]...]
#
# TARGET: json nff obj ply gltf render_cli (default: all); --time (default 60)
# is per target, TARGET=SECONDS sets one target's own. Each target uses its
# dictionary (fuzz/TARGET.dict). The corpus grows in build/fuzz/corpus/TARGET
# from run to run and is seeded from scripts/fuzz_seeds.py; crashes, sanitizer
# reports, hangs (10 s) and out-of-memory inputs land in
# build/fuzz/findings/TARGET/. Each run appends
# "date,commit,target,seconds,execs,findings" to build/fuzz/runs.csv (seconds
# as fuzzed: libFuzzer stops at its first finding). Exits 1 when any target
# found something: fix it, then add the input to tests/data/fuzz/TARGET/ (the
# fuzz.TARGET.regressions tests replay them all).
set -euo pipefail
cd "$(dirname "$0")/.."

time_s=60
jobs=2
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) time_s="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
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
  local t="$1" time_s="$2"
  local corpus="$out/corpus/$t" findings="$out/findings/$t" log="$out/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$out/logs"
  # Seeds first, then the kept corpus, so new coverage is written to the corpus.
  local rc=0 start=$SECONDS
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" \
    LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
    UBSAN_OPTIONS="print_stacktrace=1" \
    "$out/fuzz/${t}_fuzzer" "$corpus" "$out/seeds/$t" -dict="fuzz/$t.dict" \
    -max_total_time="$time_s" -timeout=10 -rss_limit_mb=4096 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1 || rc=$?
  # libFuzzer's own count of seconds fuzzed, else the wall time (it stops at a finding).
  local elapsed execs
  elapsed=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  elapsed=${elapsed:-$((SECONDS - start))}
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  local found
  found=$(find "$findings" -type f | wc -l)
  echo "$(date -u +%FT%TZ),$commit,$t,$elapsed,${execs:-0},$found" >>"$out/runs.csv"
  printf 'fuzz %-10s %5d s  %10s execs  exit %d  findings %d  (%s)\n' \
    "$t" "$elapsed" "${execs:-?}" "$rc" "$found" "$log"
  return $((rc != 0 || found != 0))
}

status=0
running=0
for spec in "${targets[@]}"; do
  t=${spec%%=*}
  seconds=$time_s
  [ "$spec" != "$t" ] && seconds=${spec#*=}
  [ -x "$out/fuzz/${t}_fuzzer" ] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
  if [ "$running" -ge "$jobs" ]; then
    wait -n || status=1  # the first to finish frees its core
    running=$((running - 1))
  fi
  run_one "$t" "$seconds" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
[ $status -eq 0 ] || echo "fuzz.sh: findings above; see build/fuzz/findings/" >&2
exit $status
