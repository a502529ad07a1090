// SPDX-License-Identifier: Apache-2.0
// Shortest number spellings, decimal comparison and source-number scanning.
#include "number_text.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <string>
#include <cmath>
#include <cstring>
#include <limits>

// Dragonbox (shortest digits of a float, ~4x faster than std::to_chars) from libfmt's
// headers alone: no library to link, nothing in librib's interface.
#define FMT_HEADER_ONLY
#include <fmt/format.h>

namespace rib::detail {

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

[[gnu::flatten]] char* putFloatChars(char* p, float f) {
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
        if (mag == 0x7f800000u) {
            const char* s = bits >> 31 ? "-1e39" : "1e39";
            std::size_t n = std::strlen(s);
            std::memcpy(p, s, n);
            return p + n;
        }
        return nonFiniteChars(p, bits);
    }
    *p = '-';
    p += bits >> 31;
    return finiteChars(p, mag);
}

char* putDoubleChars(char* p, double d) {
    if (d == 0 && std::signbit(d)) {
        std::memcpy(p, "-0.0", 4);
        return p + 4;
    }
    if (std::isinf(d)) {
        const char* s = d < 0 ? "-1e309" : "1e309";
        std::size_t n = std::strlen(s);
        std::memcpy(p, s, n);
        return p + n;
    }
    return std::to_chars(p, p + 32, d).ptr;
}

namespace {

/// A decimal number as significant digits and the exponent of the first digit.
struct Decimal {
    bool neg = false;
    bool valid = false;
    bool tooLong = false;       // more significant digits than kept
    int count = 0;              // significant digits kept
    int exp = 0;                // value = 0.d1d2d3... * 10^exp
    char digits[40] = {};
};

bool isDigit(char c) { return c >= '0' && c <= '9'; }

constexpr std::uint64_t kPow10u64[] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                       10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                       100000000000ull, 1000000000000ull, 10000000000000ull,
                                       100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                       100000000000000000ull, 1000000000000000000ull,
                                       10000000000000000000ull};

Decimal decompose(std::string_view s) {
    Decimal d;
    std::size_t i = 0, n = s.size();
    if (i < n && (s[i] == '+' || s[i] == '-')) d.neg = s[i++] == '-';
    int intDigits = 0;          // digits seen before the point, after leading zeros
    bool seenNonZero = false;
    int leadingFracZeros = 0;
    bool any = false;
    int total = 0;              // significant digits including trailing zeros
    int lastNonZero = 0;        // `total` up to the last non-zero digit
    char buf[40];
    auto take = [&](char c) {
        if (total < 40) buf[total] = c;
        ++total;
        if (c != '0') lastNonZero = total;
    };
    for (; i < n && isDigit(s[i]); ++i) {
        any = true;
        if (s[i] == '0' && !seenNonZero) continue;
        seenNonZero = true;
        ++intDigits;
        take(s[i]);
    }
    if (i < n && s[i] == '.') {
        ++i;
        for (; i < n && isDigit(s[i]); ++i) {
            any = true;
            if (s[i] == '0' && !seenNonZero) {
                ++leadingFracZeros;
                continue;
            }
            seenNonZero = true;
            take(s[i]);
        }
    }
    if (!any) return d;
    long long e = 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool eneg = false;
        if (i < n && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
        if (i >= n || !isDigit(s[i])) return d;
        for (; i < n && isDigit(s[i]); ++i) {
            e = e * 10 + (s[i] - '0');
            if (e > 100000) e = 100000;
        }
        if (eneg) e = -e;
    }
    if (i != n) return d;
    d.valid = true;
    // Trailing zeros are not significant.
    int kept = lastNonZero > 40 ? 40 : lastNonZero;
    d.tooLong = lastNonZero > 40;
    d.count = kept;
    std::memcpy(d.digits, buf, static_cast<std::size_t>(kept));
    if (kept == 0) {
        d.exp = 0;
        return d;
    }
    d.exp = static_cast<int>(e) + (intDigits > 0 ? intDigits : -leadingFracZeros);
    return d;
}

bool equalDecimal(const Decimal& a, const Decimal& b) {
    if (!a.valid || !b.valid || a.tooLong || b.tooLong) return false;
    if (a.count == 0 || b.count == 0) return a.count == b.count && a.neg == b.neg;
    return a.neg == b.neg && a.count == b.count && a.exp == b.exp &&
           std::memcmp(a.digits, b.digits, static_cast<std::size_t>(a.count)) == 0;
}

bool parseDouble(std::string_view lex, double& out) {
    const char* b = lex.data();
    const char* e = b + lex.size();
    if (b != e && *b == '+') ++b;
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e;
}

std::uint32_t readBE(const unsigned char* p, int n) {
    std::uint32_t v = 0;
    for (int k = 0; k < n; ++k) v = (v << 8) | p[k];
    return v;
}

/// A plain decimal (no exponent) with at most 6 significant digits, e.g. `-0.5`, `123.25`.
bool fewDigits(std::string_view s) {
    std::size_t i = 0, n = s.size();
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    int digits = 0, zeros = 0;
    bool significant = false;
    for (; i < n; ++i) {
        char c = s[i];
        if (c == '.') continue;
        if (c < '0' || c > '9') return false;
        if (c != '0') significant = true;
        if (!significant && ++zeros > 30) return false;   // near the subnormal range
        if (significant && ++digits > 6) return false;
    }
    return true;
}

constexpr int kPow10Min = -90;
const std::array<double, 140> kPow10 = [] {
    std::array<double, 140> a{};
    for (int n = 0; n < 140; ++n) a[static_cast<std::size_t>(n)] = std::stod("1e" + std::to_string(n + kPow10Min));
    return a;
}();

/// Whether the lexeme L = D * 10^step is certainly the float's shortest spelling, without
/// printing the float (std::to_chars would otherwise dominate a conversion). L rounds to `f`
/// (the reader made `f` from it), so it lies in f's rounding interval. L is the shortest
/// spelling when (a) no decimal with fewer digits (a multiple of 10 in units of 10^step) lies
/// in that interval and (b) L is the nearest decimal of its length to `f` (to_chars picks the
/// nearest among the shortest). Both are decided in doubles, whose error here is below 1e-6
/// units; anything within 1e-5 of a boundary returns false (unknown: the caller prints the
/// float). Only for digits after the point (step < 0): there the fewest characters mean the
/// fewest digits in fixed and exponent form alike, while a whole number may be printed in
/// full (`119364096`, not `119364100`). With at most 15 digits L is also the double's
/// shortest form, so no double is needed.
bool isShortest(std::uint64_t digits, int count, int step, float f) {
    if (count > 9 || step < kPow10Min || step >= 0) return false;
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    int e = static_cast<int>((bits >> 23) & 0xFF);
    if (e == 0xFF || (bits & 0x7FFFFFFFu) == 0) return false;
    int ulpExp = (e == 0 ? 1 : e) - 150;   // spacing of floats with this exponent field
    std::uint64_t ulpBits = static_cast<std::uint64_t>(ulpExp + 1023) << 52;
    double above;
    std::memcpy(&above, &ulpBits, sizeof above);
    // Just above a power of two the spacing below is half the spacing above.
    double below = (bits & 0x7FFFFFu) == 0 && e > 1 ? above / 2 : above;
    // Multiplying by 10^-step (exact up to 10^22) rather than dividing by the inexact 10^step.
    if (-step - kPow10Min >= static_cast<int>(kPow10.size())) return false;
    const double units = kPow10[static_cast<std::size_t>(-step - kPow10Min)];
    const double r = std::fabs(static_cast<double>(f)) * units;   // f in units of 10^step
    constexpr double kMargin = 1e-5;
    // digits < 10^9: converted as signed (one instruction; unsigned 64-bit takes a branch).
    const auto asDouble = [](std::uint64_t v) { return static_cast<double>(static_cast<std::int64_t>(v)); };
    if (!(std::fabs(r - asDouble(digits)) < 0.5 - kMargin)) return false;   // (b)
    // (a): L = digits lies in [lo, hi] and is no multiple of 10 (no trailing zeros), so the
    // multiples of 10 next to it on either side must both lie outside.
    const double lo = r - below * 0.5 * units, hi = r + above * 0.5 * units;
    const double m0 = asDouble(digits - digits % 10);
    return m0 < lo - kMargin && m0 + 10 > hi + kMargin;
}

/// One pass over a lexeme at `p` (advanced past the plain-decimal part): 1 when it certainly
/// needs no double (zero, or at most 6 significant digits within the float range), 2 when
/// it is the decimal `digits` * 10^`step` of `count` significant digits, 0 when the full
/// check must decide (more than 18 digits, or not a plain decimal).
int classifyLexeme(const char*& p, const char* end, std::uint64_t& digits, int& count, int& step) {
    auto isDigitAt = [&](const char* q) { return q < end && static_cast<unsigned>(*q - '0') < 10; };
    if (p < end && (*p == '+' || *p == '-')) ++p;
    const char* start = p;
    while (p < end && *p == '0') ++p;   // leading zeros
    digits = 0;
    const char* ib = p;
    for (; isDigitAt(p); ++p) digits = digits * 10 + static_cast<unsigned>(*p - '0');
    const int intDigits = static_cast<int>(p - ib);
    int fracZeros = 0, fracDigits = 0;
    if (p < end && *p == '.') {
        ++p;
        const char* fb = p;
        if (intDigits == 0)
            while (p < end && *p == '0') ++p;
        fracZeros = static_cast<int>(p - fb);
        const char* db = p;
        for (; isDigitAt(p); ++p) digits = digits * 10 + static_cast<unsigned>(*p - '0');
        fracDigits = static_cast<int>(p - db);
        if (p == start + 1) return 0;   // a lone "."
    } else if (p == start) {
        return 0;
    }
    int n = intDigits + fracDigits;
    if (n > 18) return 0;   // the digits may have overflowed: the full check decides
    int exp10 = 0;
    if (p < end && (*p == 'e' || *p == 'E')) {
        ++p;
        bool neg = false;
        if (p < end && (*p == '+' || *p == '-')) neg = *p++ == '-';
        if (!isDigitAt(p)) return 0;
        for (; isDigitAt(p); ++p)
            if (exp10 < 100000) exp10 = exp10 * 10 + (*p - '0');
        if (neg) exp10 = -exp10;
    }
    if (n == 0) return 1;   // zero
    while (digits % 10 == 0) {   // trailing zeros are not significant
        digits /= 10;
        --n;
    }
    // value = 0.d1...dn * 10^x
    const int x = exp10 + (intDigits > 0 ? intDigits : -fracZeros);
    if (n <= 6 && x >= -36 && x <= 38) return 1;
    count = n;
    step = x - n;
    return 2;
}

/// classifyLexeme over a whole lexeme: true when it certainly needs no double.
bool quickNoDouble(std::string_view lex, float f) {
    const char* p = lex.data();
    const char* end = p + lex.size();
    std::uint64_t digits = 0;
    int count = 0, step = 0;
    int q = classifyLexeme(p, end, digits, count, step);
    if (p != end) return false;
    return q == 1 || (q == 2 && isShortest(digits, count, step, f));
}

}  // namespace

int decimalNeedsDouble(std::uint64_t significand, unsigned fractionDigits, float f, double& d) {
    std::uint64_t digits = significand;
    // At most 6 digits (FLT_DIG) survive a float; a plain decimal of at most 16 characters
    // lies far inside the float range.
    if (digits < 1000000) return 0;
    int step = -static_cast<int>(fractionDigits);
    while (digits % 10 == 0) {   // trailing zeros are not significant
        digits /= 10;
        ++step;
    }
    if (digits < 1000000) return 0;
    // isShortest takes at most 9 significant digits (it needs only to know whether there are more).
    if (isShortest(digits, digits < kPow10u64[9] ? 9 : 10, step, f)) return 0;
    // The exact decision, as needsDouble makes it from the text. With at most 15 digits the
    // decimal is its double's shortest spelling (DBL_DIG), so a double is needed exactly
    // when the float's shortest digits differ from the written ones.
    if (digits >= kPow10u64[15] || step < -22 || step > 22) return -1;
    const double p10 = kPow10[static_cast<std::size_t>((step < 0 ? -step : step) - kPow10Min)];
    const auto exact = static_cast<double>(static_cast<std::int64_t>(digits));   // < 10^15
    const double v = step < 0 ? exact / p10 : exact * p10;
    // The reader's float must not change, and a float that is the value exactly needs nothing.
    if (static_cast<float>(v) != std::fabs(f) || static_cast<double>(std::fabs(f)) == v) return 0;
    const auto shortest = fmt::detail::dragonbox::to_decimal(std::fabs(f));
    std::uint64_t fd = shortest.significand;
    int fe = shortest.exponent;
    while (fd != 0 && fd % 10 == 0) {
        fd /= 10;
        ++fe;
    }
    if (fd == digits && fe == step) return 0;
    d = std::signbit(f) ? -v : v;
    return 1;
}

NumberItem lexemeItem(std::string_view lex) {
    NumberItem it;
    it.kind = NumberItem::Lexeme;
    it.lex = lex;
    const char* p = lex.data();
    std::uint64_t digits = 0;
    int count = 0, step = 0;
    const int quick = classifyLexeme(p, lex.data() + lex.size(), digits, count, step);
    if (p == lex.data() + lex.size()) {
        it.quick = static_cast<std::uint8_t>(quick);
        it.count = static_cast<std::int16_t>(count);
        it.step = step;
        it.digits = digits;
    }
    return it;
}

bool sameDecimal(std::string_view a, std::string_view b) {
    return equalDecimal(decompose(a), decompose(b));
}

bool needsDouble(const NumberItem& item, float f, double& d) {
    // A double is needed when the value it carries, written in its shortest decimal form,
    // differs from the float's shortest form. Comparing shortest forms (not the lexeme) makes
    // the choice stable: the ASCII spelling written for a double chooses the same double again.
    double v = 0;
    switch (item.kind) {
    case NumberItem::Float:
    case NumberItem::Exact:
        return false;
    case NumberItem::Double:
        v = item.d;
        if (static_cast<double>(f) == v) return false;
        break;
    case NumberItem::Lexeme: {
        // Fast paths first (this runs for every number of a conversion): at most 6
        // significant digits and no exponent always survive a float (FLT_DIG); a lexeme that
        // is the float's own shortest spelling needs nothing more.
        if (item.quick == 1) return false;
        if (item.quick == 2 ? isShortest(item.digits, item.count, item.step, f) : quickNoDouble(item.lex, f))
            return false;
        if (fewDigits(item.lex)) return false;
        Decimal lex = decompose(item.lex);
        if (!lex.valid || lex.count == 0) return false;
        if (!lex.tooLong && lex.count <= 6 && lex.exp >= -36 && lex.exp <= 38) return false;
        char fb[40];
        char* fe = putFloatChars(fb, f);
        if (std::string_view(fb, static_cast<std::size_t>(fe - fb)) == item.lex) return false;
        if (!parseDouble(item.lex, v)) return false;
        if (static_cast<double>(f) == v) return false;
        break;
    }
    }
    if (static_cast<float>(v) != f) return false;   // the reader's float must not change
    char fb[40], db[40];
    char* fe = putFloatChars(fb, f);
    char* de = putDoubleChars(db, v);
    if (equalDecimal(decompose(std::string_view(fb, static_cast<std::size_t>(fe - fb))),
                     decompose(std::string_view(db, static_cast<std::size_t>(de - db)))))
        return false;
    d = v;
    return true;
}

bool scanNumbers(std::string_view text, std::vector<NumberItem>& out, std::size_t expected) {
    if (out.size() < expected) out.resize(expected);
    std::size_t count = 0;
    // Stores one item; false when there are more numbers than expected.
    auto add = [&](NumberItem::Kind kind, double d, std::string_view lex) {
        if (count >= expected) return false;
        NumberItem& it = out[count++];
        it.quick = 0;
        it.kind = kind;
        it.d = d;
        it.lex = lex;
        return true;
    };
    const auto* p = reinterpret_cast<const unsigned char*>(text.data());
    const auto* end = p + text.size();
    while (p < end) {
        unsigned c = *p;
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '[' || c == ']') {
            ++p;
        } else if (c == '#') {
            while (p < end && *p != '\n' && *p != '\r') ++p;
        } else if ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.') {
            const auto* b = p;
            // Decomposed in the same pass (needsDouble then rarely reads the text again).
            const char* q = reinterpret_cast<const char*>(p);
            std::uint64_t digits = 0;
            int n = 0, step = 0;
            int quick = classifyLexeme(q, reinterpret_cast<const char*>(end), digits, n, step);
            p = reinterpret_cast<const unsigned char*>(q);
            const auto* plain = p;
            while (p < end && ((*p >= '0' && *p <= '9') || *p == '+' || *p == '-' || *p == '.' ||
                               *p == 'e' || *p == 'E'))
                ++p;
            if (p != plain) quick = 0;   // more number characters: not a plain decimal
            if (!add(NumberItem::Lexeme, 0,
                     std::string_view(reinterpret_cast<const char*>(b), static_cast<std::size_t>(p - b))))
                return false;
            NumberItem& it = out[count - 1];
            it.quick = static_cast<std::uint8_t>(quick);
            it.count = static_cast<std::int16_t>(n);
            it.step = step;
            it.digits = digits;
        } else if (c >= 0200 && c <= 0217) {
            int w = static_cast<int>(c & 3) + 1;
            int d = static_cast<int>((c - 0200) >> 2);
            if (end - p < 1 + w) return false;
            std::uint32_t raw = readBE(p + 1, w);
            std::int64_t v = raw;
            if (raw & (1u << (8 * w - 1))) v -= std::int64_t{1} << (8 * w);
            bool ok = d == 0 ? add(NumberItem::Exact, 0, {})
                             : add(NumberItem::Double,
                                   static_cast<double>(v) / static_cast<double>(std::int64_t{1} << (8 * d)), {});
            if (!ok) return false;
            p += 1 + w;
        } else if (c == 0244) {
            if (end - p < 5) return false;
            if (!add(NumberItem::Float, 0, {})) return false;
            p += 5;
        } else if (c == 0245) {
            if (end - p < 9) return false;
            std::uint64_t bits = (std::uint64_t{readBE(p + 1, 4)} << 32) | readBE(p + 5, 4);
            double v;
            std::memcpy(&v, &bits, sizeof v);
            if (!add(NumberItem::Double, v, {})) return false;
            p += 9;
        } else if (c >= 0310 && c <= 0313) {
            int l = static_cast<int>(c - 0310) + 1;
            if (end - p < 1 + l) return false;
            std::uint32_t n = readBE(p + 1, l);
            p += 1 + l;
            if (static_cast<std::uint64_t>(end - p) < std::uint64_t{n} * 4) return false;
            for (std::uint32_t k = 0; k < n; ++k)
                if (!add(NumberItem::Float, 0, {})) return false;
            p += std::size_t{n} * 4;
        } else {
            return false;
        }
    }
    return count == expected;
}

bool normaliseReal(std::string_view lex, std::string& out) {
    Decimal dec = decompose(lex);
    if (!dec.valid) return false;
    double v = 0;
    if (!parseDouble(lex, v)) return false;
    float f = static_cast<float>(v);
    if (std::isinf(f) || std::isnan(f)) return false;
    char buf[40];
    char* end = putFloatChars(buf, f);
    std::string_view fs(buf, static_cast<std::size_t>(end - buf));
    if (!equalDecimal(dec, decompose(fs))) {
        if (dec.tooLong) return false;
        end = putDoubleChars(buf, v);
        fs = std::string_view(buf, static_cast<std::size_t>(end - buf));
        if (!equalDecimal(dec, decompose(fs))) return false;  // more digits than a double holds
    }
    out.assign(fs);
    if (fs.find_first_of(".eE") == std::string_view::npos) out += ".0";
    return true;
}

bool normaliseInteger(std::string_view lex, std::string& out) {
    std::int64_t v = 0;
    std::size_t i = 0;
    bool neg = false;
    if (i < lex.size() && (lex[i] == '+' || lex[i] == '-')) neg = lex[i++] == '-';
    if (i >= lex.size()) return false;
    for (; i < lex.size(); ++i) {
        if (!isDigit(lex[i])) return false;
        v = v * 10 + (lex[i] - '0');
        if (v > (std::int64_t{1} << 31)) return false;
    }
    if (neg) v = -v;
    if (v > std::numeric_limits<std::int32_t>::max() || v < std::numeric_limits<std::int32_t>::min())
        return false;
    out = std::to_string(v);
    return true;
}

}  // namespace rib::detail
