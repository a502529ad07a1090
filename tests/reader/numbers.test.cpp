// SPDX-License-Identifier: Apache-2.0
// Number conversion: correctly rounded 32-bit floats (against std::from_chars), range-checked
// integers, locale independence.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <clocale>
#include <cmath>
#include <random>

#include "corpus.hpp"
#include "reader_helpers.hpp"

using namespace rib;

TEST_CASE("a million random decimals convert exactly as std::from_chars<float>", "[numbers]") {
    std::mt19937_64 rng(20240611);
    // Build one big input of numbers separated by spaces, lex it once, compare each value.
    constexpr int kCount = 1000000;
    std::string text;
    text.reserve(kCount * 20);
    std::vector<std::pair<std::size_t, std::size_t>> spans;
    spans.reserve(kCount);
    for (int i = 0; i < kCount; ++i) {
        const std::size_t start = text.size();
        if (rng() % 4 == 0) text += '-';
        const int digits = 1 + static_cast<int>(rng() % 12);
        const int point = static_cast<int>(rng() % static_cast<unsigned>(digits + 1));   // digits before '.'
        std::string d;
        d += static_cast<char>('1' + rng() % 9);
        for (int k = 1; k < digits; ++k) d += static_cast<char>('0' + rng() % 10);
        text += d.substr(0, static_cast<std::size_t>(point));
        text += '.';
        text += d.substr(static_cast<std::size_t>(point));
        if (rng() % 2) {
            text += (rng() % 2) ? 'e' : 'E';
            const int e = static_cast<int>(rng() % 90) - 45;
            text += std::to_string(e);
        }
        spans.emplace_back(start, text.size());
        text += ' ';
    }
    SourceManager sm;
    FileId id = sm.addMemory("numbers.rib", text);
    auto s = sm.stream(id);
    Lexer lx(*s, id);
    int mismatches = 0, compared = 0;
    for (int i = 0; i < kCount; ++i) {
        const Token& t = lx.next();
        REQUIRE(t.kind == TokenKind::Real);
        const auto [b, e] = spans[static_cast<std::size_t>(i)];
        float expected = 0;
        auto r = std::from_chars(text.data() + b, text.data() + e, expected);
        REQUIRE(r.ptr == text.data() + e);
        if (r.ec == std::errc::result_out_of_range) {
            // Beyond the float range: the lexer rounds to infinity or to zero/denormal.
            CHECK((std::isinf(t.f) || std::fabs(t.f) < 1.2e-38f));
            continue;
        }
        ++compared;
        if (std::bit_cast<std::uint32_t>(t.f) != std::bit_cast<std::uint32_t>(expected)) ++mismatches;
    }
    CHECK(compared > 900000);
    CHECK(mismatches == 0);
}

TEST_CASE("integers are range-checked", "[numbers]") {
    auto p = test::parseText("FrameBegin 2147483647\nFrameBegin -2147483648\nFrameBegin 2147483648\n"
                             "FrameBegin -2147483649\nFrameBegin 00000000000000000000000042\n");
    CHECK(p.where() == std::vector<std::string>{"integer-overflow 3:12", "integer-overflow 4:12"});
    CHECK(p.lines == std::vector<std::string>{"FrameBegin i:2147483647", "FrameBegin i:-2147483648",
                                              "FrameBegin i:-2147483648", "FrameBegin i:2147483647",
                                              "FrameBegin i:42"});
}

TEST_CASE("integer literals convert to the nearest float where floats are expected", "[numbers]") {
    auto p = test::parseText("Translate 16777217 2147483647 -3\n");
    CHECK(p.lines == std::vector<std::string>{"Translate f:16777216 f:2147483648 f:-3"});
}

TEST_CASE("conversion does not depend on the C locale", "[numbers]") {
    const char* old = std::setlocale(LC_NUMERIC, nullptr);
    std::string saved = old ? old : "C";
    // A locale with ',' as decimal separator, if installed; the test is meaningful only then.
    const bool switched = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr ||
                          std::setlocale(LC_NUMERIC, "fr_FR.UTF-8") != nullptr;
    if (!switched) LIBRIB_SKIP_TEST("no comma-decimal locale (de_DE.UTF-8, fr_FR.UTF-8) is installed");
    auto p = test::parseText("Translate 0.5 1.25e1 -.75\n");
    std::setlocale(LC_NUMERIC, saved.c_str());
    CHECK(p.lines == std::vector<std::string>{"Translate f:0.5 f:12.5 f:-0.75"});
}

namespace {

/// A random number lexeme: an optional '-', then 1 to maxDigits digits, as an integer (at
/// most 9 digits) one time in three, else with a point anywhere among them and, one time in
/// `exponentOneIn` (0: never), an exponent.
struct RandomNumber {
    std::string text;
    bool integer;
};
RandomNumber randomNumber(std::mt19937_64& rng, int maxDigits, unsigned exponentOneIn) {
    RandomNumber n{rng() % 3 == 0 ? "-" : "", false};
    const int digits = 1 + static_cast<int>(rng() % static_cast<unsigned>(maxDigits));
    std::string d;
    for (int k = 0; k < digits; ++k) d += static_cast<char>('0' + rng() % 10);
    n.integer = digits <= 9 && rng() % 3 == 0;
    if (n.integer) {
        n.text += d;
        return n;
    }
    const int point = static_cast<int>(rng() % static_cast<unsigned>(digits + 1));
    n.text += d.substr(0, static_cast<std::size_t>(point)) + "." + d.substr(static_cast<std::size_t>(point));
    if (exponentOneIn && rng() % exponentOneIn == 0) n.text += "e" + std::to_string(static_cast<int>(rng() % 40) - 20);
    return n;
}

}  // namespace

TEST_CASE("number runs inside brackets convert exactly as std::from_chars, with line counts", "[numbers]") {
    // Lexer::numberRun has its own short-form fast path: check it against from_chars on a
    // mix of integers, reals with and without exponents and every separator.
    std::mt19937_64 rng(77);
    constexpr int kCount = 300000;
    std::string text = "[";
    std::vector<std::pair<std::size_t, std::size_t>> spans;
    std::vector<bool> isInt;
    std::uint32_t lines = 1;
    const char* seps[] = {" ", " ", " ", "  ", "\n", "\t", "\r\n", "\r"};
    for (int i = 0; i < kCount; ++i) {
        const std::size_t start = text.size();
        const RandomNumber n = randomNumber(rng, 16, 8);
        text += n.text;
        spans.emplace_back(start, text.size());
        isInt.push_back(n.integer);
        const std::string sep = seps[rng() % 8];
        if (sep == "\n" || sep == "\r\n" || sep == "\r") ++lines;
        text += sep;
    }
    text += "]";
    SourceManager sm;
    FileId id = sm.addMemory("run.rib", text);
    auto s = sm.stream(id);
    Lexer lx(*s, id);
    REQUIRE(lx.next().kind == TokenKind::ArrayBegin);
    FloatBuffer floats;
    IntBuffer ints;
    std::size_t got = 0;
    while (got < static_cast<std::size_t>(kCount)) {
        const Lexer::NumberRun run = lx.numberRun(floats, ints, false);
        got += run.count;
        if (got == static_cast<std::size_t>(kCount)) break;
        // Whatever the run left (the last bytes of the window) comes through next().
        const Token& t = lx.next();
        REQUIRE((t.kind == TokenKind::Real || t.kind == TokenKind::Integer));
        floats.push_back(t.f);
        ++got;
    }
    REQUIRE(floats.size() == static_cast<std::size_t>(kCount));
    int mismatches = 0;
    for (int i = 0; i < kCount; ++i) {
        const auto [b, e] = spans[static_cast<std::size_t>(i)];
        float expected = 0;
        std::from_chars(text.data() + b, text.data() + e, expected);
        if (isInt[static_cast<std::size_t>(i)] && expected == 0) expected = 0.0f;   // integer -0 is 0
        if (std::bit_cast<std::uint32_t>(floats[static_cast<std::size_t>(i)]) != std::bit_cast<std::uint32_t>(expected))
            ++mismatches;
    }
    CHECK(mismatches == 0);
    const Token& close = lx.next();
    CHECK(close.kind == TokenKind::ArrayEnd);
    CHECK(close.line == lines);
}

namespace {

/// Lexes `[ ... ]` of numbers with Lexer::numberRun, falling back to next() wherever a run
/// stops (as the parser does), and returns every value as a float and, for integers, an int.
struct RunValues {
    std::vector<float> floats;
    std::vector<std::int32_t> ints;
    std::vector<bool> intKnown;
};
RunValues lexNumberRuns(const std::string& text, LexOptions options, std::size_t count) {
    SourceManager sm;
    FileId id = sm.addMemory("run.rib", text);
    auto s = sm.stream(id);
    Lexer lx(*s, id, options);
    RunValues out;
    REQUIRE(lx.next().kind == TokenKind::ArrayBegin);
    while (out.floats.size() < count) {
        FloatBuffer f;
        IntBuffer i;
        const Lexer::NumberRun run = lx.numberRun(f, i, true);
        // A run keeps integers only while it has seen no real: ints are known for all-integer runs.
        for (std::size_t k = 0; k < f.size(); ++k) {
            out.floats.push_back(f[k]);
            out.ints.push_back(run.real ? 0 : i[k]);
            out.intKnown.push_back(!run.real);
        }
        if (run.count > 0) continue;
        const Token& t = lx.next();
        REQUIRE((t.kind == TokenKind::Real || t.kind == TokenKind::Integer));
        out.floats.push_back(t.f);
        out.ints.push_back(t.kind == TokenKind::Integer ? t.i : 0);
        out.intKnown.push_back(true);
    }
    CHECK(lx.next().kind == TokenKind::ArrayEnd);
    return out;
}

}  // namespace

TEST_CASE("number runs give next()'s values for every binary number code", "[numbers][binary]") {
    // Random 0200-0203 integers, 0204-0217 fixed point and 0244 floats, in groups of one
    // kind (as writers emit them), each compared with the token next() makes. An array of
    // integers only checks the integer values too (a run keeps them until its first real).
    // Half the integer groups keep one width, as mesh indices do: runs of eight or more of
    // one code are decoded eight at a time, so those groups reach that path, with every
    // length and position against the end of the array.
    std::mt19937_64 rng(4242);
    auto makeArray = [&](bool integersOnly, std::size_t& count) {
        std::string text = "[";
        count = 0;
        for (int group = 0; group < 400; ++group) {
            const unsigned kind = integersOnly ? 0 : static_cast<unsigned>(rng() % 3);
            const int n = 1 + static_cast<int>(rng() % 30);
            const bool oneWidth = rng() % 2 == 0;
            const unsigned groupWidth = static_cast<unsigned>(rng() % 4);
            for (int k = 0; k < n; ++k, ++count) {
                if (kind == 2) {
                    text += static_cast<char>(0244);
                    std::uint32_t bits = static_cast<std::uint32_t>(rng());
                    if ((bits & 0x7F800000u) == 0x7F800000u) bits &= 0xBFFFFFFFu;   // no NaN or Inf
                    for (int s = 24; s >= 0; s -= 8) text += static_cast<char>((bits >> s) & 0xFF);
                } else {
                    const unsigned width = oneWidth ? groupWidth : static_cast<unsigned>(rng() % 4);
                    const unsigned fraction = kind == 0 ? 0 : 1 + static_cast<unsigned>(rng() % 3);
                    text += static_cast<char>(0200 + 4 * fraction + width);
                    for (unsigned b = 0; b <= width; ++b) text += static_cast<char>(rng() & 0xFF);
                }
            }
        }
        return text + "]";
    };
    for (const bool integersOnly : {false, true}) {
        std::size_t count = 0;
        const std::string text = makeArray(integersOnly, count);
        for (const bool unsignedInts : {false, true}) {
            LexOptions options;
            options.unsignedBinaryIntegers = unsignedInts;
            const RunValues runs = lexNumberRuns(text, options, count);
            std::vector<float> tokenFloats;
            std::vector<std::int32_t> tokenInts;
            for (const Token& t : test::lexAll(text, options)) {
                if (t.kind != TokenKind::Real && t.kind != TokenKind::Integer) continue;
                tokenFloats.push_back(t.f);
                tokenInts.push_back(t.kind == TokenKind::Integer ? t.i : 0);
            }
            REQUIRE(tokenFloats.size() == count);
            REQUIRE(runs.floats.size() == count);
            int mismatches = 0;
            std::size_t intsCompared = 0;
            for (std::size_t k = 0; k < count; ++k) {
                if (std::bit_cast<std::uint32_t>(runs.floats[k]) != std::bit_cast<std::uint32_t>(tokenFloats[k]))
                    ++mismatches;
                if (runs.intKnown[k]) {
                    ++intsCompared;
                    if (runs.ints[k] != tokenInts[k]) ++mismatches;
                }
            }
            CHECK(mismatches == 0);
            if (integersOnly) CHECK(intsCompared == count);
        }
    }
}

TEST_CASE("short numbers at the start of a buffer convert as std::from_chars", "[numbers]") {
    // The vector fast path needs the bytes before a number; the first number of a window
    // takes the word-at-a-time path instead. Each number here is its own buffer.
    std::mt19937_64 rng(99);
    int mismatches = 0;
    for (int i = 0; i < 20000; ++i) {
        const RandomNumber n = randomNumber(rng, 18, 0);
        const bool integer = n.integer;
        std::string text = n.text;
        const std::size_t length = text.size();
        text += std::string(48, ' ');   // room for the word loads, as in a real window
        const std::vector<Token> tokens = test::lexAll(text);
        REQUIRE(tokens.size() == 2);
        float expected = 0;
        std::from_chars(text.data(), text.data() + length, expected);
        if (integer) {
            std::int64_t v = 0;
            std::from_chars(text.data(), text.data() + length, v);
            if (tokens[0].kind != TokenKind::Integer || tokens[0].i != v) ++mismatches;
            if (expected == 0) expected = 0.0f;   // integer -0 is 0
        } else if (tokens[0].kind != TokenKind::Real) {
            ++mismatches;
        }
        if (std::bit_cast<std::uint32_t>(tokens[0].f) != std::bit_cast<std::uint32_t>(expected)) ++mismatches;
    }
    CHECK(mismatches == 0);
}

namespace {

/// Every float value's spellings, one string per element: "d:<significand>/<fraction
/// digits>", "x" (exact), "t:<source text>", "?" (unknown); "-" when the value has none.
struct SpellingRecorder : RequestHandler {
    std::string_view source;
    std::vector<std::vector<std::string>> values;
    void record(const Value& v) {
        if (v.floats.empty()) return;
        std::vector<std::string> out;
        if (v.spellings.empty()) out.push_back("-");
        CHECK((v.spellings.empty() || v.spellings.size() == v.floats.size()));
        for (const NumberSpelling s : v.spellings) {
            if (s.isDecimal())
                out.push_back("d:" + std::to_string(s.significand()) + "/" + std::to_string(s.fractionDigits()));
            else if (s.isExact())
                out.push_back("x");
            else if (s.isText())
                out.push_back("t:" + std::string(source.substr(s.textOffset(), s.textLength())));
            else
                out.push_back("?");
        }
        values.push_back(out);
    }
    void request(const Call& c) override {
        for (const Value& v : c.args) record(v);
        for (const Param& p : c.params) record(p.value);
    }
};

std::vector<std::vector<std::string>> spellingsOf(const std::string& bytes, bool keep = true) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    FileId id = sm.addMemory("spell.rib", bytes);
    SpellingRecorder h;
    h.source = *sm.contents(id);
    ParseOptions o;
    o.keepNumberSpellings = keep;
    CHECK(parse(sm, id, h, de, o));
    return h.values;
}

using Spelled = std::vector<std::vector<std::string>>;

}  // namespace

TEST_CASE("kept number spellings describe every element of a float value", "[numbers][spellings]") {
    // Array elements in a number run are decomposed; exponents and long mantissas, and
    // numbers read one at a time (bare scalars), are kept as source text.
    const std::string pad(48, ' ');   // number runs need room after them
    CHECK(spellingsOf("Points \"P\" [1.25 -0.5 7 1e-3 +12345678.90 .5 3.]" + pad + "\n") ==
          Spelled{{"d:125/2", "d:5/1", "d:7/0", "t:1e-3", "d:1234567890/2", "d:5/1", "d:3/0"}});
    CHECK(spellingsOf("Translate 1.5 -2 0.12345678901234567\n" + pad) ==
          (Spelled{{"t:1.5"}, {"t:-2"}, {"t:0.12345678901234567"}}));
    CHECK(spellingsOf("Points \"P\" [0.123456789012345678 1 2]" + pad + "\n") ==
          Spelled{{"t:0.123456789012345678", "d:1/0", "d:2/0"}});
    // Without the option there are none.
    CHECK(spellingsOf("Points \"P\" [1.25 2 3]" + pad + "\n", false) == Spelled{{"-"}});
}

TEST_CASE("kept number spellings of binary numbers", "[numbers][spellings][binary]") {
    const std::string pad(48, ' ');
    // A binary float array needs none (its bytes say every element is exact); binary floats
    // and integers in a bracketed array are exact; fixed point is left to the writer.
    using namespace std::string_literals;
    const std::string floatArray = "Points \"P\" \310\002\077\200\000\000\100\000\000\000"s + pad + "\n";
    CHECK(spellingsOf(floatArray) == Spelled{{"-"}});
    const std::string mixed = "Points \"P\" [\244\077\200\000\000\200\005\205\001\200]"s + pad + "\n";
    CHECK(spellingsOf(mixed) == Spelled{{"x", "x", "?"}});
}
