#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Checks that every error in a ribcheck transcript is a (file, rule) pair of the allow-list
# (corpus/expected/shared-corpus.allowed-errors.tsv), and that every row of the list is
# still used, so the list stays the reviewed set of errors. Prints each difference.
#
# usage: tests/check/check_allowed_errors.sh TRANSCRIPT [ALLOW_LIST]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
transcript=$1
list=${2:-$root/corpus/expected/shared-corpus.allowed-errors.tsv}
[ -f "$transcript" ] || { echo "check_allowed_errors.sh: no transcript $transcript" >&2; exit 2; }
[ -f "$list" ] || { echo "check_allowed_errors.sh: no allow-list $list" >&2; exit 2; }
# Finding lines start in column 1 (snippets are indented, notes say "note:"). An error
# without a position, or in a form this does not know, is reported as "?".
found=$(LC_ALL=C grep -E '^((error|fatal): |[^ #].*: (error|fatal): )' "$transcript" |
        LC_ALL=C sed -E 's/^(.+):([0-9]+:[0-9]+|@[0-9]+): (error|fatal): .* \[([a-z0-9-]+)\]$/\1\t\4/; t; s/^/?\t/' |
        LC_ALL=C sort -u || true)
allowed=$(LC_ALL=C grep -v '^#' "$list" | LC_ALL=C awk -F'\t' 'NF >= 2 { print $1 "\t" $2 }' | LC_ALL=C sort -u)
new=$(LC_ALL=C comm -23 <(printf '%s\n' "$found") <(printf '%s\n' "$allowed") | sed '/^$/d')
stale=$(LC_ALL=C comm -13 <(printf '%s\n' "$found") <(printf '%s\n' "$allowed") | sed '/^$/d')
status=0
if [ -n "$new" ]; then
    echo "errors not in the allow-list $list (read the file; if the error is right, add a row with why):"
    printf '%s\n' "$new" | sed 's/^/  /'
    status=1
fi
if [ -n "$stale" ]; then
    echo "allow-list rows no transcript error uses any more (remove them):"
    printf '%s\n' "$stale" | sed 's/^/  /'
    status=1
fi
exit $status
