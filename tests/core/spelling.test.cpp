// SPDX-License-Identifier: Apache-2.0
// The spelling module: the float printer (Dragonbox digits) is std::to_chars' shortest form, byte
// for byte; RIB spellings of the values std::to_chars spells otherwise; strings.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include "rib/spelling.hpp"

using namespace rib;

namespace {

std::string toChars(float f) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, f).ptr);
}

/// Counts the floats of [lo, hi) (bit patterns, step `step`) that floatText spells
/// differently from std::to_chars; -0 and infinities have their documented spellings.
std::size_t mismatches(std::uint64_t lo, std::uint64_t hi, std::uint64_t step, std::string& first) {
    std::size_t bad = 0;
    for (std::uint64_t b = lo; b < hi; b += step) {
        const float f = std::bit_cast<float>(static_cast<std::uint32_t>(b));
        if (std::isinf(f) || std::isnan(f) || (f == 0 && std::signbit(f))) continue;
        const std::string want = toChars(f), got = floatText(f);
        if (want != got) {
            if (!bad) first = std::to_string(b) + ": " + got + " != " + want;
            ++bad;
        }
    }
    return bad;
}

/// mismatches over the `radius` bit patterns either side of `f`, for `f` and `-f`.
std::size_t around(float f, std::uint32_t radius, std::string& first) {
    std::size_t bad = 0;
    for (std::uint64_t sign : {std::uint64_t{0}, std::uint64_t{0x80000000u}}) {
        const std::uint64_t b = std::bit_cast<std::uint32_t>(std::fabs(f)) | sign;
        const std::uint64_t lo = (b & 0x7fffffffu) > radius ? b - radius : sign;
        bad += mismatches(lo, b + radius + 1, 1, first);
    }
    return bad;
}

}  // namespace

TEST_CASE("float text: shortest spellings equal std::to_chars", "[spelling][float]") {
    std::string first;
    // A spread over every exponent, signs included (about 4 million floats).
    CHECK(mismatches(0, std::uint64_t{1} << 32, 1021, first) == 0);
    CHECK(first == "");
    // Every subnormal near the bottom and near the top of the range, and the smallest normals.
    CHECK(mismatches(1, 1 << 20, 1, first) == 0);
    CHECK(mismatches(0x00700000, 0x00900000, 1, first) == 0);
    // Where fixed and scientific swap: around 1e-5..1e-3 and 1e13..1e16, and integers
    // above 2^24 that fixed form prints exactly (2147483648, not 2147483600).
    for (float edge : {1e-5f, 1e-4f, 1e-3f, 1e5f, 1e6f, 1e13f, 1e14f, 1e15f, 1e16f, 16777216.0f, 2147483648.0f}) {
        const std::uint32_t b = std::bit_cast<std::uint32_t>(edge);
        CHECK(mismatches(b - 20000, b + 20000, 1, first) == 0);
        CHECK(mismatches((b | 0x80000000u) - 20000, (b | 0x80000000u) + 20000, 1, first) == 0);
    }
    CHECK(first == "");
    CHECK(floatText(2147483648.0f) == "2147483648");
    CHECK(floatText(1e-5f) == "1e-05");
    CHECK(floatText(0.0001f) == "1e-04");
    CHECK(floatText(0.001f) == "0.001");
    CHECK(floatText(1.5e20f) == "1.5e+20");
    CHECK(floatText(123456.0f) == "123456");
    CHECK(floatText(-0.0f) == "-0.0");
    CHECK(floatText(std::numeric_limits<float>::denorm_min()) == "1e-45");
    CHECK(floatText(std::numeric_limits<float>::max()) == "3.4028235e+38");
    CHECK(floatText(-std::numeric_limits<float>::infinity()) == "-1e39");
}

TEST_CASE("float text: dense sweeps where the printer's paths meet", "[spelling][float]") {
    std::string first;
    // Every float with a second stride (odd, so every mantissa bit and both signs vary),
    // and every subnormal with a stride.
    CHECK(mismatches(3, std::uint64_t{1} << 32, 4099, first) == 0);
    CHECK(mismatches(1, 0x00800000, 61, first) == 0);
    // Every power of two (mantissa 0: Dragonbox's shorter-interval case) and its neighbours,
    // from the smallest subnormal to the largest finite exponent.
    for (std::uint32_t bexp = 0; bexp < 255; ++bexp) {
        const float pow2 = std::bit_cast<float>(bexp ? bexp << 23 : 1u);
        CHECK(around(pow2, 300, first) == 0);
    }
    // Every power of ten in range and its neighbours (digit counts and exponents change there).
    for (int k = -45; k <= 38; ++k) {
        const float pow10 = std::strtof(("1e" + std::to_string(k)).c_str(), nullptr);
        REQUIRE(pow10 > 0);
        CHECK(around(pow10, 2000, first) == 0);
    }
    // Integers the fixed form prints exactly: all around 2^24 (where floats stop being
    // consecutive integers), a stride up to 10^14 (the last integer printed in full), and
    // 10^8 (where the integer needs a second block of eight digits).
    CHECK(mismatches(0x4b7f0000u, 0x4b810000u, 1, first) == 0);
    CHECK(mismatches(0x4b000000u, 0x57000000u, 997, first) == 0);
    CHECK(around(1e8f, 5000, first) == 0);
    // The fixed/scientific switch for each significand length: d digits times 10^e for
    // every e where either form can win, with the floats next to each.
    const char* const digits = "987654321";
    for (int d = 1; d <= 9; ++d) {
        std::string pow10(d, '0');
        pow10[0] = '1';
        for (const std::string& sig : {std::string(digits, d), std::string(d, '9'), pow10}) {
            for (int e = -16; e <= 16; ++e) {
                std::string text = sig;
                text += 'e';
                text += std::to_string(e);
                const float f = std::strtof(text.c_str(), nullptr);
                CHECK(around(f, 8, first) == 0);
            }
        }
    }
    CHECK(first == "");
    // Spellings on each side of the switch, as std::to_chars writes them.
    CHECK(floatText(10000.0f) == "10000");
    CHECK(floatText(100000.0f) == "1e+05");
    CHECK(floatText(1200000.0f) == "1200000");
    CHECK(floatText(12000000.0f) == "1.2e+07");
    CHECK(floatText(123456790000000.0f) == "1.2345679e+14");
    CHECK(floatText(1234568085504.0f) == "1234568085504");   // digits 12345681e5, printed exactly
    CHECK(floatText(0.00012f) == "0.00012");
    CHECK(floatText(0.000012f) == "1.2e-05");
    CHECK(floatText(0.12345679f) == "0.12345679");
    CHECK(floatText(1.2345679f) == "1.2345679");
    CHECK(floatText(-12345.679f) == "-12345.679");
    CHECK(floatText(123456789.0f) == "123456792");
    CHECK(floatText(std::numeric_limits<float>::min()) == "1.1754944e-38");
}

TEST_CASE("RIB spellings: reals stay reals, infinities read back, one decision for floats and doubles", "[spelling]") {
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(floatText(1.0f) == "1");
    CHECK(realText(1.0f) == "1.0");
    CHECK(realText(-0.0f) == "-0.0");
    CHECK(realText(1e20f) == "1e+20");
    CHECK(realText(0.5f) == "0.5");
    CHECK(realText(inf) == "1e39");   // not `inf`, which no RIB reader takes
    CHECK(realText(-inf) == "-1e39");
    CHECK(doubleText(std::numeric_limits<double>::infinity()) == "1e39");
    CHECK(doubleText(-std::numeric_limits<double>::infinity()) == "-1e39");
    CHECK(doubleText(-0.0) == "-0.0");
    CHECK(doubleText(0.1) == "0.1");
    CHECK(intText(-2147483647 - 1) == "-2147483648");
    CHECK_FALSE(hasRibSpelling(std::numeric_limits<float>::quiet_NaN()));
    CHECK(hasRibSpelling(inf));
    // 1e39 is beyond the float range: it reads back as the infinity it was written for.
    CHECK(std::strtof("1e39", nullptr) == inf);
    CHECK(std::strtof("-1e39", nullptr) == -inf);
}

TEST_CASE("RIB strings: quotes, backslashes, controls, DEL and byte 0377 escaped", "[spelling]") {
    CHECK(quoted(std::string_view("a\"b\\c\n\t\x01\x7f\xff\xc3\xa9", 12)) ==
          "\"a\\\"b\\\\c\\n\\t\\001\\177\\377\xc3\xa9\"");
    CHECK(quoted("") == "\"\"");
    CHECK(quoted(std::string_view("\0\r\b\f", 4)) == "\"\\000\\r\\b\\f\"");
}
