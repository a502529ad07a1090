// SPDX-License-Identifier: Apache-2.0
// What the encoders and the formatter need to keep a number's value when they respell it
// (private header; the spellings are rib/spelling.hpp's).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>


namespace rib::detail {


/// One number found in a Value's source bytes.
struct NumberItem {
    enum Kind : std::uint8_t {
        Lexeme,   ///< ASCII spelling in `lex`
        Float,    ///< binary float32 (0244, 0310): the Call's float is exact
        Double,   ///< binary double (0245) or fixed point: value in `d`
        Exact,    ///< binary integer: the Call's float is exact
    } kind = Float;
    double d = 0;
    std::string_view lex;
    /// Lexeme decomposed while scanning (0 unknown, 1 never needs a double, 2 the decimal
    /// `digits` * 10^`step` with `count` significant digits: see needsDouble).
    std::uint8_t quick = 0;
    std::int16_t count = 0;
    std::int32_t step = 0;
    std::uint64_t digits = 0;
};

/// Splits the source bytes of a numeric value (bare numbers, an ASCII array, a binary float
/// array, ASCII brackets around binary numbers) into its numbers. Returns false on anything
/// else, or when the count is not `expected` (then callers fall back to the Call's floats).
/// `out` is grown to at least `expected` items and only [0, expected) is meaningful.
bool scanNumbers(std::string_view text, std::vector<NumberItem>& out, std::size_t expected);

/// Whether the element needs a double to keep its value, given the float the reader made of
/// it; if so `d` is the double to write (it narrows to `f`).
bool needsDouble(const NumberItem& item, float f, double& d);

/// needsDouble for a plain decimal the reader decomposed (NumberSpelling::decimal): the
/// `significand` with `fractionDigits` digits after the point, read as `f`. Returns 0 (a
/// float keeps it), 1 (a double is needed: `d`) or -1 (undecided: ask needsDouble with the
/// number's text).
int decimalNeedsDouble(std::uint64_t significand, unsigned fractionDigits, float f, double& d);

/// A Lexeme item for needsDouble, decomposed as scanNumbers does.
NumberItem lexemeItem(std::string_view lex);

/// Whether the decimal values of two spellings are equal (`1.0` == `1` == `1e0`).
bool sameDecimal(std::string_view a, std::string_view b);

/// The normalised spelling of a real lexeme for the formatter: the shortest float spelling
/// when it reproduces the lexeme's decimal value, else the shortest double spelling; a `.0`
/// is appended when the result would read as an integer, so the token stays a real.
/// Returns false (leave the lexeme alone) if `lex` is not a plain decimal number.
bool normaliseReal(std::string_view lex, std::string& out);
/// `+007` -> `7`, `-0` -> `0`; false if not a plain integer that fits in 32 bits.
bool normaliseInteger(std::string_view lex, std::string& out);

}  // namespace rib::detail
