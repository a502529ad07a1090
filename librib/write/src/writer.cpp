// SPDX-License-Identifier: Apache-2.0
// The encoders: canonical ASCII and portable binary RIB from Calls.
#include "rib/write/writer.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

#include "number_text.hpp"
#include "rib/spelling.hpp"

namespace rib {

// ---------------------------------------------------------------------------------------
// Shared pieces

void Encoder::raw(std::string_view bytes) {
    m_buf.append(bytes);
    maybeFlush();
}

bool Encoder::flush() {
    if (!m_buf.empty()) {
        if (!m_failed && !m_sink->write(m_buf)) m_failed = true;
        m_buf.clear();
    }
    return !m_failed;
}

bool Encoder::finish() {
    bool ok = flush();
    bool closed = m_sink->close();
    return ok && closed;
}

void Encoder::setSink(ByteSink& sink) {
    flush();
    m_sink = &sink;
    m_failed = false;
}


namespace {

/// The numbers of a float Value as found in its source bytes, when they can be matched.
bool loadItems(SourceText* text, const Value& v, std::vector<detail::NumberItem>& items) {
    if (!text || !v.range.valid() || v.floats.empty()) return false;
    std::string_view bytes = text->text(v.range);
    if (bytes.empty()) return false;
    // One binary float array (0310-0313): every element is the Call's float exactly, which
    // is what having no items means; skip building one item per element.
    const auto c = static_cast<unsigned char>(bytes[0]);
    if (c >= 0310 && c <= 0313) {
        const std::size_t l = c - 0310u + 1;
        if (bytes.size() == 1 + l + 4 * v.floats.size()) return false;
    }
    return detail::scanNumbers(bytes, items, v.floats.size());
}

thread_local std::vector<detail::NumberItem> t_items;

/// Decides element by element whether a float value's numbers need doubles to keep their
/// written decimal values: from the reader's spellings where it kept them (no second pass
/// over the text), else from the value's source text, scanned once when first needed.
class DoubleChoice {
public:
    DoubleChoice(SourceText* text, const Value& v) : m_text(text), m_value(v) {
        m_spelled = !v.spellings.empty() && v.spellings.size() == v.floats.size();
    }
    /// Whether element k needs a double; if so `d` is that double.
    bool needsDouble(std::size_t k, double& d) {
        const float f = m_value.floats[k];
        if (m_spelled) {
            const NumberSpelling s = m_value.spellings[k];
            if (s.isExact()) return false;
            if (s.isDecimal()) {
                const int r = detail::decimalNeedsDouble(s.significand(), s.fractionDigits(), f, d);
                if (r >= 0) return r == 1;
            } else if (s.isText() && m_text) {
                const std::uint64_t begin = s.textOffset();
                const std::string_view lex = m_text->text({m_value.range.file, 0, 0, begin, begin + s.textLength()});
                if (!lex.empty()) return detail::needsDouble(detail::lexemeItem(lex), f, d);
            }
        }
        if (m_scanned == 0) m_scanned = loadItems(m_text, m_value, t_items) ? 1 : 2;
        return m_scanned == 1 && detail::needsDouble(t_items[k], f, d);
    }

private:
    SourceText* m_text;
    const Value& m_value;
    bool m_spelled = false;
    int m_scanned = 0;   // 0 not yet, 1 t_items holds the value's items, 2 unavailable
};

bool bareFloats(const Call& c, std::size_t i, const Value& v) {
    const RequestInfo& info = c.info();
    if (i >= info.args.size()) return false;
    const ArgSpec& spec = info.args[i];
    return spec.kind == ArgKind::Floats && v.type == ValueType::FloatArray && v.floats.size() == spec.count;
}

/// Whether the reader converts integer literals of positional argument `i` to floats.
bool floatArgument(const Call& c, std::size_t i) {
    const RequestInfo& info = c.info();
    if (i >= info.args.size()) return false;
    switch (info.args[i].kind) {
    case ArgKind::Float:
    case ArgKind::FloatArray:
    case ArgKind::Floats:
    case ArgKind::Matrix:
    case ArgKind::Bound:
    case ArgKind::Basis:
    case ArgKind::Color: return true;
    default: return false;
    }
}

void appendInt(ByteBuffer& out, std::int32_t v) {
    char* p = out.extend(12);
    out.commit(putInt(p, v));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// ASCII

void AsciiEncoder::indent() {
    if (m_style.indent) m_buf.append(std::size_t{m_depth} * m_style.indent, ' ');
}

namespace {

/// `forceReal`: the reader keeps this value as lexed (an undeclared parameter), so at least
/// one element must be spelled as a real for the value to stay a float.
/// Returns whether a float was NaN (written `nan`, which no reader takes: the caller reports it).
bool appendAsciiFloats(ByteBuffer& out, SourceText* text, const Value& v, bool brackets, bool forceReal) {
    DoubleChoice choice(text, v);
    const std::size_t n = v.floats.size();
    // Numbers are printed straight into the output (room for the longest spelling of each,
    // a space, brackets and a ".0"), and only what was written is kept.
    char* p = out.extend(n * 33 + 4);
    if (brackets) *p++ = '[';
    bool anyReal = false, nan = false;
    char* firstEnd = nullptr;
    for (std::size_t k = 0; k < n; ++k) {
        if (k) *p++ = ' ';
        char* b = p;
        double d = 0;
        nan |= !hasRibSpelling(v.floats[k]);
        p = choice.needsDouble(k, d) ? putDouble(p, d) : putFloat(p, v.floats[k]);
        if (k == 0) firstEnd = p;
        if (forceReal && !anyReal)
            anyReal = std::string_view(b, static_cast<std::size_t>(p - b)).find_first_of(".e") != std::string_view::npos;
    }
    if (forceReal && !anyReal && n > 0) {
        std::memmove(firstEnd + 2, firstEnd, static_cast<std::size_t>(p - firstEnd));
        firstEnd[0] = '.';
        firstEnd[1] = '0';
        p += 2;
    }
    if (brackets) *p++ = ']';
    out.commit(p);
    return nan;
}

/// Returns whether a float was NaN (see appendAsciiFloats).
bool appendAsciiValue(ByteBuffer& out, SourceText* text, const Value& v, bool bare, bool forceReal = false) {
    switch (v.type) {
    case ValueType::Int: appendInt(out, v.ints.empty() ? 0 : v.ints[0]); break;
    case ValueType::Float: return appendAsciiFloats(out, text, v, false, forceReal);
    case ValueType::String: appendQuoted(out, v.strings.empty() ? std::string_view() : v.strings[0]); break;
    case ValueType::IntArray: {
        char* p = out.extend(v.ints.size() * 12 + 2);
        *p++ = '[';
        for (std::size_t k = 0; k < v.ints.size(); ++k) {
            if (k) *p++ = ' ';
            p = putInt(p, v.ints[k]);
        }
        *p++ = ']';
        out.commit(p);
        break;
    }
    case ValueType::FloatArray: return appendAsciiFloats(out, text, v, !bare, forceReal);
    case ValueType::StringArray:
        out.push_back('[');
        for (std::size_t k = 0; k < v.strings.size(); ++k) {
            if (k) out.push_back(' ');
            appendQuoted(out, v.strings[k]);
        }
        out.push_back(']');
        break;
    case ValueType::EmptyArray: out.append("[]"); break;
    }
    return false;
}

}  // namespace

void AsciiEncoder::reportNaN(const Call& c, const Value& v) {
    if (!m_diags) return;
    m_diags->report(DiagCode::NanInAscii, v.range,
                    std::string(c.info().name) + " has a NaN value, which ASCII RIB cannot hold (it has no NaN literal)");
}

void AsciiEncoder::request(const Call& c) {
    const RequestInfo& info = c.info();
    if (info.role == BlockRole::End || info.role == BlockRole::Else) {
        if (m_depth > 0) --m_depth;
    }
    indent();
    m_buf.append(info.name);
    for (std::size_t i = 0; i < c.args.size(); ++i) {
        m_buf.push_back(' ');
        if (appendAsciiValue(m_buf, m_text, c.args[i], bareFloats(c, i, c.args[i]))) reportNaN(c, c.args[i]);
    }
    for (const Param& p : c.params) {
        m_buf.push_back(' ');
        appendQuoted(m_buf, p.token);
        m_buf.push_back(' ');
        if (appendAsciiValue(m_buf, m_text, p.value, false,
                             p.source == DeclSource::Unknown || p.source == DeclSource::Malformed))
            reportNaN(c, p.value);
    }
    m_buf.push_back('\n');
    if (info.role == BlockRole::Begin || info.role == BlockRole::Else) ++m_depth;
    maybeFlush();
}

std::unique_ptr<Encoder> AsciiEncoder::clone(ByteSink& sink) const {
    auto e = std::make_unique<AsciiEncoder>(*this);
    e->rebind(sink);
    return e;
}

void AsciiEncoder::comment(const Comment& c) {
    indent();
    m_buf.append(c.structure ? "##" : "#");
    m_buf.append(c.text);
    m_buf.push_back('\n');
    maybeFlush();
}

// ---------------------------------------------------------------------------------------
// Binary

namespace {
constexpr std::size_t kMaxTrackedStrings = std::size_t{1} << 20;
constexpr std::int32_t kMaxTokens = 65536;

void putBE(ByteBuffer& out, std::uint64_t v, int bytes) {
    char b[8];
    for (int k = 0; k < bytes; ++k) b[k] = static_cast<char>((v >> (8 * (bytes - 1 - k))) & 0xFF);
    out.append(b, static_cast<std::size_t>(bytes));
}

/// A code byte and `bytes` big-endian bytes of `v`, appended at once.
void putCode(ByteBuffer& out, unsigned code, std::uint64_t v, int bytes) {
    char b[9];
    b[0] = static_cast<char>(code);
    for (int k = 0; k < bytes; ++k) b[1 + k] = static_cast<char>((v >> (8 * (bytes - 1 - k))) & 0xFF);
    out.append(b, static_cast<std::size_t>(bytes) + 1);
}
}  // namespace

void BinaryEncoder::putRawString(std::string_view s) {
    std::size_t n = s.size();
    if (n < 16) {
        m_buf.push_back(static_cast<char>(0220 + n));
    } else {
        int l = n < (1u << 8) ? 0 : n < (1u << 16) ? 1 : n < (1u << 24) ? 2 : 3;
        m_buf.push_back(static_cast<char>(0240 + l));
        putBE(m_buf, n, l + 1);
    }
    m_buf.append(s);
}

void BinaryEncoder::noteString(std::string_view s) {
    if (s.size() < 2) return;
    auto it = m_strings.find(s);
    if (it == m_strings.end()) {
        if (m_strings.size() < kMaxTrackedStrings) m_strings.emplace(std::string(s), StringEntry{});
        return;
    }
    if (it->second.token >= 0 || m_nextToken >= kMaxTokens) return;
    if (m_nextToken >= 256 && s.size() < 3) return;   // a 2-byte reference would not be shorter
    std::int32_t tok = m_nextToken++;
    it->second.token = tok;
    if (tok < 256) {
        m_buf.push_back(static_cast<char>(0315));
        putBE(m_buf, static_cast<std::uint64_t>(tok), 1);
    } else {
        m_buf.push_back(static_cast<char>(0316));
        putBE(m_buf, static_cast<std::uint64_t>(tok), 2);
    }
    putRawString(s);
}

void BinaryEncoder::putString(std::string_view s) {
    if (s.size() >= 2) {
        auto it = m_strings.find(s);
        if (it != m_strings.end() && it->second.token >= 0) {
            std::int32_t tok = it->second.token;
            if (tok < 256) {
                m_buf.push_back(static_cast<char>(0317));
                putBE(m_buf, static_cast<std::uint64_t>(tok), 1);
            } else {
                m_buf.push_back(static_cast<char>(0320));
                putBE(m_buf, static_cast<std::uint64_t>(tok), 2);
            }
            return;
        }
    }
    putRawString(s);
}

void BinaryEncoder::putInt(std::int32_t v) {
    // Non-negative values in the shortest width whose top bit is clear, so readers that do
    // not sign-extend (Aqsis) agree; negative values in the 4-byte form (facts §2.5, D1).
    const auto u = static_cast<std::uint32_t>(v);
    const unsigned width = u < 0x80 ? 1 : u < 0x8000 ? 2 : u < 0x800000 ? 3 : 4;   // negatives: 4
    // The code, then the value's `width` low bytes big-endian: one 5-byte store, of which
    // 1 + width bytes are kept (mesh indices are most of a binary file's integers).
    char* d = m_buf.extend(5);
    d[0] = static_cast<char>(0200 + width - 1);
    const std::uint32_t bytes = __builtin_bswap32(u << (8 * (4 - width)));
    std::memcpy(d + 1, &bytes, 4);
    m_buf.commit(d + 1 + width);
}

void BinaryEncoder::putFloat(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    putCode(m_buf, 0244, bits, 4);
}

void BinaryEncoder::putDouble(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    putCode(m_buf, 0245, bits, 8);
}

void BinaryEncoder::putFloats(const Value& v, bool bare, bool floatContext) {
    DoubleChoice choice(m_text, v);
    const bool compact = floatContext && m_style.integerFloats;
    auto smallInt = [&](float f) -> std::int32_t {
        if (!compact || !(f >= 0 && f <= 32767) || f != static_cast<float>(static_cast<std::int32_t>(f)) ||
            (f == 0 && std::signbit(f)))
            return -1;
        return static_cast<std::int32_t>(f);
    };
    // Cost of `[` + one token per element + `]`, to compare with a 0310 array.
    std::size_t mixed = 2;
    bool anyDouble = false;
    double d = 0;
    for (std::size_t k = 0; k < v.floats.size(); ++k) {
        if (choice.needsDouble(k, d)) {
            anyDouble = true;
            mixed += 9;
        } else {
            std::int32_t i = smallInt(v.floats[k]);
            mixed += i < 0 ? 5 : i < 128 ? 2 : 3;
        }
    }
    const std::size_t n = v.floats.size();
    const int l = n < (1u << 8) ? 0 : n < (1u << 16) ? 1 : n < (1u << 24) ? 2 : 3;
    if (!bare && !anyDouble && 2 + static_cast<std::size_t>(l) + 4 * n <= mixed) {
        putCode(m_buf, 0310u + static_cast<unsigned>(l), n, l + 1);
        // The elements straight into the buffer, big-endian.
        char* out = m_buf.extend(4 * n);
        for (std::size_t k = 0; k < n; ++k) {
            std::uint32_t bits;
            std::memcpy(&bits, &v.floats[k], sizeof bits);
            if constexpr (std::endian::native == std::endian::little) bits = __builtin_bswap32(bits);
            std::memcpy(out + 4 * k, &bits, sizeof bits);
        }
        m_buf.commit(out + 4 * n);
        return;
    }
    if (!bare) m_buf.push_back('[');
    for (std::size_t k = 0; k < n; ++k) {
        std::int32_t i;
        if (anyDouble && choice.needsDouble(k, d))
            putDouble(d);
        else if ((i = smallInt(v.floats[k])) >= 0)
            putInt(i);
        else
            putFloat(v.floats[k]);
    }
    if (!bare) m_buf.push_back(']');
}

void BinaryEncoder::putValue(const Value& v, bool bare, bool floatContext) {
    switch (v.type) {
    case ValueType::Int: putInt(v.ints.empty() ? 0 : v.ints[0]); break;
    case ValueType::Float: putFloats(v, true, floatContext); break;
    case ValueType::String: putString(v.strings.empty() ? std::string_view() : v.strings[0]); break;
    case ValueType::IntArray:
        m_buf.push_back('[');
        for (std::int32_t i : v.ints) putInt(i);
        m_buf.push_back(']');
        break;
    case ValueType::FloatArray: putFloats(v, bare, floatContext); break;
    case ValueType::StringArray:
        m_buf.push_back('[');
        for (std::string_view s : v.strings) putString(s);
        m_buf.push_back(']');
        break;
    case ValueType::EmptyArray: m_buf.append("[]"); break;
    }
}

void BinaryEncoder::request(const Call& c) {
    const RequestInfo& info = c.info();
    if (c.id == RequestId::version) {
        // As catrib does: the version line stays readable ASCII.
        m_buf.append("version");
        for (const Value& v : c.args) {
            m_buf.push_back(' ');
            appendAsciiValue(m_buf, m_text, v, false);
        }
        m_buf.push_back('\n');
        maybeFlush();
        return;
    }
    // String definitions go before the request, never between its tokens.
    for (const Value& v : c.args)
        for (std::string_view s : v.strings) noteString(s);
    for (const Param& p : c.params) {
        noteString(p.token);
        for (std::string_view s : p.value.strings) noteString(s);
    }
    auto idx = static_cast<std::size_t>(c.id);
    if (m_requestCodes[idx] < 0) {
        if (m_nextRequestCode < 256) {
            m_requestCodes[idx] = static_cast<std::int16_t>(m_nextRequestCode++);
            m_buf.push_back(static_cast<char>(0314));
            m_buf.push_back(static_cast<char>(m_requestCodes[idx]));
            putRawString(info.name);
        }
    }
    if (m_requestCodes[idx] >= 0) {
        m_buf.push_back(static_cast<char>(0246));
        m_buf.push_back(static_cast<char>(m_requestCodes[idx]));
    } else {
        // More than 256 distinct requests: the name in ASCII (a space ends it).
        m_buf.append(info.name);
        m_buf.push_back(' ');
    }
    for (std::size_t i = 0; i < c.args.size(); ++i)
        putValue(c.args[i], bareFloats(c, i, c.args[i]), floatArgument(c, i));
    for (const Param& p : c.params) {
        putString(p.token);
        const bool declaredFloat = p.source != DeclSource::Unknown && p.source != DeclSource::Malformed &&
                                   p.spec.valueElement() == ValueType::Float;
        putValue(p.value, false, declaredFloat);
    }
    maybeFlush();
}

std::unique_ptr<Encoder> BinaryEncoder::clone(ByteSink& sink) const {
    auto e = std::make_unique<BinaryEncoder>(*this);
    e->rebind(sink);
    return e;
}

void BinaryEncoder::comment(const Comment& c) {
    m_buf.append(c.structure ? "##" : "#");
    m_buf.append(c.text);
    m_buf.push_back('\n');
    maybeFlush();
}

}  // namespace rib
