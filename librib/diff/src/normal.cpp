// SPDX-License-Identifier: Apache-2.0
// Normalised request keys: encoding a Call, decoding a key, hashing and comparing keys.
#include "normal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "rib/spelling.hpp"

namespace rib::diff::detail {

namespace {

template <class T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}
template <class T>
T get(const char*& p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
}

char elementKind(ValueType t) {
    switch (t) {
        case ValueType::Int:
        case ValueType::IntArray: return 'i';
        case ValueType::Float:
        case ValueType::FloatArray: return 'f';
        case ValueType::String:
        case ValueType::StringArray: return 's';
        case ValueType::EmptyArray: break;
    }
    return 'e';
}

void putValue(std::string& out, const Value& v, char kind) {
    // An empty value takes the kind its declaration expects ('e' when nothing says).
    if (v.size() != 0) kind = elementKind(v.type);
    out.push_back(kind);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
    if (!v.ints.empty()) out.append(reinterpret_cast<const char*>(v.ints.data()), v.ints.size_bytes());
    if (!v.floats.empty()) out.append(reinterpret_cast<const char*>(v.floats.data()), v.floats.size_bytes());
    for (std::string_view s : v.strings) {
        put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
        out.append(s);
    }
}

/// The resolved type of a parameter as text: the canonical spelling with the storage class
/// always written and `[1]` the same as no array, so `"Kd"` (predefined uniform float),
/// `"uniform float Kd"` and a Declare of either give one type.
std::string typeKey(const Param& p) {
    if (p.source == DeclSource::Unknown || p.source == DeclSource::Malformed) return "undeclared";
    TypeSpec t = p.spec;
    t.storageGiven = true;
    t.isArray = t.arraySize != 1;
    return toString(t);
}

bool ignored(const Call& call, const Options& options) {
    for (const IgnoreRule& r : options.ignore) {
        if (r.id != call.id) continue;
        if (r.firstArgument.empty()) return true;
        if (!call.args.empty() && call.args[0].isString() && call.args[0].size() == 1 &&
            call.args[0].asString() == r.firstArgument)
            return true;
    }
    return false;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t w) {
    h ^= w;
    h *= 0x9E3779B97F4A7C15ull;
    return h ^ (h >> 29);
}
std::uint64_t hashBytes(std::uint64_t h, const char* p, std::size_t n) {
    while (n >= 8) {
        std::uint64_t w;
        std::memcpy(&w, p, 8);
        h = mix(h, w);
        p += 8;
        n -= 8;
    }
    std::uint64_t w = 0;
    std::memcpy(&w, p, n);
    return mix(h, w ^ (static_cast<std::uint64_t>(n) << 56));
}

const char* skipValue(const char* p, ValueView& v) {
    v.kind = *p++;
    v.count = get<std::uint32_t>(p);
    v.data = p;
    if (v.kind == 's') {
        for (std::uint32_t i = 0; i < v.count; ++i) p += get<std::uint32_t>(p);
    } else {
        p += std::size_t{4} * v.count;
    }
    v.bytes = static_cast<std::size_t>(p - v.data);
    return p;
}

}  // namespace

std::string shortText(std::string_view s) {
    constexpr std::size_t kMax = 200;
    std::string out;
    if (s.size() <= kMax) {
        appendDisplayText(out, rib::quoted(s));
        return out;
    }
    // Cut at a character boundary, so the display text stays well-formed.
    std::size_t cut = kMax;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    appendDisplayText(out, rib::quoted(s.substr(0, cut)));
    out.pop_back();
    out += "...\" (" + std::to_string(s.size()) + " bytes)";
    return out;
}

std::string pathText(const PathNode* node) {
    std::vector<const PathNode*> chain;
    for (; node; node = node->parent.get()) chain.push_back(node);
    // A deep path keeps its outermost and innermost blocks, so one line stays short.
    constexpr std::size_t kOuter = 3, kInner = 4;
    std::string out;
    const bool cut = chain.size() > kOuter + kInner + 1;
    for (std::size_t pos = 0; pos < chain.size(); ++pos) {   // 0 = outermost
        if (cut && pos >= kOuter && pos < chain.size() - kInner) {
            if (pos == kOuter) out += " / ... (" + std::to_string(chain.size() - kOuter - kInner) + " blocks)";
            continue;
        }
        if (!out.empty()) out += " / ";
        out += chain[chain.size() - 1 - pos]->label;
    }
    return out;
}

bool encodeCall(const Call& call, const Options& options, std::string& key) {
    if (call.id == RequestId::Declare || call.id == RequestId::version || ignored(call, options)) return false;
    // One allocation: the key's size is known before it is written (meshes are megabytes).
    auto valueBytes = [](const Value& v) {
        std::size_t n = 5 + 4 * (v.ints.size() + v.floats.size());
        for (std::string_view str : v.strings) n += 4 + str.size();
        return n;
    };
    std::size_t size = 10;
    for (const Value& v : call.args) size += valueBytes(v);
    for (const Param& p : call.params) size += 8 + p.token.size() + 24 + valueBytes(p.value);
    key.reserve(key.size() + size);
    put<std::uint16_t>(key, static_cast<std::uint16_t>(call.id));
    put<std::uint32_t>(key, static_cast<std::uint32_t>(call.args.size()));
    for (const Value& v : call.args) putValue(key, v, 'e');
    std::vector<const Param*> params;
    params.reserve(call.params.size());
    std::vector<std::string> types;
    types.reserve(call.params.size());
    for (const Param& p : call.params) {
        params.push_back(&p);
        types.push_back(typeKey(p));
    }
    std::vector<std::size_t> order(params.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto nameOf = [&](std::size_t i) {
        const Param& p = *params[i];
        return p.source == DeclSource::Unknown || p.source == DeclSource::Malformed ? p.token : p.name;
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        const auto nx = nameOf(x), ny = nameOf(y);
        return nx != ny ? nx < ny : types[x] < types[y];
    });
    put<std::uint32_t>(key, static_cast<std::uint32_t>(params.size()));
    for (std::size_t i : order) {
        const std::string_view name = nameOf(i);
        put<std::uint32_t>(key, static_cast<std::uint32_t>(name.size()));
        key.append(name);
        put<std::uint32_t>(key, static_cast<std::uint32_t>(types[i].size()));
        key.append(types[i]);
        const Param& p = *params[i];
        char kind = 'e';
        if (p.source != DeclSource::Unknown && p.source != DeclSource::Malformed)
            kind = elementKind(p.spec.valueElement());
        putValue(key, p.value, kind);
    }
    return true;
}

std::int32_t ValueView::intAt(std::size_t i) const {
    std::int32_t v;
    std::memcpy(&v, data + 4 * i, 4);
    return v;
}
float ValueView::floatAt(std::size_t i) const {
    float v;
    std::memcpy(&v, data + 4 * i, 4);
    return v;
}
std::uint32_t ValueView::bitsAt(std::size_t i) const {
    std::uint32_t v;
    std::memcpy(&v, data + 4 * i, 4);
    return v;
}
std::vector<std::string_view> ValueView::strings() const {
    std::vector<std::string_view> out;
    const char* p = data;
    for (std::uint32_t i = 0; i < count; ++i) {
        const auto n = get<std::uint32_t>(p);
        out.emplace_back(p, n);
        p += n;
    }
    return out;
}

CallView decodeKey(std::string_view key) {
    CallView c;
    const char* p = key.data();
    c.id = static_cast<RequestId>(get<std::uint16_t>(p));
    const auto nargs = get<std::uint32_t>(p);
    c.args.resize(nargs);
    for (auto& a : c.args) p = skipValue(p, a);
    const auto nparams = get<std::uint32_t>(p);
    c.params.resize(nparams);
    for (auto& q : c.params) {
        auto n = get<std::uint32_t>(p);
        q.name = {p, n};
        p += n;
        n = get<std::uint32_t>(p);
        q.type = {p, n};
        p += n;
        p = skipValue(p, q.value);
    }
    return c;
}

std::uint64_t hashKey(std::string_view key, bool comment, bool exactFloats) {
    if (exactFloats || comment) return hashBytes(0x6A09E667F3BCC909ull, key.data(), key.size());
    // Hash everything but float payloads: walk the layout.
    const CallView c = decodeKey(key);
    std::uint64_t h = mix(0x6A09E667F3BCC909ull, static_cast<std::uint64_t>(c.id));
    auto value = [&](const ValueView& v) {
        h = mix(h, (static_cast<std::uint64_t>(static_cast<unsigned char>(v.kind)) << 32) | v.count);
        if (v.kind != 'f') h = hashBytes(h, v.data, v.bytes);
    };
    h = mix(h, c.args.size());
    for (const auto& a : c.args) value(a);
    h = mix(h, c.params.size());
    for (const auto& q : c.params) {
        h = hashBytes(h, q.name.data(), q.name.size());
        h = hashBytes(h, q.type.data(), q.type.size());
        value(q.value);
    }
    return h;
}

bool valuesEqual(const ValueView& a, const ValueView& b, const Tolerance& tol) {
    if (a.kind != b.kind || a.count != b.count || a.bytes != b.bytes) return false;
    if (a.kind != 'f' || tol.exact()) return std::memcmp(a.data, b.data, a.bytes) == 0;
    for (std::size_t i = 0; i < a.count; ++i)
        if (!tol.equal(a.floatAt(i), b.floatAt(i))) return false;
    return true;
}

bool keysEqual(const Event& a, const Event& b, const Tolerance& tol) {
    if (a.comment != b.comment) return false;
    if (a.comment || tol.exact()) return a.key == b.key;
    const CallView x = decodeKey(a.key), y = decodeKey(b.key);
    if (x.id != y.id || x.args.size() != y.args.size() || x.params.size() != y.params.size()) return false;
    for (std::size_t i = 0; i < x.args.size(); ++i)
        if (!valuesEqual(x.args[i], y.args[i], tol)) return false;
    for (std::size_t i = 0; i < x.params.size(); ++i) {
        const auto &p = x.params[i], &q = y.params[i];
        if (p.name != q.name || p.type != q.type || !valuesEqual(p.value, q.value, tol)) return false;
    }
    return true;
}

std::string blockLabel(const Call& call) {
    std::string label;
    switch (call.info().block) {
        case Block::Frame: label = "Frame"; break;
        case Block::World: label = "World"; break;
        case Block::Attribute: label = "Attribute"; break;
        case Block::Transform: label = "Transform"; break;
        case Block::Solid: label = "Solid"; break;
        case Block::Object: label = "Object"; break;
        case Block::Motion: label = "Motion"; break;
        case Block::Archive: label = "Archive"; break;
        case Block::If: label = "If"; break;
        case Block::Resource: label = "Resource"; break;
        case Block::Edit: label = "Edit"; break;
        case Block::EditWorld: label = "EditWorld"; break;
        case Block::EditAttribute: label = "EditAttribute"; break;
        case Block::None: label = std::string(call.name()); break;
    }
    // The block's name, handle or number, when its first argument is a scalar.
    if (!call.args.empty() && call.args[0].size() == 1 && !call.args[0].isArray()) {
        const Value& v = call.args[0];
        label += ' ';
        if (v.type == ValueType::Int) label += intText(v.asInt());
        else if (v.type == ValueType::Float) label += floatText(v.asFloat());
        else label += shortText(v.asString());
    }
    return label;
}

std::optional<std::string> identifierName(const Call& call) {
    if (call.id != RequestId::Attribute || call.args.empty() || !call.args[0].isString() ||
        call.args[0].size() != 1 || call.args[0].asString() != "identifier")
        return std::nullopt;
    const Param* p = call.param("name");
    if (!p || !p->value.isString() || p->value.size() != 1) return std::nullopt;
    return std::string(p->value.asString());
}

std::string spellValue(const ValueView& v) {
    if (v.count == 1) return spellElement(v, 0);
    std::string out = "[";
    const std::size_t shown = std::min<std::size_t>(v.count, 8);
    for (std::size_t i = 0; i < shown; ++i) {
        if (i) out += ' ';
        out += spellElement(v, i);
    }
    if (shown < v.count) out += " ... (" + std::to_string(v.count) + " values)";
    return out + "]";
}

std::string spellElement(const ValueView& v, std::size_t index) {
    switch (v.kind) {
        case 'i': return intText(v.intAt(index));
        case 'f': return floatText(v.floatAt(index));
        case 's': {
            return shortText(v.strings()[index]);
        }
        default: return "[]";
    }
}

}  // namespace rib::diff::detail
