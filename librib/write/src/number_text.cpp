// SPDX-License-Identifier: Apache-2.0
// Decimal comparison and source-number scanning for the writers' lossless choices (the
// spellings themselves are rib/spelling.hpp's).
#include "number_text.hpp"

#include "rib/spelling.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <string>
#include <cmath>
#include <cstring>
#include <limits>

// Dragonbox (the shortest digits of a float) from libfmt's headers alone, for
// decimalNeedsDouble: no library to link, nothing in librib's interface.
#define FMT_HEADER_ONLY
#include <fmt/format.h>

namespace rib::detail {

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
        char* fe = putFloat(fb, f);
        if (std::string_view(fb, static_cast<std::size_t>(fe - fb)) == item.lex) return false;
        if (!parseDouble(item.lex, v)) return false;
        if (static_cast<double>(f) == v) return false;
        break;
    }
    }
    if (static_cast<float>(v) != f) return false;   // the reader's float must not change
    char fb[40], db[40];
    char* fe = putFloat(fb, f);
    char* de = putDouble(db, v);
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
    char* end = putFloat(buf, f);
    std::string_view fs(buf, static_cast<std::size_t>(end - buf));
    if (!equalDecimal(dec, decompose(fs))) {
        if (dec.tooLong) return false;
        end = putDouble(buf, v);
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
