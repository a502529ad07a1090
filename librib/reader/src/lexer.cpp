// SPDX-License-Identifier: Apache-2.0
// One lexer for ASCII, binary and mixed RIB (facts §1 and §2), scanning a SourceStream window.
//
// Every scanner works on [p, end) of the resident window. When a token runs into the end of
// the window before the end of input, the scanner returns NeedMore; next() then reads more
// (keeping bytes from keepFrom()) and rescans the token from its start. Nothing is committed
// until a token is complete, so a rescan is always safe.
#include "rib/lexer.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rib {

std::string_view toString(TokenKind k) {
    switch (k) {
        case TokenKind::End: return "end of input";
        case TokenKind::Name: return "request name";
        case TokenKind::Integer: return "integer";
        case TokenKind::Real: return "real";
        case TokenKind::String: return "string";
        case TokenKind::ArrayBegin: return "'['";
        case TokenKind::ArrayEnd: return "']'";
        case TokenKind::FloatArray: return "float array";
        case TokenKind::Comment: return "comment";
        case TokenKind::StructureComment: return "structure comment";
        case TokenKind::Invalid: return "invalid token";
    }
    return "?";
}

namespace {

// Character classes of ASCII RIB (§1.1, §1.2).
enum : std::uint8_t {
    kWs = 1,          // space, tab, LF, CR, FF, VT (FF/VT: treated as whitespace consistently)
    kNumStart = 2,    // digit + - .
    kNameStart = 4,   // may begin a request name
    kNameChar = 8,    // may continue a request name
    kDigit = 16,
};

constexpr std::array<std::uint8_t, 256> makeClasses() {
    std::array<std::uint8_t, 256> c{};
    for (int b = 0x21; b < 0x7F; ++b) c[b] = kNameStart | kNameChar;
    for (int b = '0'; b <= '9'; ++b) c[b] = kNumStart | kDigit | kNameChar;
    c['+'] = kNumStart | kNameChar;
    c['-'] = kNumStart | kNameChar;
    c['.'] = kNumStart | kNameChar;
    c['"'] = 0;
    c['#'] = 0;
    c['['] = 0;
    c[']'] = 0;
    c[' '] = kWs;
    c['\t'] = kWs;
    c['\n'] = kWs;
    c['\r'] = kWs;
    c['\f'] = kWs;
    c['\v'] = kWs;
    return c;
}
constexpr std::array<std::uint8_t, 256> kClass = makeClasses();

inline bool isDigit(char c) { return static_cast<unsigned>(static_cast<unsigned char>(c)) - 48u < 10u; }
inline std::uint8_t cls(char c) { return kClass[static_cast<unsigned char>(c)]; }

inline std::uint64_t readBE(const char* p, unsigned n) {
    std::uint64_t v = 0;
    for (unsigned k = 0; k < n; ++k) v = (v << 8) | static_cast<unsigned char>(p[k]);
    return v;
}

/// Binary codes numberRun decodes itself: integers, fixed point and 32-bit floats.
inline bool isBinaryNumber(unsigned char c) { return (c >= 0200 && c <= 0217) || c == 0244; }

/// The value of a binary integer or fixed-point operand: its `width` (1-4) big-endian bytes,
/// in the low bits of `raw`. Signed unless `unsignedInts` (LexOptions::unsignedBinaryIntegers,
/// docs/reader.md), when a 4-byte one may exceed 32 bits.
inline std::int64_t binaryOperand(std::uint32_t raw, unsigned width, bool unsignedInts) {
    const unsigned extend = 32 - 8 * width;
    return unsignedInts ? std::int64_t{raw} : std::int64_t{static_cast<std::int32_t>(raw << extend) >> extend};
}

inline float floatFromBE(const char* p) {
    return std::bit_cast<float>(static_cast<std::uint32_t>(readBE(p, 4)));
}

}  // namespace

Lexer::Lexer(SourceStream& stream, FileId file, LexOptions options)
    : m_stream(stream), m_file(file), m_options(options) {
    syncWindow();
}

const std::string* Lexer::definedString(unsigned slot) const {
    const unsigned page = slot >> 8;
    if (page >= m_stringPages.size() || !m_stringPages[page] || !m_stringPages[page]->defined[slot & 255]) return nullptr;
    return &m_stringPages[page]->text[slot & 255];
}

void Lexer::syncWindow() {
    std::string_view d = m_stream.data();
    m_data = d.data();
    m_size = d.size();
    m_base = m_stream.base();
}

bool Lexer::refill() {
    if (m_eof) return false;
    bool added = m_stream.fill(std::min(m_keepFrom, m_pos));
    syncWindow();
    if (!added) m_eof = true;
    return added;
}

void Lexer::setKeepFrom(std::uint64_t offset) {
    m_keepFrom = offset;
    // Let a mapped input release pages now and then even when no refill is needed.
    if (offset >= m_lastRelease + (std::uint64_t{16} << 20)) {
        m_lastRelease = offset;
        m_stream.fill(std::min(m_keepFrom, m_pos));   // may also read ahead: harmless
        syncWindow();
    }
}

std::string_view Lexer::bytes(std::uint64_t begin, std::uint64_t end) const {
    if (begin < m_base || end > m_base + m_size || end < begin) return {};
    return {m_data + (begin - m_base), static_cast<std::size_t>(end - begin)};
}

std::string_view Lexer::text(const Token& t) const {
    switch (t.kind) {
        case TokenKind::Comment: return bytes(t.begin + 1, t.end);
        case TokenKind::StructureComment: return bytes(t.begin + 2, t.end);
        default: return bytes(t.begin, t.end);
    }
}

std::string_view Lexer::stringValue(const Token& t) const {
    if (t.store == StringStore::Scratch)
        return std::string_view(m_scratch).substr(static_cast<std::size_t>(t.valueBegin), t.valueSize);
    return bytes(t.valueBegin, t.valueBegin + t.valueSize);
}

namespace {

/// The hot loops touch the input a page ahead of where they read. The hardware prefetcher
/// stops at page boundaries, so every new page of a mapping would otherwise start with a
/// TLB miss and cache misses in turn; a software prefetch a page ahead overlaps them with
/// the work on this page (measured: 11-12% off ASCII and binary parses of the 200 MB
/// scene). A prefetch never faults, so an unmapped page costs nothing.
constexpr std::size_t kPrefetchAhead = 4096;

/// Prefetches the byte kPrefetchAhead after p (computed as an integer: it may lie past
/// the input, where a pointer must not point).
[[gnu::always_inline]] inline void prefetchAhead(const char* p) {
    __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(p) + kPrefetchAhead));
}

}  // namespace

void Lexer::floatArray(const Token& t, float* out) const {
    const char* p = m_data + (t.valueBegin - m_base);
    std::uint32_t k = 0;
#if defined(__SSE2__)
    // Four big-endian floats at a time: swap the bytes of each 16-bit half, then the halves.
    for (; k + 4 <= t.valueSize; k += 4) {
        if ((k & 15) == 0) prefetchAhead(p + 4 * std::size_t{k});
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 4 * std::size_t{k}));
        const __m128i halves = _mm_or_si128(_mm_srli_epi16(v, 8), _mm_slli_epi16(v, 8));
        const __m128i swapped = _mm_shufflehi_epi16(_mm_shufflelo_epi16(halves, 0xB1), 0xB1);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), swapped);
    }
#endif
    for (; k < t.valueSize; ++k) {
        std::uint32_t word;
        std::memcpy(&word, p + 4 * std::size_t{k}, 4);
        out[k] = std::bit_cast<float>(__builtin_bswap32(word));
    }
}

void Lexer::appendFloatArray(const Token& t, FloatBuffer& out) const {
    const std::size_t first = out.size();
    out.resize(first + t.valueSize);   // not zero-filled: floatArray writes every element
    floatArray(t, out.data() + first);
}

std::string_view Lexer::nameText(const Token& t) const {
    if (t.binary) return m_requests[t.binaryCode].name;
    return bytes(t.begin, t.end);
}

namespace {
std::string octal(unsigned v) {
    char buf[16] = {'0'};   // the leading 0 of C's octal notation
    auto r = std::to_chars(buf + 1, buf + sizeof buf, v, 8);
    return std::string(buf, r.ptr);
}
}  // namespace

std::string Lexer::errorMessage(const Token& t) const {
    switch (t.error) {
        case DiagCode::UnterminatedString: return "string has no closing '\"'";
        case DiagCode::BadNumber: {
            std::string s(bytes(t.begin, t.end));
            return "malformed number '" + s + "'";
        }
        case DiagCode::InvalidCharacter: {
            char buf[8];
            auto r = std::to_chars(buf, buf + sizeof buf, t.errorDetail, 16);
            return "byte 0x" + std::string(buf, r.ptr) + " cannot start a RIB token";
        }
        case DiagCode::BinaryReservedCode:
            if (t.errorDetail == 0377)
                return "byte 0377 is reserved (it signals the end of RunProgram output) and "
                       "cannot appear in a RIB stream";
            return "reserved binary code " + octal(t.errorDetail);
        case DiagCode::BinaryTruncated:
            return "binary token " + octal(t.binaryCode) + " is cut off by the end of input";
        case DiagCode::BinaryUndefinedRequest:
            return "binary request code " + std::to_string(t.errorDetail) + " was never defined (0314)";
        case DiagCode::BinaryUndefinedString:
            return "binary string token " + std::to_string(t.errorDetail) + " was never defined (0315/0316)";
        case DiagCode::BinaryBadDefinition:
            if (t.binaryCode == 0314) return "request definition (0314) must be followed by a non-empty string";
            return "string definition (" + octal(t.binaryCode) + ") must be followed by a string";
        case DiagCode::RequestTooLarge:
            return "binary length " + std::to_string(t.valueBegin) + " exceeds the limit";
        default: return std::string(diagInfo(t.error).summary);
    }
}

// ---------------------------------------------------------------------------------------
// The main loop.

const Token& Lexer::next() {
    Token& t = m_tok;
    std::uint32_t newlines = 0;
    for (;;) {
        const char* p = m_data + (m_pos - m_base);
        const char* end = m_data + m_size;
        // whitespace ::= { ' ' | '\t' | '\n' | '\r' | '\f' | '\v' }   (CR LF counts as one line break)
        while (p < end && (cls(*p) & kWs)) {
            char c = *p;
            if (c == '\r' && p + 1 == end && !m_eof) break;   // CR LF may straddle the window
            ++p;
            if (c == '\n' || (c == '\r' && (p == end || *p != '\n'))) {
                ++m_line;
                ++newlines;
                m_lineStart = m_base + static_cast<std::uint64_t>(p - m_data);
            }
        }
        m_pos = m_base + static_cast<std::uint64_t>(p - m_data);
        if (p == end || (*p == '\r' && p + 1 == end && !m_eof)) {
            if (refill()) continue;
            if (p != end) continue;   // end of input after a lone CR: rescan with m_eof set
            t = Token{};
            t.kind = TokenKind::End;
            t.begin = t.end = m_pos;
            t.line = m_line;
            t.column = static_cast<std::uint32_t>(m_pos - m_lineStart + 1);
            t.newlinesBefore = newlines;
            return t;
        }
        t.kind = TokenKind::Invalid;
        t.binary = false;
        t.overflow = false;
        t.fixedPoint = false;
        t.knownRequest = false;
        t.store = StringStore::Window;
        t.binaryCode = 0;
        t.begin = m_pos;
        t.line = m_line;
        t.column = static_cast<std::uint32_t>(m_pos - m_lineStart + 1);
        t.newlinesBefore = newlines;
        m_tokLines = 0;
        const unsigned char c = static_cast<unsigned char>(*p);
        Scan s;
        if (c >= 0200) {
            t.line = 0;
            t.column = 0;
            s = scanBinary(p, end, t);
        } else if (cls(static_cast<char>(c)) & kNumStart) {
            s = scanNumber(p, end, t);
        } else if (c == '"') {
            s = scanString(p, end, t);
        } else if (c == '[' || c == ']') {
            t.kind = c == '[' ? TokenKind::ArrayBegin : TokenKind::ArrayEnd;
            t.end = m_pos + 1;
            s = Scan::Done;
        } else if (c == '#') {
            s = scanComment(p, end, t);
        } else if (cls(static_cast<char>(c)) & kNameStart) {
            s = scanName(p, end, t);
        } else {
            t.error = DiagCode::InvalidCharacter;
            t.errorDetail = c;
            t.end = m_pos + 1;
            s = Scan::Done;
        }
        if (s == Scan::NeedMore) {
            refill();   // at end of input, m_eof is set and the rescan reports truncation
            continue;
        }
        m_pos = t.end;
        if (m_tokLines) {
            m_line += m_tokLines;
            m_lineStart = m_tokLineStart;
        }
        if (s == Scan::Skip) continue;   // a binary definition: no token
        return t;
    }
}

// ---------------------------------------------------------------------------------------
// Numbers (§1.4)
//
//   integer  ::= [sign] digit { digit }
//   real     ::= [sign] ( digit {digit} '.' {digit} | '.' digit {digit} | digit {digit} ) [exponent]
//                -- a real has a '.' or an exponent
//   exponent ::= ('e' | 'E') [sign] digit { digit }
//   sign     ::= '+' | '-'
// Decimal only: `0x10` is 0 then the request name `x10`; `0256` is 256. The number ends at the
// first byte that cannot continue it, so `1Sides` is 1 then `Sides`, and `[1 2]`, `1"a"` need
// no spaces. An 'e' not followed by [sign] digit ends the number when a name letter follows
// (`1Exposure` = 1 then Exposure, the looseness catrib has); otherwise (`1e`, `1e+`) the
// number is malformed. A lone sign or dot is malformed; bytes glued to it (`-x`) belong to
// the malformed token so that one error is reported, not two.

namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/// Clinger's fast path, made safe for float: m * 10^e is computed exactly rounded in double
/// (m < 2^53, |e| <= 22), then narrowed. The narrowing is correctly rounded unless the double
/// lies exactly on a float rounding midpoint (then the caller falls back to fast_float), or
/// outside the normal float range.
inline bool fastFloat(std::uint64_t m, int e, bool neg, float& out) {
    if (m >= (std::uint64_t{1} << 53) || e < -22 || e > 22) return false;
    double d = static_cast<double>(m);
    d = e < 0 ? d / kPow10[-e] : d * kPow10[e];
    if (d != 0 && (d < 1.1754943508222875e-38 || d > 3.4028234663852886e38)) return false;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(d);
    if ((bits & 0x1FFFFFFFu) == 0x10000000u) return false;   // exactly halfway between floats
    const float f = static_cast<float>(d);
    out = neg ? -f : f;
    return true;
}

constexpr std::uint64_t kPow10u[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

/// Eight ASCII digits (little-endian word) to their value (the fast_float SWAR trick).
inline std::uint64_t eightDigits(std::uint64_t v) {
    v -= 0x3030303030303030u;
    v = (v * 10) + (v >> 8);
    return (((v & 0x000000FF000000FFu) * (100 + (1000000ull << 32))) +
            (((v >> 16) & 0x000000FF000000FFu) * (1 + (10000ull << 32)))) >>
           32;
}

/// Accumulates decimal digits into m (wrapping past 19 digits; callers check the count),
/// a word at a time: the run of leading digit bytes is found without a branch per digit.
inline const char* scanDigits(const char* q, const char* end, std::uint64_t& m) {
    while (end - q >= 8) {
        std::uint64_t v;
        std::memcpy(&v, q, 8);
        // Byte k of c is zero iff byte k of v is an ASCII digit. A carry out of a non-digit
        // byte only reaches later bytes, so the first non-digit is still found exactly.
        const std::uint64_t c = ((v & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u) |
                                (((v + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u);
        if (c == 0) {
            m = m * 100000000u + eightDigits(v);
            q += 8;
            continue;
        }
        const std::uint64_t nonzero = (((c & 0x7F7F7F7F7F7F7F7Fu) + 0x7F7F7F7F7F7F7F7Fu) | c) & 0x8080808080808080u;
        const unsigned n = static_cast<unsigned>(std::countr_zero(nonzero)) / 8;   // digits before it
        if (n == 0) return q;
        // Keep the n digit bytes, as the high bytes of a word padded with '0's.
        const std::uint64_t digitsOnly = (v << (8 * (8 - n))) | (0x3030303030303030u >> (8 * n));
        m = m * kPow10u[n] + eightDigits(digitsOnly);
        return q + n;
    }
    while (q < end && isDigit(*q)) {
        m = m * 10 + static_cast<unsigned>(*q - '0');
        ++q;
    }
    return q;
}

}  // namespace

namespace {

/// Number of leading ASCII digit bytes of the word (0-8), branch-free.
inline unsigned leadingDigits(std::uint64_t v) {
    const std::uint64_t c = ((v & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u) |
                            (((v + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u);
    const std::uint64_t nonzero = (((c & 0x7F7F7F7F7F7F7F7Fu) + 0x7F7F7F7F7F7F7F7Fu) | c) & 0x8080808080808080u;
    return static_cast<unsigned>(std::countr_zero(nonzero)) / 8;   // 64 / 8 when all are digits
}

/// Value of the first n (0-8) digit bytes of the word. Shifts are split in two so that
/// n = 0 and n = 8 stay defined.
inline std::uint64_t leadingValue(std::uint64_t v, unsigned n) {
    const unsigned s = 4 * (8 - n), z = 4 * n;
    return eightDigits(((v << s) << s) | ((0x3030303030303030u >> z) >> z));
}

/// Appends the digits at s (at most 8) to m; returns how many there were.
[[gnu::always_inline]] inline unsigned appendDigits(const char* s, std::uint64_t& m) {
    std::uint64_t v;
    std::memcpy(&v, s, 8);
    const unsigned n = leadingDigits(v);
    m = m * kPow10u[n] + leadingValue(v, n);
    return n;
}

struct ShortNumber {
    const char* end;
    std::int32_t i;   // integers
    float f;
    bool real;
    std::uint64_t digits;      // the spelling: every digit, the point removed
    unsigned fractionDigits;   // how many of them follow the point
};

/// 10^-k rounded to double.
constexpr double kInversePow10[] = {1e0,  1e-1,  1e-2,  1e-3,  1e-4,  1e-5,  1e-6,  1e-7, 1e-8,
                                    1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15, 1e-16};

/// The result of a short form once its digits are known: m (all digits, the point removed)
/// and n2 digits after the point. False where scanNumber must decide: an integer beyond 32
/// bits, a mantissa that double cannot hold exactly, a double quotient on a float rounding
/// midpoint. Otherwise exact: m and 10^n2 (n2 <= 16) are exact doubles, the division rounds
/// once, and narrowing a double that is not a float midpoint rounds as the real value would.
/// (m >= 1 and n2 <= 16 keep the quotient far above the subnormal range.)
///
/// The division is only done near a midpoint: m * 10^-n2 is within 3 units in the last
/// place of the quotient (one rounding in the table, one in the product), so unless it lies
/// within 8 units of a float midpoint it narrows to the same float, for a multiply's
/// latency instead of a division's.
[[gnu::always_inline]] inline bool finishShortNumber(std::uint64_t m, unsigned n2, bool real, bool neg,
                                                     const char* end, ShortNumber& out) {
    out.end = end;
    out.real = real;
    out.digits = m;
    out.fractionDigits = n2;
    if (!real) {
        const std::uint64_t limit = neg ? (std::uint64_t{1} << 31) : (std::uint64_t{1} << 31) - 1;
        if (m > limit) return false;   // scanNumber reports the overflow
        out.i = static_cast<std::int32_t>(neg ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m));
        out.f = static_cast<float>(out.i);   // as scanNumber: -0 is the integer 0
        return true;
    }
    if (m >= (std::uint64_t{1} << 53)) return false;
    double d = static_cast<double>(m) * kInversePow10[n2];
    if ((std::bit_cast<std::uint64_t>(d) & 0x1FFFFFFFu) - (0x10000000u - 8) <= 16) [[unlikely]] {
        d = static_cast<double>(m) / kPow10[n2];
        if ((std::bit_cast<std::uint64_t>(d) & 0x1FFFFFFFu) == 0x10000000u) return false;
    }
    const float f = static_cast<float>(d);
    out.i = 0;
    // The sign by flipping its bit, not by a branch: signs are as random as the data.
    out.f = std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) ^ (std::uint32_t{neg} << 31));
    return true;
}

inline bool endsShortNumber(char c) { return (cls(c) & kWs) || c == ']' || c == '['; }

/// The portable form of scanShortNumber: digits eight at a time in a 64-bit word; the
/// fraction always reads two words, so its length costs no branch.
[[gnu::always_inline]] inline bool scanShortNumberWords(const char* w, ShortNumber& out) {
    const char* s = w;
    const bool neg = *s == '-';
    s += static_cast<int>(neg | (*s == '+'));
    std::uint64_t m = 0;
    unsigned n1 = appendDigits(s, m);
    s += n1;
    if (n1 == 8) {
        const unsigned more = appendDigits(s, m);
        if (more == 8) return false;
        n1 += more;
        s += more;
    }
    unsigned n2 = 0;
    const bool real = *s == '.';
    if (real) {
        ++s;
        n2 = appendDigits(s, m);
        s += n2;
        const unsigned more = appendDigits(s, m);
        if (more == 8) return false;
        n2 += more;
        s += more;
    }
    const unsigned digits = n1 + n2;
    if (digits == 0 || digits > 19 || !endsShortNumber(*s)) return false;
    return finishShortNumber(m, n2, real, neg, s, out);
}

#if defined(__SSE2__)
// For the last n bytes of a 16-byte load: 16 zero bytes, then 16 0xFF bytes; load at +n.
alignas(16) constexpr unsigned char kTailMask[32] = {0,    0,    0,    0,    0,    0,    0,    0,    0,    0,    0,
                                                     0,    0,    0,    0,    0,    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
                                                     0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};

/// The value of 16 digit values (0-9, most significant first) by pairwise multiply-adds.
[[gnu::always_inline]] inline std::uint64_t sixteenDigits(__m128i d) {
    const __m128i zero = _mm_setzero_si128();
    const __m128i by10 = _mm_setr_epi16(10, 1, 10, 1, 10, 1, 10, 1);
    const __m128i pairs = _mm_packs_epi32(_mm_madd_epi16(_mm_unpacklo_epi8(d, zero), by10),
                                          _mm_madd_epi16(_mm_unpackhi_epi8(d, zero), by10));
    const __m128i quads = _mm_madd_epi16(pairs, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
    const __m128i octs = _mm_madd_epi16(_mm_packs_epi32(quads, quads),
                                        _mm_setr_epi16(10000, 1, 10000, 1, 10000, 1, 10000, 1));
    const auto high = static_cast<std::uint32_t>(_mm_cvtsi128_si32(octs));
    const auto low = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(octs, 4)));
    return std::uint64_t{high} * 100000000u + low;
}

/// A number whose extent is already known (the `length` bytes at p, up to the whitespace
/// that follows): `[+-]?d*(.d*)?` with at least one digit, checked and converted from one
/// 16-byte load that ends at its last byte. The digits before the point are shifted one
/// byte over it, so a single multiply-add pass gives the mantissa. False for anything else
/// and where finishShortNumber declines; the caller then scans the token normally.
/// The 15 bytes before p must be readable. Without kValue only the form is checked (value
/// fields zero), except for integers long enough to overflow.
template <bool kValue = true>
[[gnu::always_inline]] inline bool scanDelimitedNumber(const char* p, unsigned length, ShortNumber& out) {
    if (length > 16) return false;
    const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + length - 16));
    const __m128i values = _mm_sub_epi8(bytes, _mm_set1_epi8('0'));
    const unsigned digitBits = static_cast<unsigned>(
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_min_epu8(values, _mm_set1_epi8(9)), values)));
    const unsigned pointBits = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_set1_epi8('.'))));
    const bool neg = *p == '-';
    const unsigned sign = static_cast<unsigned>(neg | (*p == '+'));
    const unsigned bodyLength = length - sign;
    const unsigned body = (0xFFFFu << (16 - bodyLength)) & 0xFFFFu;   // bit k: byte k of the load
    const unsigned point = pointBits & body;
    const unsigned digitPositions = body & ~point;
    if ((point & (point - 1)) != 0 || (digitBits & body) != digitPositions || digitPositions == 0) return false;
    if constexpr (!kValue) {
        // Only the spelling is wanted (the lossless document): a real needs no value, and an
        // integer of at most 9 digits cannot overflow; longer ones are converted below.
        if (point != 0 || bodyLength <= 9) {
            out.end = p + length;
            out.real = point != 0;
            out.f = 0;
            out.i = 0;
            return true;
        }
    }
    __m128i digits = _mm_and_si128(values, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kTailMask + bodyLength)));
    unsigned fractionDigits = 0;
    if (point != 0) {
        fractionDigits = 15 - static_cast<unsigned>(std::countr_zero(point));
        const __m128i fraction =
            _mm_and_si128(digits, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kTailMask + fractionDigits)));
        const __m128i integer = _mm_andnot_si128(
            _mm_loadu_si128(reinterpret_cast<const __m128i*>(kTailMask + fractionDigits + 1)), digits);
        digits = _mm_or_si128(fraction, _mm_slli_si128(integer, 1));
    }
    return finishShortNumber(sixteenDigits(digits), fractionDigits, point != 0, neg, p + length, out);
}
#endif

/// The common forms `[+-]?d+` and `[+-]?d*.d*` (at least one digit) followed by whitespace
/// or a bracket, with at least 40 readable bytes at w and all bytes from `windowStart` to w
/// readable. False for anything else (exponents, long or out-of-range numbers, glued tokens,
/// malformed text) and where finishShortNumber declines: scanNumber decides those.
///
/// With SSE2 one 16-byte compare finds where the number ends, and scanDelimitedNumber
/// converts it; the word-at-a-time form takes longer numbers and those at the window start.
[[gnu::always_inline]] inline bool scanShortNumber(const char* w, const char* windowStart, ShortNumber& out) {
#if defined(__SSE2__)
    const char* s = w;
    const bool neg = *s == '-';
    s += static_cast<int>(neg | (*s == '+'));
    const __m128i zeroChar = _mm_set1_epi8('0');
    const __m128i nine = _mm_set1_epi8(9);
    const __m128i ahead = _mm_sub_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s)), zeroChar);
    const unsigned digitMask =
        static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_min_epu8(ahead, nine), ahead)));
    const unsigned nonDigits = ~digitMask;   // bits 16 and up are always set
    const unsigned n1 = static_cast<unsigned>(std::countr_zero(nonDigits));
    const bool real = s[n1] == '.';
    unsigned n2 = 0, length = n1;
    if (real) {
        n2 = static_cast<unsigned>(std::countr_zero(nonDigits >> (n1 + 1)));
        length = n1 + 1 + n2;
    }
    const unsigned tokenLength = static_cast<unsigned>(s - w) + length;   // with the sign
    if (tokenLength > 16 || static_cast<std::size_t>(w - windowStart) + tokenLength < 16)
        return scanShortNumberWords(w, out);
    if (n1 + n2 == 0 || !endsShortNumber(s[length])) return false;
    return scanDelimitedNumber(w, tokenLength, out);
#else
    (void)windowStart;
    return scanShortNumberWords(w, out);
#endif
}

/// Skips whitespace from w, counting line breaks into l / ls (offset = base + (w - data)).
/// False when a CR ends the window (CR LF may straddle it: next() decides).
inline bool skipSpace(const char*& w, const char* end, std::uint32_t& l, std::uint64_t& ls,
                      const char* data, std::uint64_t base) {
    while (w < end) {
        const char c = *w;
        if (c == ' ') {
            ++w;
            continue;
        }
        if (!(cls(c) & kWs)) break;
        ++w;
        if (c == '\n') {
            ++l;
            ls = base + static_cast<std::uint64_t>(w - data);
        } else if (c == '\r') {
            if (w == end) return false;
            if (*w != '\n') {   // lone CR; for CR LF the LF counts
                ++l;
                ls = base + static_cast<std::uint64_t>(w - data);
            }
        }
    }
    return true;
}

}  // namespace

Lexer::Scan Lexer::scanNumber(const char* p, const char* end, Token& t) {
    if (end - p >= 40) {
        ShortNumber sn;
        if (scanShortNumber(p, m_data, sn)) {
            t.kind = sn.real ? TokenKind::Real : TokenKind::Integer;
            t.i = sn.i;
            t.f = sn.f;
            t.end = m_pos + static_cast<std::uint64_t>(sn.end - p);
            return Scan::Done;
        }
    }
    const char* start = p;
    const char* q = p;
    // Branch-free sign: signs are as unpredictable as the data.
    const bool neg = *q == '-';
    q += static_cast<int>(neg | (*q == '+'));
    // One pass: digits accumulate into the mantissa; with more than 19 digits the value
    // may not be exact and the text goes to fast_float (and integers are range-checked
    // from the text).
    const char* digits = q;
    std::uint64_t m = 0;
    q = scanDigits(q, end, m);
    const std::size_t intDigits = static_cast<std::size_t>(q - digits);
    bool real = false;
    int exp10 = 0;
    std::size_t fracDigits = 0;
    if (q < end && *q == '.') {
        real = true;
        ++q;
        const char* f = q;
        q = scanDigits(q, end, m);
        fracDigits = static_cast<std::size_t>(q - f);
        exp10 = -static_cast<int>(fracDigits);
    }
    bool exact = intDigits + fracDigits <= 19;
    if (!exact && !real) {
        // Leading zeros (0256 is 256) do not count: recount without them.
        const char* z = digits;
        while (z < q && *z == '0') ++z;
        if (q - z <= 19) {
            m = 0;
            for (const char* d = z; d < q; ++d) m = m * 10 + static_cast<unsigned>(*d - '0');
            exact = true;
        }
    }
    if (!m_eof && end - q < 3) return Scan::NeedMore;
    auto malformed = [&](const char* upto) {
        // Absorb the bytes glued to the bad number so one error covers them.
        while (upto < end && (cls(*upto) & kNameChar)) ++upto;
        if (!m_eof && upto == end) return Scan::NeedMore;
        t.kind = TokenKind::Invalid;
        t.error = DiagCode::BadNumber;
        t.end = m_pos + static_cast<std::uint64_t>(upto - start);
        return Scan::Done;
    };
    if (intDigits + fracDigits == 0) return malformed(q);
    if (q < end && (*q | 0x20) == 'e') {
        const char* r = q + 1;
        bool eneg = false;
        if (r < end && (*r == '+' || *r == '-')) eneg = *r++ == '-';
        if (r < end && isDigit(*r)) {
            real = true;
            int e = 0;
            while (r < end && isDigit(*r)) {
                if (e < 100000) e = e * 10 + (*r - '0');
                ++r;
            }
            if (!m_eof && r == end) return Scan::NeedMore;
            exp10 += eneg ? -e : e;
            q = r;
        } else if (q + 1 < end && (cls(q[1]) & kNameStart)) {
            // `1Exposure`: the number ends here, a request name follows.
        } else {
            return malformed(r);
        }
    }
    t.end = m_pos + static_cast<std::uint64_t>(q - start);
    if (!real) {
        t.kind = TokenKind::Integer;
        const std::uint64_t limit = neg ? (std::uint64_t{1} << 31) : (std::uint64_t{1} << 31) - 1;
        if (!exact || m > limit) {
            t.overflow = true;
            const std::uint64_t wrapped = neg ? (~m + 1) : m;   // two's complement wrap, as catrib did
            t.i = static_cast<std::int32_t>(static_cast<std::uint32_t>(wrapped));
            float f = 0;
            fast_float::from_chars(neg ? start : digits, q, f);
            t.f = f;
        } else {
            const std::int64_t v = neg ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
            t.i = static_cast<std::int32_t>(v);
            t.f = static_cast<float>(t.i);   // int -> float rounds to nearest, like from_chars
        }
        return Scan::Done;
    }
    t.kind = TokenKind::Real;
    if (exact && fastFloat(m, exp10, neg, t.f)) return Scan::Done;
    float f = 0;
    // fast_float does not accept a leading '+'; it is correctly rounded and locale-free.
    auto r = fast_float::from_chars(*start == '+' ? start + 1 : start, q, f);
    if (r.ptr != q) return malformed(q);
    t.f = f;
    if (std::isinf(f)) t.overflow = true;
    return Scan::Done;
}

#if defined(__SSE2__)
namespace {

/// Bit masks over the 64 bytes at p: RIB whitespace (§1.1: space, tab, LF, VT, FF, CR),
/// LF, and CR.
struct BlockMasks {
    std::uint64_t space, lf, cr;
};
[[gnu::always_inline]] inline BlockMasks blockMasks(const char* p) {
    BlockMasks m{0, 0, 0};
    const __m128i blank = _mm_set1_epi8(' '), tab = _mm_set1_epi8('\t'), four = _mm_set1_epi8(4);
    const __m128i lf = _mm_set1_epi8('\n'), cr = _mm_set1_epi8('\r');
    for (int k = 0; k < 4; ++k) {
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
        const __m128i controls = _mm_sub_epi8(b, tab);   // tab..CR become 0..4
        const __m128i isSpace = _mm_or_si128(_mm_cmpeq_epi8(b, blank),
                                             _mm_cmpeq_epi8(_mm_min_epu8(controls, four), controls));
        const int shift = 16 * k;
        m.space |= std::uint64_t{static_cast<std::uint16_t>(_mm_movemask_epi8(isSpace))} << shift;
        m.lf |= std::uint64_t{static_cast<std::uint16_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(b, lf)))} << shift;
        m.cr |= std::uint64_t{static_cast<std::uint16_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(b, cr)))} << shift;
    }
    return m;
}

}  // namespace
#endif

// ---------------------------------------------------------------------------------------
// Number runs inside brackets: the hot loop of every mesh.
//
// Plain decimals (scanShortNumber's forms) followed by whitespace or `]` are converted
// here, a word of digits at a time; the rest (exponents, long mantissas, glued tokens,
// malformed numbers) goes through scanNumber. The short form gives exactly scanNumber's
// result: an integer is exact, and a real m / 10^k (m < 2^53, k <= 16) is one correctly
// rounded double division, narrowed to float unless the double is a float rounding
// midpoint or below the normal range (then scanNumber's fast_float path decides). At least
// 40 bytes of window must remain, so the word loads need no bounds checks; near the end of
// the window next() takes over.
//
// With SSE2 the run goes 64 bytes at a time: one pass of vector compares marks the
// whitespace of the block, so where each number starts is known before any is converted
// and the conversions do not wait for each other (a number's end no longer feeds the next
// number's load). A token of the block that is not a plain decimal (a bracket, an exponent,
// a long or glued token) leaves it to the number-at-a-time loop below.

template <bool kSpans, bool kSpellings>
Lexer::NumberRun Lexer::runNumbers(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                                   std::vector<NumberSpan>* spans, SpellingBuffer* spellings) {
    static_assert(!(kSpans && kSpellings));
    NumberRun run;
    const char* q = m_data + (m_pos - m_base);
    const char* const end = m_data + m_size;
    // Outputs are written through raw pointers into vectors grown in chunks and trimmed on
    // return: no per-number capacity check beyond one compare. Spellings go in step with
    // the floats (same index), so the float pointer's check covers them.
    constexpr std::size_t kChunk = 512;
    // No capacity until the first number: a run that stops at once (the usual case between
    // the binary tokens of an array) costs no allocation.
    float* fout = floats.data() + floats.size();
    float* flimit = fout;
    std::int32_t* iout = intsActive ? ints.data() + ints.size() : nullptr;
    [[maybe_unused]] NumberSpelling* pout = nullptr;
    // Room for kChunk more numbers; the output pointers move with the vectors.
    auto grow = [&]() {
        const auto nf = static_cast<std::size_t>(fout - floats.data());
        floats.resize(nf + kChunk);
        fout = floats.data() + nf;
        flimit = floats.data() + floats.size();
        if (intsActive) {
            const auto ni = static_cast<std::size_t>(iout - ints.data());
            ints.resize(ni + kChunk);
            iout = ints.data() + ni;
        }
        if constexpr (kSpellings) {
            spellings->resize(nf + kChunk);
            pout = spellings->data() + nf;
        }
    };
    [[maybe_unused]] auto spell = [&](NumberSpelling s) {
        if constexpr (kSpellings) *pout++ = s;
    };
    bool takeInts = intsActive;
    // Spans are written the same way (only in the document's instantiation).
    NumberSpan* sout = nullptr;
    NumberSpan* slimit = nullptr;
    [[maybe_unused]] auto growSpans = [&]() {
        const std::size_t used = static_cast<std::size_t>(sout - spans->data());
        spans->resize(std::max(spans->size() * 2, used + kChunk));
        sout = spans->data() + used;
        slimit = spans->data() + spans->size();
    };
    if constexpr (kSpans) {
        sout = spans->data();
        slimit = sout + spans->size();
    }
    std::uint32_t line = m_line;
    std::uint64_t lineStart = m_lineStart;
    Token t;
    for (;;) {
        if constexpr (kSpans) {
            // Bounded runs keep the caller's span buffer small; it calls again.
            if (run.count >= 4096) break;
        }
#if defined(__SSE2__)
        if (end - q >= 64 + 48 && q - m_data >= 16 && static_cast<unsigned char>(*q) < 0200) {
            if (flimit - fout < 32) grow();   // a block holds at most 32 numbers
            if constexpr (kSpans) {
                if (slimit - sout < 32) growSpans();
            }
            prefetchAhead(q);
            const BlockMasks mask = blockMasks(q);
            // Line breaks: LFs, and CRs not followed by an LF.
            const std::uint64_t crlf = (mask.lf >> 1) | (std::uint64_t{q[64] == '\n'} << 63);
            const std::uint64_t blockBreaks = mask.lf | (mask.cr & ~crlf);
            // q is always a token boundary: byte 0 starts a token unless it is whitespace.
            std::uint64_t starts = ~mask.space & ((mask.space << 1) | 1u);
            const char* consumed = q;
            bool leave = false;
            [[maybe_unused]] std::uint32_t spanLine = line;
            [[maybe_unused]] unsigned spanFrom = 0;   // first byte after the last number taken
            while (starts) {
                const unsigned i = static_cast<unsigned>(std::countr_zero(starts));
                const std::uint64_t after = mask.space >> i;
                if (after == 0) break;   // the token runs past the block: the next block takes it
                const char* p = q + i;
                ShortNumber sn;
                // The document wants spellings, not values (kSpans): no conversion.
                if (!scanDelimitedNumber<!kSpans>(p, static_cast<unsigned>(std::countr_zero(after)), sn)) {
                    leave = true;
                    break;
                }
                *fout++ = sn.f;
                spell(NumberSpelling::decimal(sn.digits, sn.fractionDigits));
                if (sn.real) {
                    takeInts = false;
                    run.real = true;
                } else if (takeInts) {
                    *iout++ = sn.i;
                }
                ++run.count;
                if constexpr (kSpans) {
                    std::uint32_t newlines = 0;
                    if (blockBreaks) {
                        const std::uint64_t gap =
                            blockBreaks & ((std::uint64_t{1} << i) - 1) & ~((std::uint64_t{1} << spanFrom) - 1);
                        if (gap) newlines = static_cast<std::uint32_t>(std::popcount(gap));
                        spanLine += newlines;
                        spanFrom = static_cast<unsigned>(sn.end - q);   // < 64: whitespace follows in the block
                    }
                    *sout++ = {m_base + static_cast<std::uint64_t>(p - m_data), static_cast<std::uint32_t>(sn.end - p),
                               spanLine, newlines, sn.real};
                }
                consumed = sn.end;
                starts &= starts - 1;
            }
            const bool progressed = consumed != q;
            if (progressed) {
                // Line breaks in the whitespace taken.
                const unsigned n = static_cast<unsigned>(consumed - q);   // 1..64
                const std::uint64_t taken = n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
                const std::uint64_t breaks = blockBreaks & taken;
                if (breaks) {
                    line += static_cast<std::uint32_t>(std::popcount(breaks));
                    lineStart = m_base + static_cast<std::uint64_t>(q - m_data) + 64 -
                                static_cast<std::uint64_t>(std::countl_zero(breaks));
                }
                q = consumed;
            }
            // Numbers taken and nothing unusual: the next block starts after the last one.
            // Otherwise (no number taken, or a token the block cannot take) the loop below
            // takes one step.
            if (!leave && progressed) continue;
        }
#endif
        // whitespace, with line counting (committed only with the number that follows)
        const char* w = q;
        std::uint32_t l = line;
        std::uint64_t ls = lineStart;
        bool stop = false;
        if (w + 1 < end && *w == ' ' && !(cls(w[1]) & kWs)) {
            ++w;   // the usual single space
        } else {
            stop = !skipSpace(w, end, l, ls, m_data, m_base);
        }
        if (stop || end - w < 40) break;
        const unsigned char lead = static_cast<unsigned char>(*w);
        if (!(cls(*w) & kNumStart) && !isBinaryNumber(lead)) break;
        if (fout == flimit) grow();
        if (lead >= 0200) {
            if constexpr (kSpans) break;   // a binary number has no spelling in the text: next() takes it
            // Binary integers (0200-0203), fixed point (0204-0217) and floats (0244), decoded
            // exactly as scanBinary does, in a loop of their own: binary arrays have no
            // whitespace. At least 8 bytes remain for each, so no operand is cut.
            const char* b = w;
            while (end - b >= 8 && fout != flimit) {
                prefetchAhead(b);
                const unsigned code = static_cast<unsigned char>(*b);
                if (code - 0200u <= 3u) {
                    // Integers of one width come in runs (mesh indices are all 0201, say):
                    // where each of the next eight starts is known without decoding the ones
                    // before, so they convert side by side instead of in a chain through
                    // each one's length.
                    const unsigned width = code - 0200u + 1, stride = width + 1;
                    const unsigned drop = 8 * (4 - width);
                    bool batch = end - b >= 8 * static_cast<std::ptrdiff_t>(stride) + 4 && flimit - fout >= 8;
                    for (unsigned k = 1; batch && k < 8; ++k) batch = static_cast<unsigned char>(b[k * stride]) == code;
                    if (batch) {
                        std::int64_t v[8];
                        bool fits = true;
                        for (unsigned k = 0; k < 8; ++k) {
                            std::uint32_t raw;
                            std::memcpy(&raw, b + k * stride + 1, 4);
                            v[k] = binaryOperand(__builtin_bswap32(raw) >> drop, width, m_options.unsignedBinaryIntegers);
                            fits &= v[k] <= INT32_MAX;   // an unsigned one beyond 32 bits is next()'s to report
                        }
                        if (fits) {
                            for (unsigned k = 0; k < 8; ++k) {
                                *fout++ = static_cast<float>(v[k]);
                                spell(NumberSpelling::exact());
                            }
                            if (takeInts) {
                                for (unsigned k = 0; k < 8; ++k) *iout++ = static_cast<std::int32_t>(v[k]);
                            }
                            run.count += 8;
                            b += 8 * stride;
                            continue;
                        }
                    }
                }
                std::uint32_t word;
                std::memcpy(&word, b + 1, 4);
                word = __builtin_bswap32(word);
                if (code == 0244) {
                    *fout++ = std::bit_cast<float>(word);
                    spell(NumberSpelling::exact());
                    b += 5;
                    takeInts = false;
                    run.real = true;
                    run.binaryReal = true;
                } else if (code >= 0200 && code <= 0217) {
                    const unsigned width = (code & 3u) + 1, fraction = (code - 0200) >> 2;
                    const std::int64_t v = binaryOperand(word >> (8 * (4 - width)), width, m_options.unsignedBinaryIntegers);
                    if (fraction == 0 && v > INT32_MAX) break;   // unsigned beyond 32 bits: next() reports it
                    b += 1 + width;
                    if (fraction == 0) {
                        *fout++ = static_cast<float>(v);
                        spell(NumberSpelling::exact());
                        if (takeInts) *iout++ = static_cast<std::int32_t>(v);
                    } else {
                        *fout++ = static_cast<float>(static_cast<double>(v) /
                                                     static_cast<double>(std::uint64_t{1} << (8 * fraction)));
                        spell(NumberSpelling::unknown());   // fixed point: the writer reads its bytes
                        takeInts = false;
                        run.real = true;
                        run.binaryReal = true;
                    }
                } else {
                    break;
                }
                ++run.count;
            }
            if (b == w) break;   // the number next() must report (e.g. an unsigned 0203 beyond 32 bits)
            q = b;
            line = l;
            lineStart = ls;
            continue;
        }
        ShortNumber sn;
        if (scanShortNumber(w, m_data, sn)) {
            *fout++ = sn.f;
            spell(NumberSpelling::decimal(sn.digits, sn.fractionDigits));
            if (sn.real) {
                takeInts = false;
                run.real = true;
            } else if (takeInts) {
                *iout++ = sn.i;
            }
            if constexpr (kSpans) {
                if (sout == slimit) growSpans();
                *sout++ = {m_base + static_cast<std::uint64_t>(w - m_data), static_cast<std::uint32_t>(sn.end - w), l,
                           l - line, sn.real};
            }
            q = sn.end;
            line = l;
            lineStart = ls;
            ++run.count;
            continue;
        }
        // General form.
        m_pos = m_base + static_cast<std::uint64_t>(w - m_data);
        t.overflow = false;
        const Scan sc = scanNumber(w, end, t);
        if (sc != Scan::Done || t.kind == TokenKind::Invalid || t.overflow) break;
        *fout++ = t.f;
        spell(NumberSpelling::text(m_pos, t.end - m_pos));   // exponents, long mantissas
        if (t.kind == TokenKind::Real) {
            run.real = true;
            takeInts = false;
        } else if (takeInts) {
            *iout++ = t.i;
        }
        if constexpr (kSpans) {
            if (sout == slimit) growSpans();
            *sout++ = {m_pos, static_cast<std::uint32_t>(t.end - m_pos), l, l - line, t.kind == TokenKind::Real};
        }
        q = m_data + (t.end - m_base);
        line = l;
        lineStart = ls;
        ++run.count;
    }
    // Commit what was taken; the token that stopped the run is rescanned by next().
    m_pos = m_base + static_cast<std::uint64_t>(q - m_data);
    m_line = line;
    m_lineStart = lineStart;
    floats.resize(static_cast<std::size_t>(fout - floats.data()));
    if constexpr (kSpellings) spellings->resize(floats.size());
    if (intsActive) ints.resize(static_cast<std::size_t>(iout - ints.data()));
    return run;
}

Lexer::NumberRun Lexer::numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive) {
    return runNumbers<false, false>(floats, ints, intsActive, nullptr, nullptr);
}

Lexer::NumberRun Lexer::numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                                  std::vector<NumberSpan>& spans) {
    return runNumbers<true, false>(floats, ints, intsActive, &spans, nullptr);
}

Lexer::NumberRun Lexer::numberRun(FloatBuffer& floats, IntBuffer& ints, bool intsActive,
                                  SpellingBuffer& spellings) {
    return runNumbers<false, true>(floats, ints, intsActive, nullptr, &spellings);
}


// ---------------------------------------------------------------------------------------
// Strings (§1.5)
//
//   string  ::= '"' { char | escape } '"'
//   char    ::= any byte except '"' and '\'   (raw line breaks and tabs allowed)
//   escape  ::= '\' ( 'n' | 'r' | 't' | 'b' | 'f' | '\' | '"' | octal [octal [octal]]
//                   | LF | CR [LF] | any other byte )
// `\`+line break is dropped (continuation); `\` + any other byte yields that byte. With
// rawBackslashes no escape is processed and `"` always ends the string.

Lexer::Scan Lexer::scanString(const char* p, const char* end, Token& t) {
    const char* start = p;
    const char* q = p + 1;
    bool escaped = false;
    std::uint32_t lines = 0;
    std::uint64_t lineStart = 0;
    const bool raw = m_options.rawBackslashes;
    for (;;) {
        // Fast path: skip ordinary bytes.
        while (q < end) {
            char c = *q;
            if (c == '"' || c == '\\' || c == '\n' || c == '\r') break;
            ++q;
        }
        if (q >= end) break;
        char c = *q;
        if (c == '"') break;
        if (c == '\\') {
            if (raw) {
                ++q;
                continue;
            }
            escaped = true;
            if (q + 1 >= end) {
                q = end;
                break;
            }
            char n = q[1];
            if (n == '\n' || n == '\r') {
                q += 1;   // the break itself is counted below
                continue;
            }
            q += 2;
            continue;
        }
        // line break
        ++q;
        if (c == '\r' && q < end && *q == '\n') ++q;
        else if (c == '\r' && q == end && !m_eof) return Scan::NeedMore;
        ++lines;
        lineStart = m_pos + static_cast<std::uint64_t>(q - start);
    }
    if (q >= end) {
        if (!m_eof) return Scan::NeedMore;
        t.kind = TokenKind::Invalid;
        t.error = DiagCode::UnterminatedString;
        t.end = m_pos + static_cast<std::uint64_t>(end - start);
        m_tokLines = lines;
        m_tokLineStart = lineStart;
        return Scan::Done;
    }
    t.kind = TokenKind::String;
    t.end = m_pos + static_cast<std::uint64_t>(q + 1 - start);
    if (escaped) {
        t.store = StringStore::Scratch;
        t.valueBegin = m_scratch.size();
        t.valueSize = decodeEscapes(start + 1, q);
    } else {
        t.store = StringStore::Window;
        t.valueBegin = m_pos + 1;
        t.valueSize = static_cast<std::uint32_t>(q - start - 1);
    }
    m_tokLines = lines;
    m_tokLineStart = lineStart;
    return Scan::Done;
}

std::uint32_t Lexer::decodeEscapes(const char* b, const char* e) {
    const std::size_t before = m_scratch.size();
    while (b < e) {
        const char* bs = static_cast<const char*>(std::memchr(b, '\\', static_cast<std::size_t>(e - b)));
        if (!bs) {
            m_scratch.append(b, e);
            break;
        }
        m_scratch.append(b, bs);
        const char* q = bs + 1;   // q < e: a string never ends with an unpaired backslash
        char c = *q++;
        switch (c) {
            case 'n': m_scratch += '\n'; break;
            case 'r': m_scratch += '\r'; break;
            case 't': m_scratch += '\t'; break;
            case 'b': m_scratch += '\b'; break;
            case 'f': m_scratch += '\f'; break;
            case '\n': break;
            case '\r':
                if (q < e && *q == '\n') ++q;
                break;
            default:
                if (c >= '0' && c <= '7') {
                    unsigned v = static_cast<unsigned>(c - '0');
                    for (int k = 0; k < 2 && q < e && *q >= '0' && *q <= '7'; ++k)
                        v = v * 8 + static_cast<unsigned>(*q++ - '0');
                    m_scratch += static_cast<char>(v & 0xFF);
                } else {
                    m_scratch += c;   // \\ \" and any other byte
                }
        }
        b = q;
    }
    return static_cast<std::uint32_t>(m_scratch.size() - before);
}

// ---------------------------------------------------------------------------------------
// Comments (§1.3)
//
//   comment           ::= '#' { any byte except LF and CR }
//   structure-comment ::= '##' { any byte except LF and CR }
// Both end before the line break, which is whitespace.

Lexer::Scan Lexer::scanComment(const char* p, const char* end, Token& t) {
    const char* q = p + 1;
    bool structure = q < end && *q == '#';
    if (!m_eof && q >= end) return Scan::NeedMore;
    while (q < end && *q != '\n' && *q != '\r') ++q;
    if (q == end && !m_eof) return Scan::NeedMore;
    t.kind = structure ? TokenKind::StructureComment : TokenKind::Comment;
    t.end = m_pos + static_cast<std::uint64_t>(q - p);
    return Scan::Done;
}

// ---------------------------------------------------------------------------------------
// Request names (§1.7)
//
//   name       ::= name-start { name-char }
//   name-start ::= byte 041-0176 except digit, '+', '-', '.', '"', '#', '[', ']'
//   name-char  ::= byte 041-0176 except '"', '#', '[', ']'
// A name ends at whitespace, a quote, a bracket, '#', a control byte or a byte >= 0200
// (an encoded token may follow a name directly: `version` 0212 ...).

Lexer::Scan Lexer::scanName(const char* p, const char* end, Token& t) {
    const char* q = p + 1;
    while (q < end && (cls(*q) & kNameChar)) ++q;
    if (q == end && !m_eof) return Scan::NeedMore;
    t.kind = TokenKind::Name;
    t.end = m_pos + static_cast<std::uint64_t>(q - p);
    std::string_view name(p, static_cast<std::size_t>(q - p));
    if (const RequestInfo* info = findRequest(name)) {
        t.knownRequest = true;
        t.request = info->id;
    }
    return Scan::Done;
}

// ---------------------------------------------------------------------------------------
// Binary encoding (§2.2). The code table, quoting the facts:
//
//   | Octal     | Meaning                                        | Operands after the code byte      |
//   | 0000-0177 | ASCII character                                | -                                 |
//   | 0200-0203 | integer, w+1 bytes (w = code-0200 = 0..3)      | w+1 bytes, signed, MSB first      |
//   | 0204-0217 | fixed-point number; code = 0200 + 4*d + w;     | w+1 bytes, signed, MSB first      |
//   |           | w+1 bytes total, low d bytes are the fraction  |                                   |
//   | 0220-0237 | short string, length w = code-0220 (0..15)     | w raw bytes                       |
//   | 0240-0243 | long string; l = code-0240 (0..3)              | l+1 bytes unsigned length, bytes  |
//   | 0244      | IEEE-754 single float                          | 4 bytes, MSB first                |
//   | 0245      | IEEE-754 double                                | 8 bytes, MSB first (narrowed)     |
//   | 0246      | use of a previously defined RI request         | 1 byte: request code 0..255       |
//   | 0247-0307 | reserved                                       | -                                 |
//   | 0310-0313 | single-float array; l = code-0310 (0..3)       | l+1 bytes count N, N*4 bytes      |
//   | 0314      | define encoded RI request                      | 1 byte code, then a string token  |
//   | 0315-0316 | define string token; w = code-0315 (0..1)      | w+1 bytes token, then a string    |
//   | 0317-0320 | reference a defined string; w = code-0317      | w+1 bytes token number            |
//   | 0321-0376 | reserved                                       | -                                 |
//   | 0377      | reserved (signalling; end of RunProgram output)| -                                 |
//
// Fixed point with d > w+1 (0210, 0214, 0215) is accepted with implied zero bytes (D2, as
// Aqsis). Integers are signed unless LexOptions::unsignedBinaryIntegers (docs/reader.md).

Lexer::Scan Lexer::scanBinary(const char* p, const char* end, Token& t) {
    const unsigned code = static_cast<unsigned char>(*p);
    t.binary = true;
    t.binaryCode = static_cast<std::uint8_t>(code);
    const std::size_t avail = static_cast<std::size_t>(end - p);
    auto truncated = [&]() {
        if (!m_eof) return Scan::NeedMore;
        t.kind = TokenKind::Invalid;
        t.error = DiagCode::BinaryTruncated;
        t.end = m_pos + avail;
        return Scan::Done;
    };
    auto need = [&](std::uint64_t n) { return n <= avail; };
    if (code <= 0217) {
        const unsigned rel = code - 0200;
        const unsigned w = rel & 3u, d = rel >> 2;
        if (!need(w + 2)) return truncated();
        const std::int64_t v =
            binaryOperand(static_cast<std::uint32_t>(readBE(p + 1, w + 1)), w + 1, m_options.unsignedBinaryIntegers);
        t.end = m_pos + w + 2;
        if (d == 0) {
            t.kind = TokenKind::Integer;
            if (v > INT32_MAX) {   // only the unsigned reading of 0203 can exceed
                t.overflow = true;
            }
            t.i = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(v)));
            t.f = static_cast<float>(v);
        } else {
            t.kind = TokenKind::Real;
            t.fixedPoint = true;
            t.f = static_cast<float>(static_cast<double>(v) / static_cast<double>(std::uint64_t{1} << (8 * d)));
        }
        return Scan::Done;
    }
    if (code <= 0237) {
        const unsigned len = code - 0220;
        if (!need(1 + len)) return truncated();
        t.kind = TokenKind::String;
        t.valueBegin = m_pos + 1;
        t.valueSize = len;
        t.end = m_pos + 1 + len;
        return Scan::Done;
    }
    if (code <= 0243) {
        const unsigned l = code - 0240 + 1;
        if (!need(1 + l)) return truncated();
        std::uint64_t len = readBE(p + 1, l);
        if (len > m_options.maxTokenBytes) {
            t.kind = TokenKind::Invalid;
            t.error = DiagCode::RequestTooLarge;
            t.valueBegin = len;
            t.end = m_pos + 1 + l;
            return Scan::Done;
        }
        if (!need(1 + l + len)) return truncated();
        t.kind = TokenKind::String;
        t.valueBegin = m_pos + 1 + l;
        t.valueSize = static_cast<std::uint32_t>(len);
        t.end = m_pos + 1 + l + len;
        return Scan::Done;
    }
    if (code == 0244) {
        if (!need(5)) return truncated();
        t.kind = TokenKind::Real;
        t.fixedPoint = true;
        t.f = floatFromBE(p + 1);
        t.end = m_pos + 5;
        return Scan::Done;
    }
    if (code == 0245) {
        if (!need(9)) return truncated();
        t.kind = TokenKind::Real;
        t.fixedPoint = true;
        t.f = static_cast<float>(std::bit_cast<double>(readBE(p + 1, 8)));
        t.end = m_pos + 9;
        return Scan::Done;
    }
    if (code == 0246) {
        if (!need(2)) return truncated();
        const unsigned rc = static_cast<unsigned char>(p[1]);
        t.end = m_pos + 2;
        if (m_requests.empty() || !m_requests[rc].defined) {
            t.kind = TokenKind::Invalid;
            t.error = DiagCode::BinaryUndefinedRequest;
            t.errorDetail = rc;
            return Scan::Done;
        }
        t.kind = TokenKind::Name;
        t.binaryCode = static_cast<std::uint8_t>(rc);
        t.knownRequest = m_requests[rc].known;
        t.request = m_requests[rc].id;
        return Scan::Done;
    }
    if (code >= 0310 && code <= 0313) {
        const unsigned l = code - 0310 + 1;
        if (!need(1 + l)) return truncated();
        std::uint64_t n = readBE(p + 1, l);
        if (n * 4 > m_options.maxTokenBytes) {
            t.kind = TokenKind::Invalid;
            t.error = DiagCode::RequestTooLarge;
            t.valueBegin = n * 4;
            t.end = m_pos + 1 + l;
            return Scan::Done;
        }
        if (!need(1 + l + 4 * n)) return truncated();
        t.kind = TokenKind::FloatArray;
        t.valueBegin = m_pos + 1 + l;
        t.valueSize = static_cast<std::uint32_t>(n);
        t.end = m_pos + 1 + l + 4 * n;
        return Scan::Done;
    }
    if (code == 0314 || code == 0315 || code == 0316) {
        const unsigned w = code == 0314 ? 1 : code - 0315 + 1;
        if (!need(1 + w)) return truncated();
        const unsigned slot = static_cast<unsigned>(readBE(p + 1, w));
        const char* q = p + 1 + w;
        std::string value;
        Scan s = scanBinaryStringOperand(q, end, value, t);
        if (s == Scan::NeedMore) return s;
        t.end = m_pos + static_cast<std::uint64_t>(q - p);
        if (s == Scan::Done) {   // operand malformed: t is the Invalid token
            t.kind = TokenKind::Invalid;
            if (t.error != DiagCode::BinaryTruncated) t.error = DiagCode::BinaryBadDefinition;
            t.binaryCode = static_cast<std::uint8_t>(code);
            return Scan::Done;
        }
        if (code == 0314) {
            if (value.empty()) {
                t.kind = TokenKind::Invalid;
                t.error = DiagCode::BinaryBadDefinition;
                return Scan::Done;
            }
            if (m_requests.empty()) m_requests.resize(256);
            RequestCode& rc = m_requests[slot];
            rc.defined = true;
            const RequestInfo* info = findRequest(value);
            rc.known = info != nullptr;
            if (info) rc.id = info->id;
            rc.name = std::move(value);
        } else {
            const unsigned page = slot >> 8;
            if (page >= m_stringPages.size()) m_stringPages.resize(page + 1);
            if (!m_stringPages[page]) m_stringPages[page] = std::make_unique<StringPage>();
            m_stringPages[page]->text[slot & 255] = std::move(value);
            m_stringPages[page]->defined[slot & 255] = true;
        }
        return Scan::Skip;
    }
    if (code == 0317 || code == 0320) {
        const unsigned w = code - 0317 + 1;
        if (!need(1 + w)) return truncated();
        const unsigned slot = static_cast<unsigned>(readBE(p + 1, w));
        t.end = m_pos + 1 + w;
        const std::string* defined = definedString(slot);
        if (!defined) {
            t.kind = TokenKind::Invalid;
            t.error = DiagCode::BinaryUndefinedString;
            t.errorDetail = slot;
            return Scan::Done;
        }
        t.kind = TokenKind::String;
        t.store = StringStore::Scratch;
        t.valueBegin = m_scratch.size();
        t.valueSize = static_cast<std::uint32_t>(defined->size());
        m_scratch += *defined;
        return Scan::Done;
    }
    // 0247-0307, 0321-0377: reserved.
    t.kind = TokenKind::Invalid;
    t.error = DiagCode::BinaryReservedCode;
    t.errorDetail = code;
    t.end = m_pos + 1;
    return Scan::Done;
}

// The string after a 0314/0315/0316 code: an encoded string, a string reference or an ASCII
// quoted string (D3: accept any), optionally after whitespace. Returns Skip on success
// (value filled, p advanced), Done with t describing the problem, or NeedMore.
Lexer::Scan Lexer::scanBinaryStringOperand(const char*& p, const char* end, std::string& out, Token& t) {
    const char* q = p;
    while (q < end && (cls(*q) & kWs) && *q != '\n' && *q != '\r') ++q;
    if (q >= end) {
        if (!m_eof) return Scan::NeedMore;
        t.error = DiagCode::BinaryTruncated;
        p = q;
        return Scan::Done;
    }
    const unsigned c = static_cast<unsigned char>(*q);
    const std::size_t avail = static_cast<std::size_t>(end - q);
    auto truncated = [&]() {
        if (!m_eof) return Scan::NeedMore;
        t.error = DiagCode::BinaryTruncated;
        p = end;
        return Scan::Done;
    };
    if (c >= 0220 && c <= 0237) {
        const unsigned len = c - 0220;
        if (avail < 1 + len) return truncated();
        out.assign(q + 1, len);
        p = q + 1 + len;
        return Scan::Skip;
    }
    if (c >= 0240 && c <= 0243) {
        const unsigned l = c - 0240 + 1;
        if (avail < 1 + l) return truncated();
        std::uint64_t len = readBE(q + 1, l);
        if (len > m_options.maxTokenBytes) {
            t.error = DiagCode::BinaryBadDefinition;
            p = q + 1 + l;
            return Scan::Done;
        }
        if (avail < 1 + l + len) return truncated();
        out.assign(q + 1 + l, static_cast<std::size_t>(len));
        p = q + 1 + l + len;
        return Scan::Skip;
    }
    if (c == 0317 || c == 0320) {
        const unsigned w = c - 0317 + 1;
        if (avail < 1 + w) return truncated();
        const unsigned slot = static_cast<unsigned>(readBE(q + 1, w));
        p = q + 1 + w;
        const std::string* defined = definedString(slot);
        if (!defined) {
            t.error = DiagCode::BinaryBadDefinition;
            return Scan::Done;
        }
        out = *defined;
        return Scan::Skip;
    }
    if (c == '"') {
        // Reuse the ASCII scanner on a temporary token; positions are not needed here.
        Token tmp;
        const std::uint64_t savePos = m_pos;
        const std::uint64_t qPos = savePos + static_cast<std::uint64_t>(q - (m_data + (savePos - m_base)));
        m_pos = qPos;
        const std::size_t scratchBefore = m_scratch.size();
        Scan s = scanString(q, end, tmp);
        m_pos = savePos;
        m_tokLines = 0;   // line breaks inside a definition's string are not tracked
        if (s == Scan::NeedMore) {
            m_scratch.resize(scratchBefore);
            return s;
        }
        if (tmp.kind != TokenKind::String) {
            t.error = DiagCode::BinaryTruncated;
            p = end;
            return Scan::Done;
        }
        out = std::string(stringValue(tmp));
        m_scratch.resize(scratchBefore);
        p = q + (tmp.end - qPos);
        return Scan::Skip;
    }
    t.error = DiagCode::BinaryBadDefinition;
    p = q;
    return Scan::Done;
}

}  // namespace rib
