#!/usr/bin/env bash
# Runs every libFuzzer target of a -DLIBRIB_FUZZ=ON build for MINUTES minutes each, one
# after the other on one core, and prints executions, exec/s and coverage per target.
#
#   tests/fuzz/run-all.sh MINUTES [BUILD_DIR] [TARGET...]
#
# BUILD_DIR defaults to build-fuzz (configure it with clang: docs/reliability.md,
# "Fuzzing"). Each target starts from its committed seeds (corpus/fuzz/<target>, read only)
# plus what earlier runs found (BUILD_DIR/fuzz-work/<target>/corpus), with its dictionary
# tests/fuzz/<target>.dict. A crash, leak, timeout (10 s) or out-of-memory (2 GiB) stops
# that target and is saved as BUILD_DIR/fuzz-work/<target>/crash-* (or leak-, timeout-,
# oom-); the script then goes on with the next target and exits 1 at the end. With
# LIBRIB_FUZZ_KEEP_GOING=1 a target goes on after a finding (libFuzzer's fork mode) and
# collects them all.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if (($# < 1)) || ! [[ $1 =~ ^[0-9]+$ ]]; then
  echo "usage: $0 MINUTES [BUILD_DIR] [TARGET...]" >&2
  exit 2
fi
minutes=$1
build="${2:-$root/build-fuzz}"
shift $(($# >= 2 ? 2 : 1))
targets=("$@")
((${#targets[@]})) || targets=(parser binary check format roundtrip gltf obj render)

status=0
summary="$build/fuzz-work/summary.txt"
mkdir -p "$build/fuzz-work"
printf '%-10s %12s %8s %8s %10s %7s %8s %7s  %s\n' target executions cpu-s exec/s exec/cpu-s edges features corpus findings |
  tee "$summary"
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz_$t"
  [[ -x $exe ]] || exe="$build/fuzz_$t"
  if [[ ! -x $exe ]]; then
    echo "fuzz_$t not found in $build (configure with -DLIBRIB_FUZZ=ON and build it)" >&2
    status=2
    continue
  fi
  work="$build/fuzz-work/$t"
  mkdir -p "$work/corpus"
  extra=()
  if [[ ${LIBRIB_FUZZ_KEEP_GOING:-0} == 1 ]]; then
    extra=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  fi
  # CPU time too: on a shared machine exec/s of wall time says more about the load than
  # about the target.
  TIMEFORMAT='%U %S'
  { time "$exe" -max_total_time=$((minutes * 60)) -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
      -max_len=4096 -print_final_stats=1 -dict="$root/tests/fuzz/$t.dict" -artifact_prefix="$work/" \
      "${extra[@]}" "$work/corpus" "$root/corpus/fuzz/$t" > "$work/log.txt" 2>&1; } 2> "$work/cpu.txt"
  rc=$?
  statistic() { awk -v key="stat::$1:" '$1 == key { v = $2 } END { print v }' "$work/log.txt"; }
  execs=$(statistic number_of_executed_units)
  # Fork mode prints no final statistics: its progress lines start with the executions so far.
  [[ -n $execs ]] || execs=$(grep -o '^#[0-9]*: cov' "$work/log.txt" | tail -1 | tr -dc '0-9')
  speed=$(statistic average_exec_per_sec)
  cpu=$(awk '{ printf "%.1f", $1 + $2 }' "$work/cpu.txt")
  cpuspeed=$(awk -v n="${execs:-0}" '{ c = $1 + $2; if (c > 0) printf "%d", n / c; else print "?" }' "$work/cpu.txt")
  edges=$(grep -o 'cov: [0-9]*' "$work/log.txt" | tail -1 | grep -o '[0-9]*$')
  features=$(grep -o 'ft: [0-9]*' "$work/log.txt" | tail -1 | grep -o '[0-9]*$')
  corpus=$(find "$work/corpus" -type f | wc -l)
  findings=$(find "$work" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf '%-10s %12s %8s %8s %10s %7s %8s %7s  %s\n' "$t" "${execs:-?}" "${cpu:-?}" "${speed:-?}" "${cpuspeed:-?}" \
    "${edges:-?}" "${features:-?}" "$corpus" "$findings" | tee -a "$summary"
  if ((rc != 0 || findings > 0)); then
    echo "  fuzz_$t exited $rc; log $work/log.txt" | tee -a "$summary"
    status=1
  fi
done
exit $status
