#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Tool tests for ribfmt and ribconv: tool_tests.sh CASE RIBFMT RIBCONV SOURCE_DIR WORK_DIR
# Each CASE is one CTest test (see tests.cmake). Exits non-zero with a message on failure.
set -u
CASE=$1
RIBFMT=$2
RIBCONV=$3
SRC=$4
WORK=$5/$CASE
CORPUS=$SRC/corpus/write
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1

fail() {
    echo "FAIL [$CASE]: $*" >&2
    exit 1
}
# expect_rc WANT CMD...: runs CMD, checks its exit status.
expect_rc() {
    want=$1
    shift
    "$@"
    got=$?
    [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want"
}

case $CASE in
fmt_stdin_stdout)
    printf 'Sides   1\nWorldBegin Sides 2\n' > in.rib
    printf 'Sides 1\nWorldBegin\n  Sides 2\n' > want.rib
    "$RIBFMT" < in.rib > out1.rib || fail "stdin"
    cmp -s out1.rib want.rib || fail "stdin output differs"
    "$RIBFMT" - < in.rib > out2.rib || fail "-"
    cmp -s out2.rib want.rib || fail "'-' output differs"
    "$RIBFMT" in.rib > out3.rib || fail "file"
    cmp -s out3.rib want.rib || fail "file output differs"
    "$RIBFMT" out3.rib | cmp -s - want.rib || fail "not idempotent"
    ;;
fmt_config_discovery)
    mkdir -p proj/sub other
    printf 'indent = 4\nwidth = 40\n' > proj/.ribfmt.toml
    printf 'indent = 1\n' > other/alt.toml
    printf 'AttributeBegin\nSides 1\nAttributeEnd\n' > proj/sub/a.rib
    "$RIBFMT" proj/sub/a.rib | grep -qx '    Sides 1' || fail "config not found walking up"
    "$RIBFMT" --stdin-filename proj/sub/b.rib < proj/sub/a.rib | grep -qx '    Sides 1' ||
        fail "--stdin-filename does not drive config lookup"
    "$RIBFMT" < proj/sub/a.rib | grep -qx '  Sides 1' || fail "stdin without a name used a config"
    "$RIBFMT" --config other/alt.toml proj/sub/a.rib | grep -qx ' Sides 1' || fail "--config ignored"
    "$RIBFMT" --indent 3 proj/sub/a.rib | grep -qx '   Sides 1' || fail "command line does not override"
    printf 'indnet = 4\n' > other/bad.toml
    expect_rc 2 "$RIBFMT" --config other/bad.toml proj/sub/a.rib > out.txt 2> err.txt
    grep -q "unknown key 'indnet'" err.txt || fail "bad key not reported"
    [ -s out.txt ] && fail "output written despite a bad config"
    printf 'width = "wide"\n' > other/bad2.toml
    expect_rc 2 "$RIBFMT" --config other/bad2.toml proj/sub/a.rib 2> /dev/null
    ;;
fmt_lines)
    printf 'Sides   1\nSides   2\nSides   3\n' > in.rib
    "$RIBFMT" --lines 2:2 in.rib > out.rib || fail "--lines"
    printf 'Sides   1\nSides 2\nSides   3\n' | cmp -s - out.rib || fail "--lines changed other lines"
    "$RIBFMT" --lines 2:3 --stdin-filename in.rib - < in.rib > out2.rib || fail "--lines on stdin"
    printf 'Sides   1\nSides 2\nSides 3\n' | cmp -s - out2.rib || fail "--lines 2:3 wrong"
    expect_rc 2 "$RIBFMT" --lines 3:2 in.rib 2> /dev/null
    expect_rc 2 "$RIBFMT" --lines x in.rib 2> /dev/null
    ;;
fmt_check)
    cp "$CORPUS/messy.rib" messy.rib
    "$RIBFMT" messy.rib > tidy.rib || fail "format"
    expect_rc 0 "$RIBFMT" --check tidy.rib > out.txt
    [ -s out.txt ] && fail "--check printed something for a formatted file"
    expect_rc 1 "$RIBFMT" --check tidy.rib messy.rib > out.txt
    [ "$(cat out.txt)" = "messy.rib" ] || fail "--check should list exactly messy.rib, got: $(cat out.txt)"
    cmp -s messy.rib "$CORPUS/messy.rib" || fail "--check modified the file"
    ;;
fmt_diff)
    printf 'Sides   1\nSides 2\n' > in.rib
    expect_rc 1 "$RIBFMT" --diff in.rib > out.diff
    printf -- '--- in.rib\n+++ in.rib\n@@ -1,2 +1,2 @@\n-Sides   1\n+Sides 1\n Sides 2\n' | cmp -s - out.diff ||
        fail "unexpected diff: $(cat out.diff)"
    "$RIBFMT" in.rib > tidy.rib
    expect_rc 0 "$RIBFMT" --diff tidy.rib > out2.diff
    [ -s out2.diff ] && fail "--diff printed a diff for a formatted file"
    ;;
fmt_in_place)
    cp "$CORPUS/messy.rib" a.rib
    chmod 640 a.rib
    "$RIBFMT" a.rib > want.rib
    expect_rc 0 "$RIBFMT" -i a.rib
    cmp -s a.rib want.rib || fail "-i result differs from stdout result"
    [ "$(stat -c %a a.rib)" = "640" ] || fail "-i lost the permissions ($(stat -c %a a.rib))"
    # An already formatted file is not touched at all.
    touch -d '2001-01-01 00:00:00' a.rib
    expect_rc 0 "$RIBFMT" -i a.rib
    [ "$(stat -c %Y a.rib)" = "$(date -d '2001-01-01 00:00:00' +%s)" ] || fail "-i touched an unchanged file"
    # A file with syntax errors: diagnostics, exit 2, file untouched.
    cp "$CORPUS/syntax_error.rib" bad.rib
    expect_rc 2 "$RIBFMT" -i bad.rib 2> err.txt
    cmp -s bad.rib "$CORPUS/syntax_error.rib" || fail "-i modified a file with syntax errors"
    grep -q 'bad.rib:2:11: error: ' err.txt || fail "no diagnostic: $(cat err.txt)"
    [ "$(ls -A | wc -l)" = "4" ] || fail "stray files left: $(ls -A)"
    expect_rc 2 "$RIBFMT" -i - < a.rib 2> /dev/null
    # A symbolic link: the file it names is rewritten, the link stays a link.
    printf 'Sides   1\n' > target.rib
    ln -s target.rib link.rib
    expect_rc 0 "$RIBFMT" -i link.rib
    [ -L link.rib ] || fail "-i replaced the symbolic link by a file"
    [ "$(cat target.rib)" = "Sides 1" ] || fail "-i did not rewrite the link's target"
    ;;
fmt_in_place_failure)
    # Writes that fail half way (file size limit, as a full disk would) or that are killed
    # must leave the original intact.
    i=0
    : > big.rib
    while [ $i -lt 400 ]; do
        cat "$CORPUS/messy.rib" >> big.rib
        i=$((i + 1))
    done
    cp big.rib orig.rib
    sh -c "trap '' XFSZ; ulimit -f 64; exec '$RIBFMT' -i big.rib" 2> err.txt
    rc=$?
    [ $rc -eq 2 ] || fail "failing write exited $rc, expected 2"
    cmp -s big.rib orig.rib || fail "failing write damaged the original"
    grep -q 'big.rib is unchanged' err.txt || fail "no message: $(cat err.txt)"
    [ "$(ls -A | wc -l)" = "3" ] || fail "temporary file left behind: $(ls -A)"
    sh -c "ulimit -f 64; exec '$RIBFMT' -i big.rib" 2> /dev/null
    [ $? -ne 0 ] || fail "the killed run reported success"
    cmp -s big.rib orig.rib || fail "killed run damaged the original"
    ;;
fmt_syntax_error)
    expect_rc 2 "$RIBFMT" "$CORPUS/syntax_error.rib" > out.txt 2> err.txt
    [ -s out.txt ] && fail "output written for a file with syntax errors"
    grep -q 'syntax_error.rib:2:11: error: .*\[unterminated-string\]' err.txt || fail "diagnostic: $(cat err.txt)"
    expect_rc 2 "$RIBFMT" --stdin-filename shown.rib < "$CORPUS/syntax_error.rib" > out.txt 2> err.txt
    grep -q '^shown.rib:2:11: error: ' err.txt || fail "--stdin-filename not used in messages: $(cat err.txt)"
    expect_rc 2 "$RIBFMT" no-such-file.rib 2> /dev/null
    ;;
fmt_binary_input)
    "$RIBCONV" --binary "$CORPUS/messy.rib" > scene.ribb || fail "ribconv"
    "$RIBCONV" --binary --gzip "$CORPUS/messy.rib" > scene.ribb.gz || fail "ribconv --gzip"
    "$RIBFMT" scene.ribb > a.rib || fail "binary input"
    "$RIBFMT" scene.ribb.gz > b.rib || fail "gzip binary input"
    cmp -s a.rib b.rib || fail "gzip and plain binary format differently"
    LC_ALL=C grep -q "$(printf '[\200-\377]')" a.rib && fail "binary bytes in the output"
    "$RIBCONV" a.rib > a.canon
    "$RIBCONV" "$CORPUS/messy.rib" > want.canon
    cmp -s a.canon want.canon || fail "formatted binary does not have the original requests"
    expect_rc 2 "$RIBFMT" -i scene.ribb 2> /dev/null
    ;;
conv_round_trip)
    "$RIBCONV" "$CORPUS/messy.rib" > canon.rib || fail "ascii"
    "$RIBCONV" --binary -o scene.ribb "$CORPUS/messy.rib" || fail "binary -o"
    "$RIBCONV" --ascii scene.ribb > back.rib || fail "binary -> ascii"
    cmp -s canon.rib back.rib || fail "ascii -> binary -> ascii changed the file"
    "$RIBCONV" --binary back.rib | cmp -s - scene.ribb || fail "binary is not reproducible"
    "$RIBCONV" --binary --gzip --level 9 -o z.rib "$CORPUS/messy.rib" || fail "gzip"
    [ "$(head -c 2 z.rib | od -An -tx1 | tr -d ' ')" = "1f8b" ] || fail "not gzip"
    "$RIBCONV" z.rib | cmp -s - canon.rib || fail "gzip round trip"
    "$RIBCONV" --binary - < "$CORPUS/messy.rib" | "$RIBCONV" - | cmp -s - canon.rib || fail "stdin/stdout"
    # Streamed inputs (a pipe, gzip) keep the precision a float cannot hold, as files do.
    printf 'Points "P" [0.1000000001 0 0 1.00000001e-05 2 3]\nTranslate 0.1000000001 0 0\n' > precise.rib
    gzip -c precise.rib > precise.rib.gz
    for input in "- < precise.rib" "precise.rib.gz" "precise.rib"; do
        eval "\"\$RIBCONV\" --binary $input" | "$RIBCONV" - | cmp -s - precise.rib || fail "doubles lost from $input"
    done
    "$RIBCONV" --indent 0 "$CORPUS/messy.rib" | grep -q '^Sphere 1 -1 1 360$' || fail "--indent 0"
    "$RIBCONV" --binary --no-integer-floats "$CORPUS/messy.rib" > floats.ribb || fail "--no-integer-floats"
    [ "$(wc -c < floats.ribb)" -gt "$(wc -c < scene.ribb)" ] || fail "--no-integer-floats did not change the encoding"
    "$RIBCONV" floats.ribb | cmp -s - canon.rib || fail "--no-integer-floats round trip"
    ;;
conv_split_frames)
    "$RIBCONV" --split-frames out "$CORPUS/frames.rib" || fail "split"
    [ "$(ls out | tr '\n' ' ')" = "frames.0001.rib frames.0002.rib frames.0003.rib " ] || fail "files: $(ls out)"
    for n in 1 2 3; do
        f=out/frames.000$n.rib
        grep -q '^Format 64 48 1$' "$f" || fail "$f lacks the global options"
        grep -q '^Declare "shadowname" "uniform string"$' "$f" || fail "$f lacks the global Declare"
        [ "$(grep -c FrameBegin "$f")" = "1" ] || fail "$f has more than one frame"
        grep -q "frame$n.tif" "$f" || fail "$f is not frame $n"
    done
    # The Declare inside frame 1 is global: later frames must still declare it.
    grep -q 'Declare "framelocal"' out/frames.0002.rib || fail "frame 2 lacks frame 1's Declare"
    "$RIBCONV" out/frames.0002.rib > /dev/null 2> err.txt || fail "frame 2 does not read alone: $(cat err.txt)"
    "$RIBCONV" --binary --gzip --split-frames bin "$CORPUS/frames.rib" || fail "binary split"
    "$RIBCONV" bin/frames.0003.rib.gz | grep -q 'Cone 1 0.5 360' || fail "binary frame 3 unreadable"
    "$RIBCONV" bin/frames.0003.rib.gz | grep -q '^Format 64 48 1$' || fail "binary frame 3 lacks the prologue"
    printf 'Sphere 1 -1 1 360\n' > noframes.rib
    expect_rc 2 "$RIBCONV" --split-frames none noframes.rib 2> /dev/null
    ;;
conv_inline_archives)
    "$RIBCONV" "$CORPUS/archives/main.rib" | grep -q 'ReadArchive "part.rib"' || fail "ReadArchive lost without the flag"
    "$RIBCONV" --inline-archives "$CORPUS/archives/main.rib" > out.rib || fail "inline"
    grep -q '^ *ReadArchive' out.rib && fail "ReadArchive kept"
    grep -q '^  Disk 0 1 360$' out.rib || fail "archive content missing: $(cat out.rib)"
    grep -q '^  # the archive$' out.rib || fail "archive comment missing"
    ;;
conv_errors)
    printf 'keep me\n' > out.rib
    expect_rc 1 "$RIBCONV" -o out.rib "$CORPUS/syntax_error.rib" 2> err.txt
    [ "$(cat out.rib)" = "keep me" ] || fail "-o replaced by a partial conversion"
    grep -q 'syntax_error.rib:2:11: error: ' err.txt || fail "diagnostic: $(cat err.txt)"
    expect_rc 2 "$RIBCONV" --ascii --binary "$CORPUS/messy.rib" > /dev/null 2>&1
    expect_rc 2 "$RIBCONV" --level 3 "$CORPUS/messy.rib" > /dev/null 2>&1
    expect_rc 2 "$RIBCONV" no-such-file.rib 2> /dev/null
    expect_rc 2 "$RIBCONV" -o no/such/dir/out.rib "$CORPUS/messy.rib" 2> /dev/null
    expect_rc 0 "$RIBCONV" --help > help.txt
    grep -q 'Exit status' help.txt || fail "--help lacks the exit codes"
    # A binary NaN has no ASCII spelling: refused with its byte offset, the output kept.
    printf 'Translate \244\177\300\000\000 0 0\n' > nan.rib
    expect_rc 1 "$RIBCONV" --ascii -o out.rib nan.rib 2> err.txt
    [ "$(cat out.rib)" = "keep me" ] || fail "-o replaced by an ASCII file holding a NaN"
    grep -q 'nan.rib:@10: error: .*\[nan-in-ascii\]' err.txt || fail "NaN diagnostic: $(cat err.txt)"
    expect_rc 0 "$RIBCONV" --binary -o nan.ribb nan.rib   # binary holds it
    od -An -tx1 nan.ribb | tr -d ' \n' | grep -q 'a47fc00000' || fail "binary output lost the NaN"
    ;;
nonfinite)
    # A binary infinity is written 1e39 by both tools (it reads back as that infinity), never
    # `inf`; a binary NaN is refused by both with its byte offset; byte 0377 in a string is
    # a binary string is escaped by both.
    printf 'Translate \244\177\200\000\000 \244\377\200\000\000 0\nSurface \223a\377b\n' > inf.rib
    expect_rc 0 "$RIBFMT" inf.rib > fmt.rib
    expect_rc 0 "$RIBCONV" --ascii inf.rib > conv.rib
    for out in fmt.rib conv.rib; do
        grep -q '^Translate 1e39 -1e39 0$' $out || fail "$out: infinity: $(cat -v $out)"
        grep -qF 'Surface "a\377b"' $out || fail "$out: byte 0377: $(cat -v $out)"
        grep -q 'inf' $out && fail "$out holds inf"
        expect_rc 0 "$RIBCONV" --binary -o back.ribb $out
        od -An -tx1 back.ribb | tr -d ' \n' | grep -q 'a47f800000a4ff800000' || fail "$out: 1e39 did not read back as infinity"
    done
    printf 'Translate \244\177\300\000\000 0 0\n' > nan.rib
    expect_rc 2 "$RIBFMT" nan.rib > /dev/null 2> err-fmt.txt   # an input error (format.md)
    expect_rc 1 "$RIBCONV" --ascii nan.rib > /dev/null 2> err-conv.txt
    grep -q 'nan.rib:@10: error: .*\[nan-in-ascii\]' err-fmt.txt || fail "ribfmt NaN: $(cat err-fmt.txt)"
    grep -q 'nan.rib:@10: error: .*\[nan-in-ascii\]' err-conv.txt || fail "ribconv NaN: $(cat err-conv.txt)"
    ;;
*)
    fail "unknown case"
    ;;
esac
exit 0
