// SPDX-License-Identifier: Apache-2.0
// RIB numbers and strings, and display text for diagnostics and tool output.
#include "rib/spelling.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstring>

// Dragonbox (shortest digits of a float, ~4x faster than std::to_chars) from libfmt's
// headers alone: no library to link, nothing in librib's interface.
#define FMT_HEADER_ONLY
#include <fmt/format.h>

namespace rib {

// ---------------------------------------------------------------------------------------
// Numbers

namespace {

/// The 8 decimal digits of `n` (< 10^8, leading zeros included) as ASCII in one register,
/// the most significant digit in the lowest byte (so storing it little-endian prints it).
/// SWAR: split into two 4-digit lanes, then each lane into 2-digit lanes (/100), then into
/// digits (/10), each division one multiply-shift for all lanes at once (x * 10486 >> 20 is
/// x / 100 for x < 10^4, x * 103 >> 10 is x / 10 for x < 100, and no lane's product reaches
/// the next lane). `x + (2^k - m) * q` puts the quotient above the remainder in one step,
/// so the digits come out most significant in the highest byte; a byte swap turns them.
inline std::uint64_t asciiDigits8(std::uint32_t n) {
    static_assert(std::endian::native == std::endian::little);
    const std::uint64_t n64 = n;
    const std::uint64_t x = n64 + ((std::uint64_t{1} << 32) - 10000) * (n64 / 10000);
    const std::uint64_t h = ((x * 10486) >> 20) & 0x0000007F0000007Full;
    const std::uint64_t y = x + ((std::uint64_t{1} << 16) - 100) * h;
    const std::uint64_t t = ((y * 103) >> 10) & 0x000F000F000F000Full;
    const std::uint64_t z = y + (256 - 10) * t;
    return __builtin_bswap64(z) | 0x3030303030303030ull;
}

inline void store8(char* p, std::uint64_t v) { std::memcpy(p, &v, 8); }

/// Decimal digits of `v` (> 0). All v with the same bit width have k or k + 1 digits; the
/// entry for that width is k * 2^32 plus, when a power of ten 10^k lies in the width's
/// range, 2^32 - 10^k, so adding v carries into the top half exactly when v >= 10^k.
inline int digitCount(std::uint32_t v) {
    static constexpr auto kTable = [] {
        std::array<std::uint64_t, 32> t{};
        for (unsigned i = 0; i < 32; ++i) {
            const std::uint64_t lo = std::uint64_t{1} << i, hi = (std::uint64_t{2} << i) - 1;
            std::uint64_t k = 1, p = 10;
            for (; p <= lo; p *= 10) ++k;   // lo has k digits, p = 10^k
            t[i] = (k << 32) + (p <= hi ? (std::uint64_t{1} << 32) - p : 0);
        }
        return t;
    }();
    return static_cast<int>((v + kTable[31 ^ __builtin_clz(v)]) >> 32);   // v > 0: no zero check
}

/// std::to_chars' spelling of the NaNs and infinities (`bits` has the sign).
char* nonFiniteChars(char* p, std::uint32_t bits) {
    if (bits >> 31) *p++ = '-';
    std::memcpy(p, (bits & 0x7fffffffu) > 0x7f800000u ? "nan" : "inf", 3);
    return p + 3;
}

/// `1e39` / `-1e39`: the shortest RIB number beyond the float range, which reads back as
/// that infinity (the reader warns number-out-of-range), for floats and doubles alike.
char* infinityChars(char* p, bool negative) {
    *p = '-';
    p += negative;
    std::memcpy(p, "1e39", 4);
    return p + 4;
}

/// std::to_chars(p, e, f) without a format for the finite non-zero float of magnitude bits
/// `mag`, the sign already written: the shortest digits that read back as `f`, printed as
/// fixed or scientific (`1e-05`, `1.5e+20`), whichever is shorter, fixed on a tie. Stores
/// are of 8 bytes (the caller gives 32 bytes of room), so they need no calls.
[[gnu::always_inline]] inline char* finiteChars(char* p, std::uint32_t mag) {
    const auto dec = fmt::detail::dragonbox::to_decimal(std::bit_cast<float>(mag));
    const auto sig = static_cast<std::uint32_t>(dec.significand);
    const int e = dec.exponent;
    const int d = digitCount(sig);   // at most 9 for a float
    const int whole = d + e;         // digits before the point in fixed form
    // Fixed is len d + 1 against scientific's d + 5 when the point falls inside the digits;
    // fixed with integers (e >= 0) wins while e <= 4 + (d > 1), with 0.000ddd while the
    // zeros after the point number at most 2 + (d > 1).
    if (e >= 0 && e <= 4 + (d > 1)) {
        // The value is an integer below 10^14 and std::to_chars prints it exactly
        // (2147483648, not the shortest 2147483600).
        const auto v = static_cast<std::uint64_t>(std::bit_cast<float>(mag));
        if (v < 100000000) {
            const int n = digitCount(static_cast<std::uint32_t>(v));
            store8(p, asciiDigits8(static_cast<std::uint32_t>(v)) >> (8 * (8 - n)));
            return p + n;
        }
        const auto hi = static_cast<std::uint32_t>(v / 100000000);
        const int n = digitCount(hi);   // hi < 10^6
        store8(p, asciiDigits8(hi) >> (8 * (8 - n)));
        store8(p + n, asciiDigits8(static_cast<std::uint32_t>(v % 100000000)));
        return p + n + 8;
    }
    // The digits: a leading one written at p[0] when there are 9, then up to 8 in `reg`
    // (the lowest byte first). The paths below store the lead digit unconditionally and
    // overwrite it when there is none (fewer branches, measured faster).
    const int lead = d == 9;
    const std::uint32_t leadDigit = lead ? sig / 100000000 : 0;
    const int n = d - lead;
    const std::uint64_t reg = asciiDigits8(sig - leadDigit * 100000000) >> (8 * (8 - n));
    if (e < 0) {
        if (whole > 0) {   // the point inside the digits
            p[0] = static_cast<char>('0' + leadDigit);
            char* q = p + lead;
            const int w = whole - lead;   // 0 <= w < n: at least one digit follows the point
            store8(q, reg);
            q[w] = '.';
            store8(q + w + 1, reg >> (8 * w));
            return q + n + 1;
        }
        if (-whole <= 2 + (d > 1)) {   // 0.000ddd
            p[0] = '0';
            p[1] = '.';
            store8(p + 2, 0x3030303030303030ull);
            char* q = p + 2 - whole;
            q[0] = static_cast<char>('0' + leadDigit);
            q += lead;
            store8(q, reg);
            return q + n;
        }
    }
    // Scientific.
    if (lead) {
        p[0] = static_cast<char>('0' + leadDigit);
        p[1] = '.';
        store8(p + 2, reg);
        p += 10;
    } else {
        p[0] = static_cast<char>(reg);
        if (d > 1) {
            p[1] = '.';
            store8(p + 2, reg >> 8);
            p += d + 1;
        } else {
            p += 1;
        }
    }
    const int x = whole - 1;   // |x| <= 45
    const int ax = x < 0 ? -x : x;
    p[0] = 'e';
    p[1] = x < 0 ? '-' : '+';
    p[2] = static_cast<char>('0' + ax / 10);
    p[3] = static_cast<char>('0' + ax % 10);
    return p + 4;
}

}  // namespace

namespace detail {

// flatten: Dragonbox's to_decimal inlines into the printers (no call, no spills around it).
[[gnu::flatten]] char* shortestFloatChars(char* p, float f) {
    // tests/write checks it against std::to_chars.
    const auto bits = std::bit_cast<std::uint32_t>(f);
    const std::uint32_t mag = bits & 0x7fffffffu;
    if (mag >= 0x7f800000u) [[unlikely]]
        return nonFiniteChars(p, bits);
    *p = '-';
    p += bits >> 31;
    if (mag == 0) {
        *p = '0';
        return p + 1;
    }
    return finiteChars(p, mag);
}

}  // namespace detail

[[gnu::flatten]] char* putFloat(char* p, float f) {
    const auto bits = std::bit_cast<std::uint32_t>(f);
    const std::uint32_t mag = bits & 0x7fffffffu;
    if (mag - 1 >= 0x7f7fffffu) {   // zero, infinity or NaN
        if (mag == 0) {   // "-0" would read as the integer 0
            if (bits >> 31) {
                std::memcpy(p, "-0.0", 4);
                return p + 4;
            }
            *p = '0';
            return p + 1;
        }
        if (mag == 0x7f800000u) return infinityChars(p, bits >> 31);
        return nonFiniteChars(p, bits);
    }
    *p = '-';
    p += bits >> 31;
    return finiteChars(p, mag);
}

char* putDouble(char* p, double d) {
    if (d == 0 && std::signbit(d)) {
        std::memcpy(p, "-0.0", 4);
        return p + 4;
    }
    if (std::isinf(d)) return infinityChars(p, d < 0);
    return std::to_chars(p, p + 32, d).ptr;
}

char* putReal(char* p, float f) {
    char* e = putFloat(p, f);
    for (const char* q = p; q < e; ++q)
        if (*q == '.' || *q == 'e' || *q == 'n') return e;   // `nan` cannot read as an integer either
    std::memcpy(e, ".0", 2);
    return e + 2;
}

namespace {
template <class Put, class T>
std::string spell(Put put, T v) {
    char buf[kNumberRoom];
    return std::string(buf, put(buf, v));
}
}  // namespace

std::string floatText(float f) { return spell(putFloat, f); }
std::string realText(float f) { return spell(putReal, f); }
std::string doubleText(double d) { return spell(putDouble, d); }
std::string intText(std::int32_t v) { return spell(putInt, v); }

std::string messageNumber(double v) {
    const float f = static_cast<float>(v);
    return static_cast<double>(f) == v || std::isnan(v) ? floatText(f) : doubleText(v);
}

// ---------------------------------------------------------------------------------------
// Strings

std::string messageQuoted(std::string_view s) {
    std::string r;   // built by append: GCC 12 warns falsely on "'" + std::string at -O3
    r.reserve(s.size() + 2);
    r += '\'';
    r += s;
    r += '\'';
    return r;
}

std::string quoted(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    appendQuoted(out, s);
    return out;
}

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
