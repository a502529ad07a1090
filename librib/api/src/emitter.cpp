// SPDX-License-Identifier: Apache-2.0
// The typed API's one emitting function: parameter resolution and the Call.
#include "rib/api/emitter.hpp"

namespace rib::api {

Emitter::Emitter(RequestHandler& out) : m_out(out) {}

void Emitter::resolve(std::string_view token, Param& p) {
    auto it = m_cache.find(token);
    if (it == m_cache.end() || it->second.generation != m_generation) {
        Param q;
        m_declarations.resolve(token, q);
        std::size_t off = 0;
        if (q.name.data() >= token.data() && q.name.data() + q.name.size() <= token.data() + token.size())
            off = static_cast<std::size_t>(q.name.data() - token.data());
        else
            off = token.rfind(q.name);
        if (off == std::string_view::npos) off = 0;
        if (m_cache.size() > 4096) m_cache.clear();   // a generated stream of distinct tokens stays bounded
        const Resolved r{q.spec, q.source, static_cast<std::uint32_t>(off), static_cast<std::uint32_t>(q.name.size()),
                         m_generation};
        it = m_cache.insert_or_assign(std::string(token), r).first;
    }
    p.token = token;
    p.spec = it->second.spec;
    p.source = it->second.source;
    p.name = token.substr(it->second.nameOffset, it->second.nameSize);
}

namespace {
bool typed(DeclSource s) {
    return s == DeclSource::Inline || s == DeclSource::Declared || s == DeclSource::Predefined;
}
}  // namespace

void Emitter::emitRequest(RequestId id, std::span<const Value> args, Params params) {
    // A handler that emits from inside request() (a filter expanding a call) gets storage
    // of its own; the outer call's views stay intact.
    std::vector<Param> ownParams;
    std::vector<float> ownConverted;
    std::vector<Param>& ps = m_depth ? ownParams : m_params;
    std::vector<float>& converted = m_depth ? ownConverted : m_converted;
    ps.clear();
    converted.clear();
    std::size_t toConvert = 0;
    for (const Parameter& given : params) {
        Param& p = ps.emplace_back();
        resolve(given.token(), p);
        const ValueType elem = given.elementType();
        p.value.type = elem;
        if (elem == ValueType::IntArray && typed(p.source) && p.spec.valueElement() == ValueType::Float)
            toConvert += given.ints().size();
    }
    converted.resize(toConvert);
    std::size_t next = 0;
    std::size_t i = 0;
    for (const Parameter& given : params) {
        Param& p = ps[i++];
        switch (p.value.type) {
            case ValueType::IntArray:
                if (typed(p.source) && p.spec.valueElement() == ValueType::Float) {
                    const auto ints = given.ints();
                    for (std::size_t k = 0; k < ints.size(); ++k) converted[next + k] = static_cast<float>(ints[k]);
                    p.value.type = ValueType::FloatArray;
                    p.value.floats = std::span<const float>(converted.data() + next, ints.size());
                    next += ints.size();
                } else {
                    p.value.ints = given.ints();
                }
                break;
            case ValueType::FloatArray: p.value.floats = given.floats(); break;
            default: p.value.strings = given.strings(); break;
        }
    }
    // Stream state later requests depend on takes effect with the request, as in the parser.
    if (id == RequestId::Declare && args.size() == 2 && !args[0].strings.empty() && !args[1].strings.empty()) {
        if (auto spec = parseTypeSpec(args[1].strings[0])) {
            m_declarations.declare(args[0].strings[0], *spec, SourceRange());
            ++m_generation;
        }
    } else if (id == RequestId::ColorSamples && args.size() == 2) {
        const std::size_t k = args[0].floats.size();
        if (k > 0 && k % 3 == 0) m_colorSamples = static_cast<std::uint32_t>(k / 3);
    }
    Call c;
    c.id = id;
    c.args = args;
    c.params = ps;
    c.declarations = &m_declarations;
    ++m_depth;
    m_out.request(c);
    --m_depth;
}

void Emitter::comment(std::string_view text, bool structure) {
    Comment c;
    c.text = text;
    c.structure = structure;
    m_out.comment(c);
}

}  // namespace rib::api
