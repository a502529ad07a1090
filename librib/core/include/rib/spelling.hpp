// SPDX-License-Identifier: Apache-2.0
// How librib spells values as text: RIB numbers and strings for every writer and the
// document printer, and display text for diagnostics and tool output.
//
// One decision per value, the same everywhere:
//  - floats: the shortest spelling that reads back as the same float (std::to_chars'
//    digits); `-0.0` for negative zero (`-0` would read as the integer 0); an infinity is
//    `1e39` / `-1e39`, the shortest RIB number beyond the float range, which every reader
//    turns back into that infinity (librib warns `number-out-of-range`). NaN has no RIB
//    spelling: RIB has no NaN literal, and a writer that meets one reports `nan-in-ascii`
//    (see hasRibSpelling).
//  - doubles: the shortest spelling that reads back as the same double; zero and the
//    infinities as for floats.
//  - strings: `"..."` with `"` and `\` escaped, the named escapes (\n \r \t \b \f) and every
//    other control byte, DEL and byte 0377 as three-digit octal (§1.5, writer side), so the
//    output is printable and no byte of it can be taken for a binary RIB token.
//  - display text: what diagnostics and tools echo from input is made safe for a terminal
//    and for JSON (appendDisplayText).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rib {

/// Appends input text for a human or a JSON reader: printable ASCII, tab and well-formed
/// UTF-8 are copied; every other byte (C0 controls but tab, DEL, bytes that do not form
/// well-formed UTF-8) becomes `\xNN`, and the code points that a terminal or an editor acts
/// on (C1 controls U+0080-U+009F, the bidirectional overrides U+202A-U+202E and
/// U+2066-U+2069) become `\u{NNNN}`. The result is valid UTF-8 with no escape sequence a
/// terminal would interpret. `\` itself is kept: the text is for reading, not for parsing.
/// Work and output are linear in `text` (at most 8 bytes out per byte in).
void appendDisplayText(std::string& out, std::string_view text);
std::string displayText(std::string_view text);

/// How many bytes of well-formed UTF-8 start at `p` (1-4), or 0 if none does there.
std::size_t utf8SequenceLength(std::string_view text, std::size_t p);

}  // namespace rib
