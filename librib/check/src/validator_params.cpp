// SPDX-License-Identifier: Apache-2.0
// The validator's parameter lists: duplicates, declarations (inline and Declare), undeclared
// parameters, element types and the value counts of non-primitive requests (facts §4).
#include <string>

#include "rib/declare.hpp"
#include "validator_impl.hpp"

namespace rib {

/// The index of the first parameter named like params[i], if it comes before i. Past a
/// few parameters the names are hashed: a request may carry 10^5 of them.
std::optional<std::size_t> Validator::Impl::earlierParam(const Call& c, std::size_t i) {
    const std::string_view name = c.params[i].name;
    const bool hashed = c.params.size() > 16;
    if (hashed && i == 0) paramIndex.clear();
    if (name.empty()) return std::nullopt;
    if (!hashed) {
        for (std::size_t j = 0; j < i; ++j)
            if (c.params[j].name == name) return j;
        return std::nullopt;
    }
    const auto [it, fresh] = paramIndex.emplace(name, i);
    return fresh ? std::nullopt : std::optional<std::size_t>(it->second);
}

void Validator::Impl::checkParams(const Call& c, const RequestInfo& info) {
    for (std::size_t i = 0; i < c.params.size(); ++i) {
        const Param& p = c.params[i];
        if (const auto j = earlierParam(c, i))
            report(DiagCode::DuplicateParameter, at(p, c),
                   "parameter " + messageQuoted(p.name) + " given twice; the last value wins",
                   {DiagnosticNote{at(c.params[*j], c), "first given here"}});
        switch (p.source) {
        case DeclSource::Malformed:
        case DeclSource::Unknown:
            if (auto f = declarationFinding(c, i)) report(f->code, f->range, std::move(f->message));
            continue;
        case DeclSource::Declared:
            if (auto it = declared.find(p.name); it != declared.end()) it->second.used = true;
            break;
        case DeclSource::Inline:
            if (auto it = declared.find(p.name); it != declared.end()) {
                const TypeSpec& g = it->second.spec;
                if (g.type != p.spec.type || g.arraySize != p.spec.arraySize)
                    report(DiagCode::InlineTypeMismatch, at(p, c),
                           "inline declaration " + messageQuoted(p.token) + " differs from the declared type " +
                               messageQuoted(toString(g)),
                           {DiagnosticNote{it->second.at, "declared here"}});
            }
            break;
        case DeclSource::Predefined: break;
        }
        if (p.value.type == ValueType::EmptyArray) continue;
        if (auto f = elementTypeFinding(c, i)) {
            report(f->code, f->range, std::move(f->message));
            continue;
        }
        if (info.category != Category::Geometry) checkPlainCount(c, p);
    }
    if (c.id == RequestId::Declare) checkDeclare(c);
    search.apply(c);
}

/// Non-primitive requests (shaders, options, attributes): one element per parameter.
void Validator::Impl::checkPlainCount(const Call& c, const Param& p) {
    if (p.spec.arraySize == 0 && p.spec.isArray) return;   // float[]: any length
    const std::size_t want = p.spec.componentsPerElement(state.colorSamples());
    const std::size_t have = p.value.size();
    if (want == 0 || have == want) return;
    report(have < want ? DiagCode::ValueCountShort : DiagCode::ValueCountLong,
           p.value.range.valid() ? p.value.range : at(p, c),
           "parameter " + messageQuoted(p.name) + " (" + toString(p.spec) + ") needs " + std::to_string(want) +
               " value" + (want == 1 ? "" : "s") + ", has " + std::to_string(have));
}

void Validator::Impl::checkDeclare(const Call& c) {
    if (c.args.size() < 2) return;
    const std::string_view name = str(c, 0), decl = str(c, 1);
    std::string why;
    const auto spec = parseTypeSpec(decl, &why);
    if (!spec) {
        report(DiagCode::MalformedDeclaration, at(c.args[1], c),
               "declaration " + messageQuoted(decl) + " of " + messageQuoted(name) + " does not parse" +
                   (why.empty() ? "" : ": " + why));
        return;
    }
    if (name.empty() || name.find_first_of(" \t") != std::string_view::npos) {
        // prman uses names with spaces ("enable lerp"); AQ rejects them. Not an error.
    }
    auto it = declared.find(name);
    if (it != declared.end()) {
        if (!sameType(it->second.spec, *spec))
            report(DiagCode::RedeclaredType, at(c.args[1], c),
                   messageQuoted(name) + " redeclared as " + messageQuoted(toString(*spec)) + ", was " +
                       messageQuoted(toString(it->second.spec)),
                   {DiagnosticNote{it->second.at, "previous declaration here"}});
        it->second.at = c.range;
        it->second.spec = *spec;
        return;
    }
    // Re-declaring a standard name with another class is common (\"vertex color Cs\");
    // only a different type or size changes how values are read.
    if (const TypeSpec* pre = DeclarationTable::predefined(name);
        pre && (pre->type != spec->type || pre->arraySize != spec->arraySize))
        report(DiagCode::RedeclaredType, at(c.args[1], c),
               "standard parameter " + messageQuoted(name) + " redeclared as " + messageQuoted(toString(*spec)) +
                   ", predefined as " + messageQuoted(toString(*pre)));
    declared.emplace(std::string(name), Declared{c.range, *spec, false});
}

bool Validator::Impl::sameType(const TypeSpec& a, const TypeSpec& b) {
    return a.type == b.type && a.storage == b.storage && a.arraySize == b.arraySize;
}

}  // namespace rib
