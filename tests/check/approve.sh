#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates corpus/expected/shared-corpus.ribcheck.txt: ribcheck over every file of the
# shared corpus (../shared/corpus/rib), paths relative to it, plus the exit status. Run it
# after a deliberate change to the rules, review `git diff corpus/expected`, commit.
# A transcript with an error whose (file, rule) is not in
# corpus/expected/shared-corpus.allowed-errors.tsv is refused (left as <out>.rejected):
# a new error is reviewed and added to that list with its reason first.
#
# usage: tests/check/approve.sh [path/to/ribcheck]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
ribcheck=${1:-$root/../build-check/tools/ribcheck/ribcheck}
corpus=${LIBRIB_SHARED_CORPUS:-$root/../shared/corpus}/rib
out=$root/corpus/expected/shared-corpus.ribcheck.txt
[ -x "$ribcheck" ] || { echo "approve.sh: no ribcheck at $ribcheck" >&2; exit 2; }
[ -d "$corpus" ] || { echo "approve.sh: no shared corpus at $corpus" >&2; exit 2; }
ribcheck=$(cd "$(dirname "$ribcheck")" && pwd)/$(basename "$ribcheck")
mkdir -p "$(dirname "$out")"
tmp=$out.tmp
cd "$corpus"
mapfile -t files < <(find . -type f | sed 's|^\./||' | LC_ALL=C sort)
set +e
"$ribcheck" --no-config --color never -j 2 "${files[@]}" > "$tmp"
status=$?
set -e
echo "# exit status: $status" >> "$tmp"
if ! "$root/tests/check/check_allowed_errors.sh" "$tmp"; then
    mv "$tmp" "$out.rejected"
    echo "approve.sh: not approved; the transcript is $out.rejected" >&2
    exit 1
fi
mv "$tmp" "$out"
echo "approve.sh: wrote $out ($(grep -c ': error: ' "$out") errors, $(grep -c ': warning: ' "$out") warnings)"
