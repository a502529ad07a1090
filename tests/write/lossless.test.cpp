// SPDX-License-Identifier: Apache-2.0
// The lossless float/double choice: numbers a float cannot hold survive conversions.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "rib/spelling.hpp"
#include "write_test_util.hpp"

using namespace rib;
using namespace rib::test;

namespace {

std::string doubleBytes(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    std::string out(1, static_cast<char>(0245));
    for (int k = 7; k >= 0; --k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xFF));
    return out;
}

std::string floatBytes(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    std::string out(1, static_cast<char>(0244));
    for (int k = 3; k >= 0; --k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xFF));
    return out;
}

}  // namespace

TEST_CASE("a lexeme with more precision than a float is written as a double", "[write][lossless]") {
    // 3.0299999 reads as the float whose shortest spelling is 3.03: a double keeps it.
    const std::string in = "Translate 0.1000000001 3.0299999 16777217\n";
    const std::string bin = convert(in, true);
    CHECK(bin.find(doubleBytes(0.1000000001)) != std::string::npos);
    CHECK(bin.find(doubleBytes(16777217.0)) != std::string::npos);
    CHECK(bin.find(doubleBytes(3.0299999)) != std::string::npos);
    CHECK(transcribe(bin).text == transcribe(in).text);
    // ... and comes back to ASCII with its digits.
    CHECK(convert(bin, false) == "Translate 0.1000000001 3.0299999 16777217\n");
    CHECK(convert(in, false) == "Translate 0.1000000001 3.0299999 16777217\n");
    CHECK(convert("Translate 0.25 1 2\n", true).find(static_cast<char>(0245)) == std::string::npos);
}

TEST_CASE("a lexeme whose value the float's shortest spelling already gives stays a float",
          "[write][lossless]") {
    // 0.80000000000000004 is the double 0.8, whose shortest form is the float's: "0.8".
    const std::string in = "Translate 0.80000000000000004 1.50 2\n";
    const std::string bin = convert(in, true);
    CHECK(bin.find(static_cast<char>(0245)) == std::string::npos);
    CHECK(bin.find(floatBytes(0.8f)) != std::string::npos);
    CHECK(convert(in, false) == "Translate 0.8 1.5 2\n");
}

TEST_CASE("float arrays with an over-precise element are written element by element", "[write][lossless]") {
    const std::string in = "Polygon \"P\" [0.5 0 0 1 0.1000000001 0 1 1 0]\n";
    const std::string bin = convert(in, true);
    CHECK(bin.find(static_cast<char>(0310)) == std::string::npos);
    CHECK(bin.find(doubleBytes(0.1000000001)) != std::string::npos);
    CHECK(transcribe(bin).text == transcribe(in).text);
    CHECK(convert(bin, false) == "Polygon \"P\" [0.5 0 0 1 0.1000000001 0 1 1 0]\n");
    // Binary -> ASCII -> binary gives the same bytes back.
    CHECK(convert(convert(bin, false), true) == bin);
}

TEST_CASE("negative zero keeps its sign through ASCII", "[write][lossless]") {
    const std::string in = "Translate -0.0 0 -0.0\n";
    CHECK(convert(in, false) == "Translate -0.0 0 -0.0\n");
    CHECK(transcribe(convert(in, true)).text == transcribe(in).text);
    CHECK(transcribe(in).text == "Translate f:-0 f:0 f:-0\n");
}

TEST_CASE("negative zero survives ASCII -> binary -> ASCII, also in an undeclared parameter",
          "[write][lossless]") {
    // An undeclared parameter keeps the lexed type: "-0" would turn the float into an int.
    const std::string in = "Translate -0.0 1 -0.0\nAttribute \"user\" \"zz\" [-0.0]\nSurface \"s\" \"qq\" -0.0\n";
    const std::string bin = convert(in, true);
    const std::string back = convert(bin, false);
    CHECK(back == "Translate -0.0 1 -0.0\nAttribute \"user\" \"zz\" [-0.0]\nSurface \"s\" \"qq\" [-0.0]\n");
    CHECK(transcribe(back).text == transcribe(in).text);
    CHECK(convert(back, true) == bin);
}

TEST_CASE("the float/double choice agrees with comparing shortest spellings on random lexemes",
          "[write][lossless]") {
    // The encoder decides most lexemes without printing the float (number_text.cpp,
    // isShortest); the reference here prints both shortest forms, as the rule is stated.
    std::uint32_t state = 12345;
    auto next = [&] {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    };
    std::string in, expected;
    char buf[64];
    for (int i = 0; i < 6000; ++i) {
        std::uint32_t bits = next();
        float f;
        std::memcpy(&f, &bits, sizeof f);
        if (!std::isfinite(f) || f == 0) continue;
        for (int digits : {0, 7, 8, 9}) {
            std::string lex;
            if (digits == 0) {
                lex = floatText(f);
            } else {
                std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(f));
                lex = buf;
            }
            float g = 0;
            double v = 0;
            std::from_chars(lex.data(), lex.data() + lex.size(), g);
            std::from_chars(lex.data(), lex.data() + lex.size(), v);
            // Integer lexemes take another path (the reader converts an integer token).
            if (!std::isfinite(g) || g == 0 || lex.find_first_of(".e") == std::string::npos) continue;
            // Significant digits: at most 6 always stay a float (FLT_DIG), by the rule.
            std::string sig;
            for (char c : lex.substr(0, lex.find('e')))
                if (c >= '0' && c <= '9' && !(sig.empty() && c == '0')) sig.push_back(c);
            while (!sig.empty() && sig.back() == '0') sig.pop_back();
            std::string want = floatText(g);
            if (sig.size() > 6 && v != static_cast<double>(g) && static_cast<float>(v) == g) {
                char* e = std::to_chars(buf, buf + sizeof buf, v).ptr;
                std::string ds(buf, e);
                if (ds != want) want = ds;
            }
            in += "Translate " + lex + " 0 0\n";
            expected += "Translate " + want + " 0 0\n";
            // In an array the reader decomposes the plain decimals for the encoder.
            in += "Points \"P\" [" + lex + " 0 0]\n";
            expected += "Points \"P\" [" + want + " 0 0]\n";
        }
    }
    const std::string bin = convert(in, true);
    CHECK(transcribe(bin).text == transcribe(in).text);
    CHECK(convert(in, true, nullptr, false) == bin);   // the same choices from the text alone
    CHECK(convert(in, false) == expected);
    const std::string back = convert(bin, false);
    // Compare line by line for a readable failure.
    std::size_t a = 0, b = 0, mismatches = 0;
    while (a < back.size() && b < expected.size() && mismatches < 5) {
        std::size_t ea = back.find('\n', a), eb = expected.find('\n', b);
        if (back.compare(a, ea - a, expected, b, eb - b) != 0) {
            ++mismatches;
            CHECK(back.substr(a, ea - a) == expected.substr(b, eb - b));
        }
        a = ea + 1;
        b = eb + 1;
    }
    CHECK(back == expected);
}
