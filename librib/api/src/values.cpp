// SPDX-License-Identifier: Apache-2.0
// The typed API's argument types and the conformance test of the typed reading structures.
#include "rib/api/values.hpp"

namespace rib::api {

Value Handle::value() const { return m_isName ? detail::stringValue(m_name) : detail::intValue(m_number); }

Handle Handle::from(const Value& v) {
    if (v.type == ValueType::String && !v.strings.empty()) return Handle(v.strings[0]);
    return Handle(v.ints.empty() ? 0 : v.ints[0]);
}

Value Basis::value() const {
    return m_isName ? detail::stringValue(m_name) : detail::arrayValue(std::span<const float>(m_matrix));
}

Basis Basis::from(const Value& v) {
    if (v.type == ValueType::String && !v.strings.empty()) return Basis(v.strings[0]);
    if (v.floats.size() == 16) return Basis(std::span<const float, 16>(v.floats.data(), 16));
    return Basis(std::string_view());
}

ValueType Parameter::elementType() const {
    switch (m_type) {
        case ValueType::Int:
        case ValueType::IntArray: return ValueType::IntArray;
        case ValueType::Float:
        case ValueType::FloatArray: return ValueType::FloatArray;
        default: return ValueType::StringArray;
    }
}

std::vector<Parameter> detail::parametersOf(ParamList params) {
    std::vector<Parameter> out;
    out.reserve(params.size());
    for (const Param& p : params) {
        switch (p.value.type) {
            case ValueType::Int:
            case ValueType::IntArray: out.emplace_back(p.token, p.value.ints); break;
            case ValueType::String:
            case ValueType::StringArray: out.emplace_back(p.token, p.value.strings); break;
            default: out.emplace_back(p.token, p.value.floats); break;
        }
    }
    return out;
}

namespace {
bool fits(const ArgSpec& a, const Value& v) {
    switch (a.kind) {
        case ArgKind::Int: return v.type == ValueType::Int && v.ints.size() == 1;
        case ArgKind::Float: return v.type == ValueType::Float && v.floats.size() == 1;
        case ArgKind::String: return v.type == ValueType::String && v.strings.size() == 1;
        case ArgKind::Handle:
            return (v.type == ValueType::Int && v.ints.size() == 1) ||
                   (v.type == ValueType::String && v.strings.size() == 1);
        case ArgKind::IntArray: return v.type == ValueType::IntArray || v.type == ValueType::EmptyArray;
        case ArgKind::FloatArray:
        case ArgKind::Color: return v.type == ValueType::FloatArray || v.type == ValueType::EmptyArray;
        case ArgKind::StringArray: return v.type == ValueType::StringArray || v.type == ValueType::EmptyArray;
        case ArgKind::Floats:
        case ArgKind::Matrix:
        case ArgKind::Bound: return v.type == ValueType::FloatArray && v.floats.size() == a.count;
        case ArgKind::Basis:
            return (v.type == ValueType::String && v.strings.size() == 1) ||
                   (v.type == ValueType::FloatArray && v.floats.size() == 16);
    }
    return false;
}
}  // namespace

bool conforms(const Call& c) {
    const RequestInfo& info = c.info();
    if (c.args.size() != info.minArgs && c.args.size() != info.args.size()) return false;
    for (std::size_t i = 0; i < c.args.size(); ++i)
        if (!fits(info.args[i], c.args[i])) return false;
    return true;
}

}  // namespace rib::api
