#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the librib benchmarks against freshly generated files in a temporary directory and
# prints one table. Builds nothing: build first (e.g. `cmake --build build`), then
#   bench/run.sh [--build DIR] [--mb 200] [--big-mb 1000] [--runs 3] [--clock wall|cpu] [--keep]
# --big-mb adds a second, larger file to the streaming-memory table (0 = none); --clock cpu
# takes ratios from CPU time, for a machine that other work is using.
# The temporary directory is $TMPDIR (default /tmp); it needs about 2.5x --mb plus --big-mb.
set -euo pipefail

build=""
mb=200
big_mb=0
runs=3
clock=wall
keep=0
usage() { sed -n '3,8p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --mb) mb="$2"; shift 2 ;;
    --big-mb) big_mb="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --clock) clock="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [[ -z "$build" ]]; then
  for candidate in "$here/../build" "$PWD" "$PWD/build"; do
    if [[ -x "$candidate/bench/rib_bench" ]]; then build="$candidate"; break; fi
  done
fi
gen="$build/bench/rib_benchgen"
bench="$build/bench/rib_bench"
for p in "$gen" "$bench"; do
  if [[ ! -x "$p" ]]; then
    echo "run.sh: '$p' not found; build first and pass --build DIR" >&2
    exit 2
  fi
done

tmp="$(mktemp -d "${TMPDIR:-/tmp}/librib-bench.XXXXXX")"
if [[ $keep -eq 0 ]]; then trap 'rm -rf "$tmp"' EXIT; else echo "files kept in $tmp"; fi

echo "generating ${mb} MB scene in $tmp ..."
"$gen" --mb "$mb" --seed 1 -o "$tmp/bench.rib"
# The binary twin: the same calls through the binary encoder.
args=(--ascii "$tmp/bench.rib" --gzip "$tmp/bench.rib.gz" --runs "$runs" --clock "$clock" --tmp "$tmp")
if "$gen" --binary --mb "$mb" --seed 1 -o "$tmp/bench.ribb" 2>"$tmp/gen.err"; then
  cat "$tmp/gen.err" >&2
  args+=(--binary "$tmp/bench.ribb")
else
  echo "run.sh: no binary twin: $(cat "$tmp/gen.err")" >&2
fi
gzip -6 -c "$tmp/bench.rib" > "$tmp/bench.rib.gz"

# Several smaller files for the ribcheck -j 2 speed-up.
quarter=$(( mb / 4 > 0 ? mb / 4 : 1 ))
for seed in 2 3 4 5; do
  "$gen" --mb "$quarter" --seed "$seed" -o "$tmp/multi$seed.rib" 2>/dev/null
  args+=(--multi "$tmp/multi$seed.rib")
done

if [[ "$big_mb" -gt 0 ]]; then
  echo "generating ${big_mb} MB scene ..."
  "$gen" --mb "$big_mb" --seed 7 -o "$tmp/big.rib"
  args+=(--big "$tmp/big.rib")
fi

echo
"$bench" "${args[@]}"

# ribdiff against the reader on the same files (issue 17), when it was built.
if [[ -x "$build/bench/rib_bench_diff" && -f "$tmp/bench.ribb" ]]; then
  echo
  "$build/bench/rib_bench_diff" --ascii "$tmp/bench.rib" --binary "$tmp/bench.ribb" --tmp "$tmp" --runs "$runs" --clock "$clock"
fi
