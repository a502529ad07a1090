// SPDX-License-Identifier: Apache-2.0
// Value types, declaration parsing (§5.1) and their printed forms.
#include <charconv>
#include <ostream>
#include <string>
#include <vector>

#include "rib/value.hpp"

namespace rib {

std::string_view toString(ValueType t) {
    switch (t) {
        case ValueType::Int: return "integer";
        case ValueType::Float: return "float";
        case ValueType::String: return "string";
        case ValueType::IntArray: return "integer array";
        case ValueType::FloatArray: return "float array";
        case ValueType::StringArray: return "string array";
        case ValueType::EmptyArray: return "empty array";
    }
    return "?";
}

std::string_view toString(StorageClass c) {
    switch (c) {
        case StorageClass::Constant: return "constant";
        case StorageClass::Uniform: return "uniform";
        case StorageClass::Varying: return "varying";
        case StorageClass::Vertex: return "vertex";
        case StorageClass::FaceVarying: return "facevarying";
        case StorageClass::FaceVertex: return "facevertex";
    }
    return "?";
}

std::string_view toString(BaseType t) {
    switch (t) {
        case BaseType::Float: return "float";
        case BaseType::Integer: return "int";
        case BaseType::String: return "string";
        case BaseType::Point: return "point";
        case BaseType::Vector: return "vector";
        case BaseType::Normal: return "normal";
        case BaseType::Color: return "color";
        case BaseType::HPoint: return "hpoint";
        case BaseType::Matrix: return "matrix";
        case BaseType::MPoint: return "mpoint";
        case BaseType::Bool: return "bool";
        case BaseType::Double: return "double";
        case BaseType::Struct: return "struct";
        case BaseType::Bxdf: return "bxdf";
        case BaseType::Pattern: return "pattern";
        case BaseType::LightFilter: return "lightfilter";
        case BaseType::SampleFilter: return "samplefilter";
        case BaseType::DisplayFilter: return "displayfilter";
        case BaseType::Integrator: return "integrator";
        case BaseType::Projection: return "projection";
    }
    return "?";
}

std::string_view toString(DeclSource s) {
    switch (s) {
        case DeclSource::Inline: return "inline";
        case DeclSource::Declared: return "declared";
        case DeclSource::Predefined: return "predefined";
        case DeclSource::Unknown: return "unknown";
        case DeclSource::Malformed: return "malformed";
    }
    return "?";
}

ValueType TypeSpec::valueElement() const {
    if (reference) return ValueType::String;   // "handle:output" connections
    switch (type) {
        case BaseType::Integer:
        case BaseType::Bool: return ValueType::Int;
        case BaseType::String:
        case BaseType::Struct: return ValueType::String;
        default: return ValueType::Float;
    }
}

std::uint64_t TypeSpec::componentsPerElement(std::uint32_t colorSamples) const {
    std::uint64_t per = 1;
    if (!reference) {
        switch (type) {
            case BaseType::Point:
            case BaseType::Vector:
            case BaseType::Normal: per = 3; break;
            case BaseType::Color: per = colorSamples; break;
            case BaseType::HPoint: per = 4; break;
            case BaseType::Matrix:
            case BaseType::MPoint: per = 16; break;
            default: per = 1; break;
        }
    }
    return per * (arraySize == 0 ? 1u : arraySize);   // < 2^32 · 2^32: cannot wrap
}

std::string toString(const TypeSpec& t) {
    std::string s;
    if (t.storageGiven) {
        s += toString(t.storage);
        s += ' ';
    }
    if (t.reference) s += "reference ";
    s += toString(t.type);
    if (t.isArray) {
        s += '[';
        if (t.arraySize) s += std::to_string(t.arraySize);
        s += ']';
    }
    return s;
}

std::ostream& operator<<(std::ostream& os, const TypeSpec& t) { return os << toString(t); }

namespace {

// Words of a declaration; '[' and ']' are separate sub-tokens (so "float[2]" == "float [ 2 ]").
std::vector<std::string_view> declarationWords(std::string_view text) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < text.size()) {
        const char c = text[i];
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') { ++i; continue; }
        if (c == '[' || c == ']') { words.push_back(text.substr(i, 1)); ++i; continue; }
        std::size_t j = i;
        while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\n' &&
               text[j] != '\r' && text[j] != '[' && text[j] != ']')
            ++j;
        words.push_back(text.substr(i, j - i));
        i = j;
    }
    return words;
}

std::optional<StorageClass> storageKeyword(std::string_view w) {
    if (w == "constant") return StorageClass::Constant;
    if (w == "uniform") return StorageClass::Uniform;
    if (w == "varying") return StorageClass::Varying;
    if (w == "vertex") return StorageClass::Vertex;
    if (w == "facevarying") return StorageClass::FaceVarying;
    if (w == "facevertex") return StorageClass::FaceVertex;
    return std::nullopt;
}

std::optional<BaseType> typeKeyword(std::string_view w) {
    if (w == "float") return BaseType::Float;
    if (w == "integer" || w == "int") return BaseType::Integer;
    if (w == "string") return BaseType::String;
    if (w == "point") return BaseType::Point;
    if (w == "vector") return BaseType::Vector;
    if (w == "normal") return BaseType::Normal;
    if (w == "color") return BaseType::Color;
    if (w == "hpoint" || w == "htpoint") return BaseType::HPoint;
    if (w == "matrix") return BaseType::Matrix;
    if (w == "mpoint") return BaseType::MPoint;
    if (w == "bool") return BaseType::Bool;
    if (w == "double") return BaseType::Double;
    if (w == "struct") return BaseType::Struct;
    // RIS node types (docs/renderman-vocabulary.md).
    if (w == "bxdf") return BaseType::Bxdf;
    if (w == "pattern") return BaseType::Pattern;
    if (w == "lightfilter") return BaseType::LightFilter;
    if (w == "samplefilter") return BaseType::SampleFilter;
    if (w == "displayfilter") return BaseType::DisplayFilter;
    if (w == "integrator") return BaseType::Integrator;
    if (w == "projection") return BaseType::Projection;
    return std::nullopt;
}

bool isKeyword(std::string_view w) {
    return storageKeyword(w) || typeKeyword(w) || w == "reference";
}

// Parses words[0..n) as [class] [reference] type ['[' [n] ']']. Returns the number of words
// consumed, or 0 with `why` set.
std::size_t parseSpecWords(const std::vector<std::string_view>& words, std::size_t n, TypeSpec& spec,
                           std::string* why) {
    std::size_t i = 0;
    if (i < n) {
        if (auto sc = storageKeyword(words[i])) {
            spec.storage = *sc;
            spec.storageGiven = true;
            ++i;
        }
    }
    if (i < n && words[i] == "reference") {
        spec.reference = true;
        ++i;
    }
    if (i >= n) {
        if (why) *why = "type expected";
        return 0;
    }
    auto bt = typeKeyword(words[i]);
    if (!bt) {
        if (why) *why = "unknown type '" + std::string(words[i]) + "'";
        return 0;
    }
    if (isNodeType(*bt) && !spec.reference) {
        // A node is named by its handle: prman's connection syntax is the only form.
        if (why) *why = "'" + std::string(words[i]) + "' is a RIS node type; write 'reference " + std::string(words[i]) + "'";
        return 0;
    }
    spec.type = *bt;
    ++i;
    if (i < n && words[i] == "[") {
        spec.isArray = true;
        ++i;
        if (i < n && words[i] != "]") {
            std::uint32_t size = 0;
            auto [p, ec] = std::from_chars(words[i].data(), words[i].data() + words[i].size(), size);
            if (ec != std::errc() || p != words[i].data() + words[i].size() || size == 0) {
                if (why) *why = "array size must be a positive integer, not '" + std::string(words[i]) + "'";
                return 0;
            }
            spec.arraySize = size;
            ++i;
        } else {
            spec.arraySize = 0;   // "type[]": size given by the values
        }
        if (i >= n || words[i] != "]") {
            if (why) *why = "missing ']' in array size";
            return 0;
        }
        ++i;
    }
    return i;
}

}  // namespace

std::optional<TypeSpec> parseTypeSpec(std::string_view text, std::string* why) {
    const auto words = declarationWords(text);
    if (words.empty()) {
        if (why) *why = "empty declaration";
        return std::nullopt;
    }
    TypeSpec spec;
    const std::size_t used = parseSpecWords(words, words.size(), spec, why);
    if (used == 0) return std::nullopt;
    if (used != words.size()) {
        if (why) *why = "unexpected '" + std::string(words[used]) + "' after the type";
        return std::nullopt;
    }
    return spec;
}

std::optional<InlineDecl> parseInlineDeclaration(std::string_view token, bool* malformed,
                                                 std::string* why) {
    if (malformed) *malformed = false;
    const auto words = declarationWords(token);
    // A single word is a plain name; several words starting with a non-keyword are a name
    // with spaces (prman's `"enable lerp"`), also looked up as is.
    if (words.size() < 2 || !isKeyword(words[0])) return std::nullopt;
    TypeSpec spec;
    const std::size_t used = parseSpecWords(words, words.size() - 1, spec, why);
    if (used == 0 || used != words.size() - 1 || words.back() == "]" || words.back() == "[") {
        if (used != 0 && used != words.size() - 1 && why)
            *why = "unexpected '" + std::string(words[used]) + "' before the name";
        if (malformed) *malformed = true;
        return std::nullopt;
    }
    return InlineDecl{spec, words.back()};
}

namespace {
void printFloat(std::ostream& os, float f) {
    char buf[32];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, f);
    os.write(buf, p - buf);
}
}  // namespace

std::ostream& operator<<(std::ostream& os, const Value& v) {
    const bool bracket = v.isArray();
    if (bracket) os << '[';
    bool first = true;
    auto sep = [&] {
        if (!first) os << ' ';
        first = false;
    };
    for (std::int32_t i : v.ints) { sep(); os << i; }
    for (float f : v.floats) { sep(); printFloat(os, f); }
    for (std::string_view s : v.strings) {
        sep();
        os << '"';
        for (char c : s) {
            if (c == '"' || c == '\\') os << '\\';
            os << c;
        }
        os << '"';
    }
    if (bracket) os << ']';
    return os;
}

std::ostream& operator<<(std::ostream& os, const Param& p) {
    os << '"' << p.token << "\" " << p.value;
    return os;
}

}  // namespace rib
