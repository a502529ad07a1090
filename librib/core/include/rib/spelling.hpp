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
//    other control byte, DEL and byte 0377 as three-digit octal (§1.5, writer side): 0377
//    ends RunProgram output wherever it stands. Other bytes from 0200 up (UTF-8) are kept.
//  - display text: what diagnostics and tools echo from input is made safe for a terminal
//    and for JSON (appendDisplayText).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rib {

/// Room every put*() below needs at `p` (they store in 8-byte pieces).
inline constexpr std::size_t kNumberRoom = 40;

/// Whether `f` can be written as ASCII RIB (false for NaN only).
inline bool hasRibSpelling(float f) { return !std::isnan(f); }
inline bool hasRibSpelling(double d) { return !std::isnan(d); }

/// A float where the grammar takes a number (an integer spelling reads back as the same
/// float, so `1` not `1.0`). Spells at most 15 characters; returns the end. NaN is written
/// `nan`, which no reader accepts: check hasRibSpelling first.
char* putFloat(char* p, float f);
/// A float as a real token, one that lexes back as a real (`3.0`, `-0.0`, `1e39`), for
/// printers that keep each token's kind (the document printer).
char* putReal(char* p, float f);
/// The shortest spelling that reads back as the same double (`-0.0`, `±1e39` as above).
char* putDouble(char* p, double d);
/// A RIB integer (32-bit); writes at most 11 bytes.
inline char* putInt(char* p, std::int32_t v) { return std::to_chars(p, p + 11, v).ptr; }

std::string floatText(float f);
std::string realText(float f);
std::string doubleText(double d);
std::string intText(std::int32_t v);

namespace detail {
/// Exactly what std::to_chars(p, p + 32, f) writes (`inf`, `-0`), only faster; the digits
/// of putFloat. For tests and benchmarks that compare the two.
char* shortestFloatChars(char* p, float f);
/// The escape a RIB string needs for byte `c`: nullptr if none, a two-byte named escape
/// (`\n`), or "" for a three-digit octal escape (see appendQuoted).
inline const char* stringEscape(unsigned char c) {
    switch (c) {
        case '"': return "\\\"";
        case '\\': return "\\\\";
        case '\n': return "\\n";
        case '\r': return "\\r";
        case '\t': return "\\t";
        case '\b': return "\\b";
        case '\f': return "\\f";
        default: return c >= 0x20 && c != 0x7F && c != 0xFF ? nullptr : "";
    }
}
}  // namespace detail

/// Appends `s` as a RIB string literal (quotes included) to any buffer with push_back(char)
/// and append(const char*, std::size_t).
template <class Out>
void appendQuoted(Out& out, std::string_view s) {
    out.push_back('"');
    std::size_t run = 0;   // start of the current run of bytes that need no escape
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        const char* esc = detail::stringEscape(c);
        if (!esc) continue;
        out.append(s.data() + run, i - run);
        run = i + 1;
        if (*esc) {
            out.append(esc, 2);
        } else {
            const char oct[4] = {'\\', static_cast<char>('0' + (c >> 6)), static_cast<char>('0' + ((c >> 3) & 7)),
                                 static_cast<char>('0' + (c & 7))};
            out.append(oct, 4);
        }
    }
    out.append(s.data() + run, s.size() - run);
    out.push_back('"');
}
std::string quoted(std::string_view s);

/// A name or a value from input as a diagnostic message quotes it: 'text' (the engine makes
/// messages safe for display, so nothing is escaped here).
std::string messageQuoted(std::string_view s);
/// A number in a diagnostic message: the float's shortest spelling when `v` is a float (an
/// RtFloat widened), else the double's; infinities as above (±1e39), never `inf`.
std::string messageNumber(double v);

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
