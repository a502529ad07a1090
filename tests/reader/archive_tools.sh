#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The archive policy through the tools: archive_tools.sh CASE RIBCHECK RIBCONV RIBRENDER WORK_DIR
# Each CASE is one CTest test (tests/reader/tests.cmake); inputs are generated here, in the
# build tree. Exits non-zero with a message on failure.
set -u
CASE=$1
RIBCHECK=$2
RIBCONV=$3
RIBRENDER=$4
WORK=$5/$CASE
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1

fail() {
    echo "FAIL [$CASE]: $*" >&2
    exit 1
}
# run WANT CMD...: runs CMD with a time limit, output in out.txt / err.txt, checks its status.
run() {
    want=$1
    shift
    timeout 60 "$@" > out.txt 2> err.txt
    got=$?
    [ "$got" -eq "$want" ] || { cat err.txt >&2; fail "'$*' exited $got, expected $want"; }
}
has() { grep -q -- "$1" "$2" || { cat "$2" >&2; fail "'$1' not in $2"; }; }
hasnt() { ! grep -q -- "$1" "$2" || { cat "$2" >&2; fail "'$1' in $2"; }; }
small() { [ "$(wc -c < "$1")" -lt "$2" ] || fail "$1 has $(wc -c < "$1") bytes, expected under $2"; }

# fanout N: top.rib reads f1 twice, each fK reads fK+1 twice (2^N reads in all).
fanout() {
    printf 'ReadArchive "f1.rib"\nReadArchive "f1.rib"\n' > top.rib
    k=1
    while [ "$k" -lt "$1" ]; do
        n=$((k + 1))
        printf 'ReadArchive "f%d.rib"\nReadArchive "f%d.rib"\n' "$n" "$n" > "f$k.rib"
        k=$n
    done
    printf 'Sphere 1 -1 1 360\n' > "f$1.rib"
}
SCENE_HEAD='Format 8 8 1
Projection "perspective" "fov" [40]
Translate 0 0 5
WorldBegin
'

case $CASE in
check_project_root)
    mkdir -p scenes assets
    printf 'WorldBegin\nReadArchive "assets/chair.rib"\nWorldEnd\n' > scenes/shot.rib
    printf 'Sphere 1 -1 1 360\n' > assets/chair.rib
    run 0 "$RIBCHECK" --no-config scenes/shot.rib
    run 0 "$RIBCHECK" --no-config --follow-archives scenes/shot.rib
    cd scenes || fail "cd"
    run 1 "$RIBCHECK" --no-config shot.rib
    has "archive-not-found" out.txt
    has "tried 'assets/chair.rib'" out.txt   # relative to where ribcheck runs
    ;;
check_not_regular)
    mkfifo fifo.rib
    printf 'WorldBegin\nReadArchive "/dev/zero"\nReadArchive "fifo.rib"\nWorldEnd\n' > main.rib
    run 1 "$RIBCHECK" --no-config main.rib
    has "archive-not-regular" out.txt
    run 1 "$RIBCHECK" --no-config --follow-archives main.rib
    has "'/dev/zero' ('/dev/zero') is not read: it is a character device" out.txt
    has "it is a FIFO, not a regular file" out.txt
    ;;
check_archive_root)
    mkdir root
    printf 'Sides 2\n' > secret.rib
    ln -s ../secret.rib root/link.rib
    printf 'WorldBegin\nReadArchive "link.rib"\nReadArchive "../secret.rib"\nWorldEnd\n' > root/main.rib
    run 0 "$RIBCHECK" --no-config --follow-archives root/main.rib
    run 1 "$RIBCHECK" --no-config --follow-archives --archive-root root root/main.rib
    [ "$(grep -c 'archive-outside-root' out.txt)" -eq 2 ] || fail "two archives outside the root"
    run 2 "$RIBCHECK" --no-config --archive-root root/main.rib root/main.rib
    has "is not a directory" err.txt
    ;;
check_cross_file_inline)
    printf 'ArchiveBegin "box"\nSphere 1 -1 1 360\nArchiveEnd\n' > defs.rib
    printf 'WorldBegin\nReadArchive "box"\nWorldEnd\n' > shot.rib
    run 1 "$RIBCHECK" --no-config shot.rib
    has "archive-not-found" out.txt
    run 0 "$RIBCHECK" --no-config defs.rib shot.rib
    run 0 "$RIBCHECK" --no-config -j 2 defs.rib shot.rib
    run 0 "$RIBCHECK" --no-config --follow-archives defs.rib shot.rib
    run 1 "$RIBCHECK" --no-config shot.rib defs.rib   # defined after its use: not found
    has "archive-not-found" out.txt
    ;;
check_fanout)
    fanout 40
    run 1 "$RIBCHECK" --no-config --follow-archives top.rib
    has "archive-budget" out.txt
    has "raise it with --max-archive-reads" out.txt
    small out.txt 4096
    run 1 "$RIBCHECK" --no-config --follow-archives --max-archive-reads 30 top.rib
    has "more than 30 archives read" out.txt
    ;;
conv_not_regular)
    mkfifo fifo.rib
    printf 'ReadArchive "/dev/zero"\nReadArchive "fifo.rib"\nSides 1\n' > main.rib
    run 1 "$RIBCONV" --inline-archives main.rib
    has "archive-not-regular" err.txt
    has "Sides 1" out.txt
    ;;
conv_fanout)
    fanout 40
    run 1 "$RIBCONV" --inline-archives top.rib
    has "archive-budget" err.txt
    small err.txt 4096
    run 1 "$RIBCONV" --inline-archives --max-archive-reads 2000 top.rib
    has "more than 2000 archives read" err.txt
    fanout 10
    run 0 "$RIBCONV" --inline-archives top.rib
    [ "$(grep -c Sphere out.txt)" -eq 1024 ] || fail "2^10 spheres expected"
    ;;
conv_zip_member)
    printf 'Sides 2\n' > part.rib
    if ! command -v zip > /dev/null; then echo "zip not installed"; exit 77; fi
    zip -q pkg.zip part.rib || fail "zip"
    printf 'ReadArchive "pkg.zip!part.rib"\nReadArchive "pkg.zip!gone.rib"\n' > main.rib
    run 1 "$RIBCONV" --inline-archives main.rib
    has "Sides 2" out.txt
    has "has no member 'gone.rib'" err.txt
    ;;
render_not_regular)
    { printf '%s' "$SCENE_HEAD"; printf 'ReadArchive "/dev/zero"\nSphere 1 -1 1 360\nWorldEnd\n'; } > main.rib
    run 1 "$RIBRENDER" -q -o out.png main.rib
    has "archive-not-regular" err.txt
    [ -s out.png ] || fail "no image"
    ;;
render_inline_replay)
    {
        printf '%s' "$SCENE_HEAD"
        printf 'ArchiveBegin "a0"\nSphere 0.1 -0.1 0.1 360\nArchiveEnd\n'
        k=1
        while [ "$k" -le 40 ]; do
            printf 'ArchiveBegin "a%d"\nReadArchive "a%d"\nReadArchive "a%d"\nArchiveEnd\n' "$k" $((k - 1)) $((k - 1))
            k=$((k + 1))
        done
        printf 'ReadArchive "a40"\nWorldEnd\n'
    } > main.rib
    run 1 "$RIBRENDER" -q --max-replayed-requests 100000 -o out.png main.rib
    has "archive-budget" err.txt
    has "raise it with --max-replayed-requests" err.txt
    small err.txt 4096
    ;;
render_run_program)
    printf '#!/bin/sh\nread line\nprintf "Sphere 1 -1 1 360\\n\\377"\n' > good.sh
    printf '#!/bin/sh\nsleep 30\n' > slow.sh
    printf '#!/bin/sh\nread line\nexit 3\n' > failing.sh
    printf '#!/bin/sh\nwhile :; do printf "Sides 1\\n"; done\n' > flood.sh
    chmod +x good.sh slow.sh failing.sh flood.sh
    for p in good slow failing flood; do
        { printf '%s' "$SCENE_HEAD"; printf 'Procedural "RunProgram" ["./%s.sh" ""] [-1 1 -1 1 -1 1]\nWorldEnd\n' "$p"; } > "$p.rib"
    done
    run 0 "$RIBRENDER" -q --allow-run-program -o good.png good.rib
    run 1 "$RIBRENDER" -q --allow-run-program --run-program-timeout 1 -o slow.png slow.rib
    has "did not finish within" err.txt
    run 1 "$RIBRENDER" -q --allow-run-program -o failing.png failing.rib
    has "exited with status 3" err.txt
    run 1 "$RIBRENDER" -q --allow-run-program --max-program-output 100000 -o flood.png flood.rib
    has "wrote more than 100000 bytes" err.txt
    run 0 "$RIBRENDER" -q -o not-run.png slow.rib   # not allowed: never run, a warning only
    has "not executed unless explicitly allowed" err.txt
    ;;
*)
    fail "unknown case"
    ;;
esac
exit 0
