// SPDX-License-Identifier: Apache-2.0
// Binding a request's raw values to its signature (Appendix A) and its parameter list (§5).
#include "binder.hpp"

#include <algorithm>

#include "rib/spelling.hpp"

namespace rib::detail {

void Binder::reset() {
    m_open = false;
    m_errored = false;
    m_inArray = false;
    m_raws.clear();
    m_floats.clear();
    m_spellings.clear();
    m_ints.clear();
    m_strs.clear();
}

NumberSpelling Binder::tokenSpelling(const Token& t) {
    // Binary floats and integers are the float exactly; binary fixed point and doubles are
    // read from their bytes. ASCII numbers come here one at a time only outside number runs
    // (scalars, the ends of windows): where their text is.
    if (!t.binary) return NumberSpelling::text(t.begin, t.end - t.begin);
    if (t.kind == TokenKind::Integer || t.binaryCode == 0244) return NumberSpelling::exact();
    return NumberSpelling::unknown();
}

void Binder::start(const Token& name, FileId file) {
    reset();
    m_open = true;
    m_request = name.request;
    m_file = file;
    m_nameRange = name.range(file);
}

void Binder::startUnknown() {
    reset();
    m_open = true;
    m_errored = true;
}

void Binder::error(DiagCode code, const SourceRange& r, std::string msg) {
    m_errored = true;
    m_report(code, r, std::move(msg));
}

void Binder::add(const Token& t, const Lexer& lexer, FileId file) {
    switch (t.kind) {
        case TokenKind::Integer:
            if (m_inArray) {
                if (m_cur.kind == RawKind::StringArray) {
                    error(DiagCode::MixedArray, t.range(file), "array mixes strings and numbers");
                    return;
                }
                pushFloat(t);
                if (m_cur.kind != RawKind::FloatArray) {
                    m_ints.push_back(t.i);
                    m_cur.kind = RawKind::IntArray;
                }
                ++m_cur.count;
                m_cur.overflow |= t.overflow;
                m_cur.binaryReal |= false;
            } else {
                Raw r;
                r.kind = RawKind::Int;
                r.overflow = t.overflow;
                r.numFirst = static_cast<std::uint32_t>(m_floats.size());
                r.intFirst = static_cast<std::uint32_t>(m_ints.size());
                r.count = 1;
                r.range = t.range(file);
                pushFloat(t);
                m_ints.push_back(t.i);
                m_raws.push_back(r);
            }
            return;
        case TokenKind::Real:
            if (t.overflow && !t.binary)
                m_report(DiagCode::NumberOutOfRange, t.range(file),
                         messageQuoted(lexer.text(t)) + " is beyond the range of a 32-bit float");
            if (m_inArray) {
                if (m_cur.kind == RawKind::StringArray) {
                    error(DiagCode::MixedArray, t.range(file), "array mixes strings and numbers");
                    return;
                }
                if (m_cur.kind != RawKind::FloatArray) {
                    m_ints.resize(m_cur.intFirst);
                    m_cur.kind = RawKind::FloatArray;
                }
                pushFloat(t);
                ++m_cur.count;
                m_cur.binaryReal |= t.fixedPoint;
            } else {
                Raw r;
                r.kind = RawKind::Real;
                r.binaryReal = t.fixedPoint;
                r.numFirst = static_cast<std::uint32_t>(m_floats.size());
                r.intFirst = static_cast<std::uint32_t>(m_ints.size());
                r.count = 1;
                r.range = t.range(file);
                pushFloat(t);
                m_raws.push_back(r);
            }
            return;
        case TokenKind::String:
            if (m_inArray) {
                if (m_cur.kind == RawKind::IntArray || m_cur.kind == RawKind::FloatArray) {
                    error(DiagCode::MixedArray, t.range(file), "array mixes numbers and strings");
                    return;
                }
                m_cur.kind = RawKind::StringArray;
                ++m_cur.count;
            } else {
                Raw r;
                r.kind = RawKind::String;
                r.strFirst = static_cast<std::uint32_t>(m_strs.size());
                r.count = 1;
                r.range = t.range(file);
                m_raws.push_back(r);
            }
            m_strs.push_back({t.store, t.valueSize, t.valueBegin});
            return;
        case TokenKind::ArrayBegin:
            if (m_inArray) {
                error(DiagCode::NestedArray, t.range(file), "arrays cannot be nested");
                return;
            }
            m_inArray = true;
            m_cur = Raw{};
            m_cur.kind = RawKind::EmptyArray;
            m_cur.numFirst = static_cast<std::uint32_t>(m_floats.size());
            m_cur.intFirst = static_cast<std::uint32_t>(m_ints.size());
            m_cur.strFirst = static_cast<std::uint32_t>(m_strs.size());
            m_cur.range = t.range(file);
            return;
        case TokenKind::ArrayEnd:
            if (!m_inArray) {
                error(DiagCode::UnbalancedBracket, t.range(file), "']' without a matching '['");
                return;
            }
            m_inArray = false;
            m_cur.range.end = t.end;
            m_raws.push_back(m_cur);
            return;
        case TokenKind::FloatArray: {
            if (m_inArray) {
                error(DiagCode::NestedArray, t.range(file), "a binary float array inside '[' ']' nests arrays");
                return;
            }
            Raw r;
            r.kind = RawKind::FloatArray;
            r.binaryReal = true;
            r.floatArrayToken = true;
            r.numFirst = static_cast<std::uint32_t>(m_floats.size());
            r.intFirst = static_cast<std::uint32_t>(m_ints.size());
            r.count = t.valueSize;
            r.range = t.range(file);
            lexer.appendFloatArray(t, m_floats);
            if (m_keepSpellings) m_spellings.resize(m_floats.size());   // kept in step, never read
            m_raws.push_back(r);
            return;
        }
        default: return;
    }
}

void Binder::bulk(Lexer& lexer) {
    if (!m_inArray || m_errored || m_cur.kind == RawKind::StringArray) return;
    const bool intsActive = m_cur.kind != RawKind::FloatArray;
    const Lexer::NumberRun run = m_keepSpellings ? lexer.numberRun(m_floats, m_ints, intsActive, m_spellings)
                                                 : lexer.numberRun(m_floats, m_ints, intsActive);
    if (run.count == 0) return;
    m_cur.count += run.count;
    m_cur.binaryReal |= run.binaryReal;
    if (run.real || m_cur.kind == RawKind::FloatArray) {
        m_ints.resize(m_cur.intFirst);
        m_cur.kind = RawKind::FloatArray;
    } else {
        m_cur.kind = RawKind::IntArray;
    }
}

namespace {

const char* rawName(RawKind k) {
    switch (k) {
        case RawKind::Int: return "an integer";
        case RawKind::Real: return "a real";
        case RawKind::String: return "a string";
        case RawKind::IntArray: return "an integer array";
        case RawKind::FloatArray: return "a float array";
        case RawKind::StringArray: return "a string array";
        case RawKind::EmptyArray: return "an empty array";
    }
    return "?";
}

const char* kindName(ArgKind k) {
    switch (k) {
        case ArgKind::Int: return "an integer";
        case ArgKind::Float: return "a float";
        case ArgKind::String: return "a string";
        case ArgKind::Handle: return "a handle (integer or string)";
        case ArgKind::IntArray: return "an integer array";
        case ArgKind::FloatArray: return "a float array";
        case ArgKind::StringArray: return "a string array";
        case ArgKind::Floats: return "floats";
        case ArgKind::Matrix: return "a matrix (16 floats)";
        case ArgKind::Bound: return "a bound (6 floats)";
        case ArgKind::Basis: return "a basis name or 16 floats";
        case ArgKind::Color: return "a color";
    }
    return "?";
}

}  // namespace

std::string Binder::expectation(const RequestInfo& info) const {
    if (info.signature.empty()) return messageQuoted(info.name) + " takes no arguments";
    return messageQuoted(info.name) + " expects " + std::string(info.signature);
}

Value Binder::scalarValue(const Raw& x, ValueType type) const {
    Value v;
    v.type = type;
    v.range = x.range;
    switch (type) {
        case ValueType::Int:
        case ValueType::IntArray: v.ints = {m_ints.data() + x.intFirst, x.count}; break;
        case ValueType::Float:
        case ValueType::FloatArray:
            v.floats = {m_floats.data() + x.numFirst, x.count};
            v.spellings = spellingsOf(x, x.count);
            break;
        case ValueType::String:
        case ValueType::StringArray: v.strings = {m_views.data() + x.strFirst, x.count}; break;
        case ValueType::EmptyArray: break;
    }
    return v;
}

bool Binder::integralInts(const Raw& x, Value& out) {
    if (x.kind != RawKind::Real && x.kind != RawKind::FloatArray) return false;
    for (std::uint32_t k = 0; k < x.count; ++k) {
        const float f = m_floats[x.numFirst + k];
        if (!(f >= -2147483648.0f && f < 2147483648.0f) || f != static_cast<float>(static_cast<std::int32_t>(f)))
            return false;
    }
    const std::size_t first = m_conv.size();
    for (std::uint32_t k = 0; k < x.count; ++k) m_conv.push_back(static_cast<std::int32_t>(m_floats[x.numFirst + k]));
    out = Value{};
    out.type = x.kind == RawKind::Real ? ValueType::Int : ValueType::IntArray;
    out.range = x.range;
    out.ints = {m_conv.data() + first, x.count};
    m_report(DiagCode::RealForInteger, x.range, "an integer is required; the integral real is accepted as an integer");
    return true;
}

bool Binder::tailStarts(const ArgSpec& spec, const Raw& x) const {
    switch (spec.kind) {
        case ArgKind::StringArray: return x.kind == RawKind::StringArray || x.kind == RawKind::EmptyArray;
        case ArgKind::IntArray: return x.kind == RawKind::IntArray || x.kind == RawKind::EmptyArray;
        case ArgKind::FloatArray:
            return x.kind == RawKind::IntArray || x.kind == RawKind::FloatArray || x.kind == RawKind::EmptyArray;
        case ArgKind::String: return false;   // a bare string begins the parameter list
        default: return x.numeric();
    }
}

bool Binder::bindArg(const RequestInfo& info, const ArgSpec& spec, std::size_t& r) {
    const Raw& x = m_raws[r];
    const bool one = !x.scalar() && x.count == 1;   // `[v]` where a single value is expected
    auto typeError = [&]() {
        if (x.binaryReal && (spec.kind == ArgKind::Int || spec.kind == ArgKind::IntArray))
            error(DiagCode::BinaryFixedPointInteger, x.range,
                  std::string(info.name) + ": a binary real where an integer is required");
        else
            error(DiagCode::ArgumentType, x.range,
                  std::string(info.name) + ": expected " + kindName(spec.kind) + ", found " + rawName(x.kind) +
                      " (" + std::string(info.signature) + ")");
        return false;
    };
    auto integral = [&](ValueType type) {
        Value v;
        if (!integralInts(x, v)) return false;
        v.type = type;
        if (type == ValueType::Int && v.ints.size() != 1) return false;
        m_values.push_back(v);
        ++r;
        return true;
    };
    auto overflowWarning = [&]() {
        if (x.overflow)
            m_report(DiagCode::IntegerOverflow, x.range, "integer does not fit in 32 bits; it wraps around");
    };
    switch (spec.kind) {
        case ArgKind::Int:
            if (x.kind == RawKind::Int || (x.kind == RawKind::IntArray && one)) {
                overflowWarning();
                m_values.push_back(scalarValue(x, ValueType::Int));
                m_values.back().ints = m_values.back().ints.first(1);
                ++r;
                return true;
            }
            if ((x.kind == RawKind::Real || (x.kind == RawKind::FloatArray && one)) && integral(ValueType::Int)) return true;
            return typeError();
        case ArgKind::Float:
            if (x.kind == RawKind::Int || x.kind == RawKind::Real || (x.numeric() && one)) {
                m_values.push_back(scalarValue(x, ValueType::Float));
                ++r;
                return true;
            }
            return typeError();
        case ArgKind::String:
            if (x.kind == RawKind::String || (x.kind == RawKind::StringArray && one)) {
                m_values.push_back(scalarValue(x, ValueType::String));
                ++r;
                return true;
            }
            return typeError();
        case ArgKind::Handle:
            if (x.kind == RawKind::Int || (x.kind == RawKind::IntArray && one)) {
                overflowWarning();
                m_values.push_back(scalarValue(x, ValueType::Int));
                ++r;
                return true;
            }
            if (x.kind == RawKind::String || (x.kind == RawKind::StringArray && one)) {
                m_values.push_back(scalarValue(x, ValueType::String));
                ++r;
                return true;
            }
            if ((x.kind == RawKind::Real || (x.kind == RawKind::FloatArray && one)) && integral(ValueType::Int)) return true;
            return typeError();
        case ArgKind::IntArray:
            if (x.kind == RawKind::IntArray || x.kind == RawKind::Int || x.kind == RawKind::EmptyArray) {
                overflowWarning();
                Value v = scalarValue(x, ValueType::IntArray);
                if (x.kind == RawKind::EmptyArray) v.ints = {};
                m_values.push_back(v);
                ++r;
                return true;
            }
            if (integral(ValueType::IntArray)) return true;
            return typeError();
        case ArgKind::FloatArray:
            if (x.numeric() || x.kind == RawKind::EmptyArray) {
                Value v = scalarValue(x, ValueType::FloatArray);
                if (x.kind == RawKind::EmptyArray) {
                    v.floats = {};
                    v.spellings = {};
                }
                m_values.push_back(v);
                ++r;
                return true;
            }
            return typeError();
        case ArgKind::StringArray:
            if (x.kind == RawKind::StringArray || x.kind == RawKind::String || x.kind == RawKind::EmptyArray) {
                Value v = scalarValue(x, ValueType::StringArray);
                if (x.kind == RawKind::EmptyArray) v.strings = {};
                m_values.push_back(v);
                ++r;
                return true;
            }
            return typeError();
        case ArgKind::Basis:
            if (x.kind == RawKind::String || (x.kind == RawKind::StringArray && one)) {
                m_values.push_back(scalarValue(x, ValueType::String));
                ++r;
                return true;
            }
            [[fallthrough]];
        case ArgKind::Floats:
        case ArgKind::Matrix:
        case ArgKind::Bound:
        case ArgKind::Color: {
            std::uint32_t n = spec.count;
            if (spec.kind == ArgKind::Color) n = m_colorSamples;
            if (spec.kind == ArgKind::Matrix || spec.kind == ArgKind::Basis) n = 16;
            if (spec.kind == ArgKind::Bound) n = 6;
            if (x.kind == RawKind::IntArray || x.kind == RawKind::FloatArray || x.kind == RawKind::EmptyArray) {
                if (x.count != n) {
                    error(DiagCode::ArgumentCount, x.range,
                          std::string(info.name) + ": expected " + std::to_string(n) + " floats, found an array of " +
                              std::to_string(x.count));
                    return false;
                }
                Value v = scalarValue(x, ValueType::FloatArray);
                m_values.push_back(v);
                ++r;
                return true;
            }
            if (x.kind == RawKind::Int || x.kind == RawKind::Real) {
                std::size_t k = r;
                while (k < m_raws.size() && k - r < n &&
                       (m_raws[k].kind == RawKind::Int || m_raws[k].kind == RawKind::Real))
                    ++k;
                if (k - r != n) {
                    error(DiagCode::ArgumentCount, k < m_raws.size() ? m_raws[k].range : x.range,
                          std::string(info.name) + ": expected " + std::to_string(n) + " floats, found " +
                              std::to_string(k - r));
                    return false;
                }
                Value v;
                v.type = ValueType::FloatArray;
                v.range = SourceRange::join(x.range, m_raws[k - 1].range);
                v.floats = {m_floats.data() + x.numFirst, n};
                v.spellings = spellingsOf(x, n);
                m_values.push_back(v);
                r = k;
                return true;
            }
            return typeError();
        }
    }
    return typeError();
}

bool Binder::bindParam(std::size_t r) {
    const Raw& name = m_raws[r];
    const Raw& x = m_raws[r + 1];
    Param p;
    p.token = m_views[name.strFirst];
    p.tokenRange = name.range;
    // Resolve through the cache.
    auto it = m_cache.find(p.token);
    if (it == m_cache.end() || it->second.generation != m_generation) {
        Param q;
        m_decls.resolve(p.token, q);
        std::size_t off = 0;
        if (q.name.data() >= p.token.data() && q.name.data() + q.name.size() <= p.token.data() + p.token.size())
            off = static_cast<std::size_t>(q.name.data() - p.token.data());
        else
            off = p.token.rfind(q.name);
        if (off == std::string_view::npos) off = 0;
        if (m_cache.size() > 4096) m_cache.clear();
        Cached c{q.spec, q.source, static_cast<std::uint32_t>(off), static_cast<std::uint32_t>(q.name.size()),
                 m_generation};
        it = m_cache.insert_or_assign(std::string(p.token), c).first;
    }
    const Cached& c = it->second;
    p.spec = c.spec;
    p.source = c.source;
    p.name = p.token.substr(c.nameOffset, c.nameSize);
    const bool typed = c.source == DeclSource::Inline || c.source == DeclSource::Declared ||
                       c.source == DeclSource::Predefined;
    const ValueType elem = typed ? c.spec.valueElement() : ValueType::EmptyArray;
    switch (x.kind) {
        case RawKind::Int:
        case RawKind::IntArray:
            if (elem == ValueType::Float) {
                p.value = scalarValue(x, ValueType::FloatArray);
            } else {
                if (x.overflow && elem == ValueType::Int)
                    m_report(DiagCode::IntegerOverflow, x.range, "integer does not fit in 32 bits; it wraps around");
                p.value = scalarValue(x, ValueType::IntArray);
            }
            break;
        case RawKind::Real:
        case RawKind::FloatArray:
            if (elem == ValueType::Int && integralInts(x, p.value)) {
                p.value.type = ValueType::IntArray;
                break;
            }
            p.value = scalarValue(x, ValueType::FloatArray);
            break;
        case RawKind::String:
        case RawKind::StringArray: p.value = scalarValue(x, ValueType::StringArray); break;
        case RawKind::EmptyArray:
            p.value = Value{};
            p.value.range = x.range;
            p.value.type = elem == ValueType::Int      ? ValueType::IntArray
                           : elem == ValueType::Float  ? ValueType::FloatArray
                           : elem == ValueType::String ? ValueType::StringArray
                                                       : ValueType::EmptyArray;
            break;
    }
    m_params.push_back(p);
    return true;
}

const Call* Binder::bind(const Lexer& lexer, const SourceManager& sources) {
    const RequestInfo& info = requestInfo(m_request);
    m_values.clear();
    m_params.clear();
    m_views.resize(m_strs.size());
    m_conv.clear();
    m_conv.reserve(m_floats.size());
    const std::string& scratch = lexer.scratch();
    for (std::size_t k = 0; k < m_strs.size(); ++k) {
        const StrRef& s = m_strs[k];
        m_views[k] = s.store == StringStore::Scratch
                         ? std::string_view(scratch).substr(static_cast<std::size_t>(s.begin), s.size)
                         : lexer.bytes(s.begin, s.begin + s.size);
    }
    std::size_t r = 0;
    const std::size_t n = m_raws.size();
    for (std::size_t a = 0; a < info.args.size(); ++a) {
        const ArgSpec& spec = info.args[a];
        const bool tailHead = spec.optional && (a == 0 || !info.args[a - 1].optional);
        if (tailHead && (r >= n || !tailStarts(spec, m_raws[r]))) break;
        if (r >= n || (m_raws[r].kind == RawKind::String && spec.kind != ArgKind::String &&
                       spec.kind != ArgKind::Handle && spec.kind != ArgKind::StringArray &&
                       spec.kind != ArgKind::Basis && info.params != ParamListKind::No)) {
            // Missing positional arguments (a bare string here starts the parameter list).
            error(DiagCode::ArgumentCount, r < n ? m_raws[r].range : m_nameRange,
                  expectation(info) + ", but " +
                      (r == 0 ? std::string("none were given") : "only " + std::to_string(a) + " were given"));
            return nullptr;
        }
        if (!bindArg(info, spec, r)) return nullptr;
    }
    if (r < n && (info.params == ParamListKind::No || m_raws[r].kind != RawKind::String)) {
        error(DiagCode::ArgumentCount, m_raws[r].range,
              expectation(info) + "; found an extra argument (" + rawName(m_raws[r].kind) + ")");
        return nullptr;
    }
    for (; r < n; r += 2) {
        if (m_raws[r].kind != RawKind::String) {
            error(DiagCode::ParameterSyntax, m_raws[r].range,
                  std::string(info.name) + ": expected a parameter name string, found " + rawName(m_raws[r].kind));
            return nullptr;
        }
        if (r + 1 >= n) {
            error(DiagCode::ParameterSyntax, m_raws[r].range,
                  std::string(info.name) + ": parameter \"" + std::string(m_views[m_raws[r].strFirst]) +
                      "\" has no value");
            return nullptr;
        }
        bindParam(r);
    }
    m_call.id = m_request;
    m_call.nameRange = m_nameRange;
    m_call.range = m_nameRange;
    if (!m_raws.empty()) m_call.range.end = std::max(m_call.range.end, m_raws.back().range.end);
    m_call.args = m_values;
    m_call.params = m_params;
    m_call.sources = &sources;
    m_call.declarations = &m_decls;
    // Stream state that later requests depend on.
    if (m_request == RequestId::Declare && m_values.size() == 2) {
        if (auto spec = parseTypeSpec(m_values[1].asString())) {
            m_decls.declare(m_values[0].asString(), *spec, m_call.range);
            ++m_generation;
        }
    } else if (m_request == RequestId::ColorSamples && m_values.size() == 2) {
        const std::size_t k = m_values[0].floats.size();
        if (k > 0 && k % 3 == 0) m_colorSamples = static_cast<std::uint32_t>(k / 3);
    }
    return &m_call;
}

}  // namespace rib::detail
