// SPDX-License-Identifier: Apache-2.0
// The writers' float printer (Dragonbox digits) is std::to_chars' shortest form, byte for byte.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rib/write/writer.hpp"

using namespace rib;

namespace {

std::string toChars(float f) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, f).ptr);
}

/// Counts the floats of [lo, hi) (bit patterns, step `step`) that shortestFloat spells
/// differently from std::to_chars; -0 and infinities have their documented spellings.
std::size_t mismatches(std::uint64_t lo, std::uint64_t hi, std::uint64_t step, std::string& first) {
    std::size_t bad = 0;
    for (std::uint64_t b = lo; b < hi; b += step) {
        const float f = std::bit_cast<float>(static_cast<std::uint32_t>(b));
        if (std::isinf(f) || std::isnan(f) || (f == 0 && std::signbit(f))) continue;
        const std::string want = toChars(f), got = shortestFloat(f);
        if (want != got) {
            if (!bad) first = std::to_string(b) + ": " + got + " != " + want;
            ++bad;
        }
    }
    return bad;
}

}  // namespace

TEST_CASE("float text: shortest spellings equal std::to_chars", "[write][float]") {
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
    CHECK(shortestFloat(2147483648.0f) == "2147483648");
    CHECK(shortestFloat(1e-5f) == "1e-05");
    CHECK(shortestFloat(0.0001f) == "1e-04");
    CHECK(shortestFloat(0.001f) == "0.001");
    CHECK(shortestFloat(1.5e20f) == "1.5e+20");
    CHECK(shortestFloat(123456.0f) == "123456");
    CHECK(shortestFloat(-0.0f) == "-0.0");
    CHECK(shortestFloat(std::numeric_limits<float>::denorm_min()) == "1e-45");
    CHECK(shortestFloat(std::numeric_limits<float>::max()) == "3.4028235e+38");
    CHECK(shortestFloat(-std::numeric_limits<float>::infinity()) == "-1e39");
}
