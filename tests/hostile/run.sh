#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Runs one tool on one hostile input under limits and checks the bar of issue 12:
# exit status 0, 1 or 2 (not a signal, not a time limit), at most 16 KiB of diagnostics,
# no C0 control byte but \n and \t in diagnostics. Known failures (known_failures.txt,
# "<input> <tool> <helper>") that still fail exit 77 (CTest: skipped, with the reason);
# a listed case that passes fails, so its entry gets removed.
# With --expect-clean (the controls) the tool must also exit 0.
# Usage: run.sh <tool> <exe> <input> <workdir> <known_failures.txt> [--expect-clean]
tool=$1 exe=$2 input=$3 work=$4 known=$5 clean=$6
name=$(basename "$input")
mkdir -p "$work" || exit 1
out="$work/stdout" err="$work/stderr"
case $tool in
    ribcheck)       set -- "$exe" --follow-archives "$input" ;;
    ribfmt)         set -- "$exe" "$input" ;;
    ribconv-binary) set -- "$exe" --binary -o "$work/out.rib" "$input" ;;
    ribconv-ascii)  set -- "$exe" --ascii --inline-archives -o "$work/out.rib" "$input" ;;
    ribrender)      set -- "$exe" -q --threads 1 --samples 1 --crop 0 0.05 0 0.05 -o "$work/out.png" "$input" ;;
    ribdiff)        set -- "$exe" --follow-archives "$(dirname "$0")/../../corpus/examples/scene.rib" "$input" ;;
    gltf2rib|obj2rib) set -- "$exe" -o "$work/out.rib" "$input" ;;
    *) echo "run.sh: unknown tool $tool"; exit 1 ;;
esac

# 2 GiB of address space (HOSTILE_ADDRESS_LIMIT_KIB: "unlimited" under ASan, which reserves
# terabytes), 256 MiB per output file, 10 s of CPU time (HOSTILE_TIME_LIMIT_S; SIGXCPU, then
# SIGKILL) and six times that of wall time. Work is bounded by CPU time, so the verdict does not
# depend on how loaded the machine is; the wall limit catches a tool blocked without working.
vlimit=${HOSTILE_ADDRESS_LIMIT_KIB:-2097152}
tlimit=${HOSTILE_TIME_LIMIT_S:-10}
wlimit=$((tlimit * 6))
( ulimit -v "$vlimit" && ulimit -f 524288 && ulimit -t "$tlimit" && exec timeout -s KILL "$wlimit" "$@" ) >"$out" 2>"$err"
rc=$?

problems=""
[ "$clean" = --expect-clean ] && [ "$rc" != 0 ] && problems="$problems; a clean input must exit 0, exited $rc"
case $rc in
    0|1|2) ;;
    137) problems="$problems; killed after $wlimit s of wall time or $tlimit s of CPU time (or out of memory)" ;;
    152) problems="$problems; used more than $tlimit s of CPU time" ;;
    *) if [ "$rc" -gt 128 ]; then problems="$problems; died of signal $((rc - 128))"
       else problems="$problems; exit status $rc (expected 0, 1 or 2)"; fi ;;
esac
# Diagnostics: stderr for every tool, stdout too for ribcheck (its report).
diag_files="$err"
[ "$tool" = ribcheck ] && diag_files="$err $out"
for f in $diag_files; do
    size=$(wc -c < "$f")
    [ "$size" -gt 16384 ] && problems="$problems; $(basename "$f") has $size bytes of diagnostics (limit 16384)"
    if LC_ALL=C tr -d '\n\t\040-\176\200-\377' < "$f" | LC_ALL=C grep -q .; then
        problems="$problems; $(basename "$f") holds raw control bytes"
    fi
done

listed=$(awk -v n="$name" -v t="$tool" '$1 == n && $2 == t { print $3 }' "$known")
if [ -n "$problems" ]; then
    echo "$tool $name:${problems#;}"
    echo "--- first lines of stderr:"; head -c 1500 "$err" | LC_ALL=C tr -c '\n\t\040-\176' '?'; echo
    if [ -n "$listed" ]; then
        echo "known failure (tests/hostile/known_failures.txt): $(awk -v n="$name" -v t="$tool" '$1 == n && $2 == t { $1 = $2 = ""; print }' "$known")"
        exit 77
    fi
    exit 1
fi
if [ -n "$listed" ]; then
    # Known failures are failures of the plain build's limits; a sanitized run widens them
    # (tests.cmake), so there a listed case may pass, and the plain run keeps the list honest.
    if [ "$vlimit" = unlimited ]; then
        echo "$tool $name: within the widened limits of a sanitized run (listed in known_failures.txt)"
        exit 0
    fi
    echo "$tool $name passes now: remove its line from tests/hostile/known_failures.txt"
    exit 1
fi
echo "$tool $name: exit $rc, within the limits"
exit 0
