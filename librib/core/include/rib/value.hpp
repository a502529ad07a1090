// SPDX-License-Identifier: Apache-2.0
// Values of requests: positional arguments, parameter types (TypeSpec) and parameters.
//
// Lifetime: every span and string_view in a Value or Param points into storage owned by
// whoever produced the Call (the parser's per-request arena, the source buffer, or an
// Emitter). They are valid only for the duration of the handler call; copy what you keep.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "rib/source.hpp"

namespace rib {

enum class ValueType : std::uint8_t {
    Int,          ///< one integer (bare)
    Float,        ///< one float (bare)
    String,       ///< one string (bare)
    IntArray,     ///< bracketed integers (ASCII array with no real element)
    FloatArray,   ///< bracketed floats (any real element, or a binary float array)
    StringArray,  ///< bracketed strings
    EmptyArray,   ///< `[]`: element type unknown, compatible with any array kind
};
std::string_view toString(ValueType);

/// How one number of a float value was written, when the reader was asked to keep it
/// (ParseOptions::keepNumberSpellings): the writers use it to choose between float and
/// double losslessly without reading the whole value's source text again. Packed in 64
/// bits, the low six saying which form:
/// - a plain decimal: its significand (every digit written, the point removed, below
///   10^16) and how many of those digits followed the point (0-16);
/// - exact: the float is the number (a binary float or integer);
/// - text: where the spelling is in the source (exponents, long numbers), as an absolute
///   offset below 2^44 and a length below 2^14;
/// - unknown: none of these (binary fixed point and doubles: the writer reads the bytes).
struct NumberSpelling {
    std::uint64_t bits = kUnknown;

    static constexpr std::uint64_t kText = 61, kExact = 62, kUnknown = 63;
    static NumberSpelling decimal(std::uint64_t significand, unsigned fractionDigits) {
        return {(significand << 6) | fractionDigits};
    }
    static NumberSpelling exact() { return {kExact}; }
    static NumberSpelling unknown() { return {kUnknown}; }
    static NumberSpelling text(std::uint64_t offset, std::uint64_t length) {
        if (offset >= (std::uint64_t{1} << 44) || length >= (std::uint64_t{1} << 14)) return unknown();
        return {(offset << 20) | (length << 6) | kText};
    }

    bool isDecimal() const { return (bits & 63) <= 16; }
    bool isExact() const { return (bits & 63) == kExact; }
    bool isText() const { return (bits & 63) == kText; }
    std::uint64_t significand() const { return bits >> 6; }                         ///< isDecimal()
    unsigned fractionDigits() const { return static_cast<unsigned>(bits & 63); }    ///< isDecimal()
    std::uint64_t textOffset() const { return bits >> 20; }                         ///< isText()
    std::uint64_t textLength() const { return (bits >> 6) & ((1u << 14) - 1); }     ///< isText()
};

/// One positional argument or parameter value. Exactly one of ints/floats/strings is
/// populated (for a scalar, a span of one element). Strings are decoded (escapes applied).
struct Value {
    ValueType type = ValueType::EmptyArray;
    SourceRange range;
    std::span<const std::int32_t> ints;
    std::span<const float> floats;
    std::span<const std::string_view> strings;
    /// One per element of `floats` when the reader keeps number spellings; empty otherwise.
    std::span<const NumberSpelling> spellings;

    bool isArray() const {
        return type == ValueType::IntArray || type == ValueType::FloatArray ||
               type == ValueType::StringArray || type == ValueType::EmptyArray;
    }
    bool isNumeric() const {
        return type == ValueType::Int || type == ValueType::Float ||
               type == ValueType::IntArray || type == ValueType::FloatArray;
    }
    bool isString() const { return type == ValueType::String || type == ValueType::StringArray; }
    /// Number of elements, whatever the type.
    std::size_t size() const { return ints.size() + floats.size() + strings.size(); }

    // Scalar accessors for arguments the parser has already checked against the table.
    std::int32_t asInt(std::size_t i = 0) const { return ints[i]; }
    float asFloat(std::size_t i = 0) const { return floats[i]; }
    std::string_view asString(std::size_t i = 0) const { return strings[i]; }
};
std::ostream& operator<<(std::ostream&, const Value&);

/// Storage classes of primitive variables (§5.2).
enum class StorageClass : std::uint8_t {
    Constant, Uniform, Varying, Vertex, FaceVarying, FaceVertex
};
std::string_view toString(StorageClass);

/// Parameter types (§5.3, plus the prman types seen in RIS-era RIB).
enum class BaseType : std::uint8_t {
    Float, Integer, String, Point, Vector, Normal, Color, HPoint, Matrix, MPoint, Bool,
    Double,    ///< Pixie/prman; stored as float in RIB
    Struct,    ///< prman `struct` (values are strings)
    // RIS node types (prman 19+): only as `reference <type>` (values are node handles),
    // e.g. `"reference samplefilter[7] world"`, `"reference bxdf"`.
    Bxdf, Pattern, LightFilter, SampleFilter, DisplayFilter, Integrator, Projection,
};
/// True for the RIS node types, which exist only as references.
constexpr bool isNodeType(BaseType t) { return t >= BaseType::Bxdf; }
std::string_view toString(BaseType);

/// A parsed declaration: `[class] type ['[' n ']']`, optionally `reference` (RIS pattern
/// connections, whose values are "handle:output" strings whatever the type).
struct TypeSpec {
    StorageClass storage = StorageClass::Uniform;
    BaseType type = BaseType::Float;
    std::uint32_t arraySize = 1;   ///< n of `type[n]`; 1 when absent; 0 for `type[]`
    bool isArray = false;          ///< written with brackets (`float[1]` differs from `float` in output)
    bool reference = false;        ///< `reference color Kd`
    bool storageGiven = false;     ///< the class keyword was written (for round-tripping)

    /// The element type of values in RIB: Integer, String or Float (all the others).
    ValueType valueElement() const;
    /// Values per element: 1, 3 (point, vector, normal, colour with 3 samples), 4, 16 ...,
    /// times arraySize. `colorSamples` is the current ColorSamples count. 64-bit: both
    /// factors come from input (`matrix[268435456]`), and their product is exact.
    std::uint64_t componentsPerElement(std::uint32_t colorSamples = 3) const;
    friend bool operator==(const TypeSpec&, const TypeSpec&) = default;
};
std::ostream& operator<<(std::ostream&, const TypeSpec&);
/// Canonical spelling, e.g. "uniform float[2]", "vertex point", "reference color".
std::string toString(const TypeSpec&);

/// Where a parameter's type came from.
enum class DeclSource : std::uint8_t {
    Inline,       ///< the token itself declares it: "uniform color Kd2"
    Declared,     ///< a Declare request
    Predefined,   ///< the standard declarations (§5.4)
    Unknown,      ///< not declared anywhere: the value is kept as lexed
    Malformed,    ///< an inline declaration that does not parse
};
std::string_view toString(DeclSource);

/// One name/value pair of a parameter list.
struct Param {
    std::string_view token;       ///< the token string as written (decoded): "uniform float Kd2"
    std::string_view name;        ///< the parameter name: "Kd2"
    TypeSpec spec;                ///< meaningful unless source is Unknown/Malformed
    DeclSource source = DeclSource::Unknown;
    SourceRange tokenRange;       ///< the token string
    Value value;                  ///< converted to the declared element type where legal
                                  ///< (integer literals for float parameters); otherwise as lexed
};
std::ostream& operator<<(std::ostream&, const Param&);

using ParamList = std::span<const Param>;

/// Parses a declaration string (`Declare` second argument, or the part of an inline token
/// before the name). Returns nullopt and a reason if malformed. Keywords are lower case
/// as in the spec; `int` is a synonym of `integer`.
std::optional<TypeSpec> parseTypeSpec(std::string_view text, std::string* why = nullptr);

/// Splits an inline token: "uniform color Kd2" -> spec + "Kd2". Returns nullopt for a bare
/// name ("Kd"), and sets `malformed` when there are several words that do not declare.
struct InlineDecl {
    TypeSpec spec;
    std::string_view name;
};
std::optional<InlineDecl> parseInlineDeclaration(std::string_view token, bool* malformed = nullptr,
                                                 std::string* why = nullptr);

}  // namespace rib
