// SPDX-License-Identifier: Apache-2.0
// RIB string quoting and display text for diagnostics and tool output.
#include "rib/spelling.hpp"

namespace rib {

std::size_t utf8SequenceLength(std::string_view text, std::size_t p) {
    // Well-formed sequences as in Unicode's table 3-7: no overlong forms, no surrogates,
    // nothing above U+10FFFF.
    const std::size_t left = text.size() - p;
    const auto at = [&](std::size_t k) { return static_cast<unsigned char>(text[p + k]); };
    const auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
        return k < left && at(k) >= lo && at(k) <= hi;
    };
    const unsigned c = at(0);
    if (c < 0x80) return 1;
    if (c < 0xC2) return 0;
    if (c < 0xE0) return cont(1) ? 2 : 0;
    if (c < 0xF0) {
        const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
        return cont(1, lo, hi) && cont(2) ? 3 : 0;
    }
    if (c < 0xF5) {
        const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
        return cont(1, lo, hi) && cont(2) && cont(3) ? 4 : 0;
    }
    return 0;
}

namespace {

constexpr char kHex[] = "0123456789ABCDEF";

void appendByteEscape(std::string& out, unsigned char c) {
    const char esc[4] = {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    out.append(esc, 4);
}

/// Code points a terminal or an editor acts on instead of showing: the C1 controls (a lone
/// U+009B starts a terminal escape sequence, like ESC [) and the bidirectional overrides
/// and isolates, which make text display in another order than it is read.
bool actsOnDisplay(char32_t cp) {
    return (cp >= 0x80 && cp <= 0x9F) || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

char32_t decode(std::string_view s, std::size_t p, std::size_t n) {
    const auto b = [&](std::size_t k) { return static_cast<char32_t>(static_cast<unsigned char>(s[p + k])); };
    switch (n) {
        case 2: return (b(0) & 0x1F) << 6 | (b(1) & 0x3F);
        case 3: return (b(0) & 0x0F) << 12 | (b(1) & 0x3F) << 6 | (b(2) & 0x3F);
        default: return (b(0) & 0x07) << 18 | (b(1) & 0x3F) << 12 | (b(2) & 0x3F) << 6 | (b(3) & 0x3F);
    }
}

}  // namespace

void appendDisplayText(std::string& out, std::string_view text) {
    std::size_t run = 0;   // start of the bytes copied as they are
    std::size_t i = 0;
    while (i < text.size()) {
        const auto c = static_cast<unsigned char>(text[i]);
        if ((c >= 0x20 && c < 0x7F) || c == '\t') {
            ++i;
            continue;
        }
        const std::size_t n = c < 0x80 ? 0 : utf8SequenceLength(text, i);
        if (n > 1) {
            const char32_t cp = decode(text, i, n);
            if (!actsOnDisplay(cp)) {
                i += n;
                continue;
            }
            out.append(text.data() + run, i - run);
            const char esc[9] = {'\\', 'u', '{', kHex[(cp >> 12) & 15], kHex[(cp >> 8) & 15],
                                 kHex[(cp >> 4) & 15], kHex[cp & 15], '}', 0};
            out.append(esc, 8);
            i += n;
        } else {
            out.append(text.data() + run, i - run);
            appendByteEscape(out, c);
            ++i;
        }
        run = i;
    }
    out.append(text.data() + run, text.size() - run);
}

std::string displayText(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    appendDisplayText(out, text);
    return out;
}

}  // namespace rib
