// SPDX-License-Identifier: Apache-2.0
// ASCII lexical rules (facts §1): one test per rule, with exact values and positions.
#include <catch2/catch.hpp>

#include "rib/spelling.hpp"
#include "reader_helpers.hpp"

using namespace rib;

namespace {

/// "Kind value @line:col" for every token except End.
std::vector<std::string> lex(const std::string& bytes, LexOptions options = {}) {
    SourceManager sm;
    FileId id = sm.addMemory("lex.rib", bytes);
    auto s = sm.stream(id);
    Lexer lx(*s, id, options);
    std::vector<std::string> out;
    for (;;) {
        const Token& t = lx.next();
        if (t.kind == TokenKind::End) break;
        std::string d;
        switch (t.kind) {
            case TokenKind::Name: d = "N " + std::string(lx.nameText(t)); break;
            case TokenKind::Integer: d = "I " + std::to_string(t.i); break;
            case TokenKind::Real: d = "R " + floatText(t.f); break;
            case TokenKind::String: d = "S " + test::transcriptString(lx.stringValue(t)); break;
            case TokenKind::ArrayBegin: d = "["; break;
            case TokenKind::ArrayEnd: d = "]"; break;
            case TokenKind::Comment: d = "C " + std::string(lx.text(t)); break;
            case TokenKind::StructureComment: d = "SC " + std::string(lx.text(t)); break;
            case TokenKind::Invalid: d = "X " + std::string(diagInfo(t.error).id); break;
            default: d = "?"; break;
        }
        d += " @" + std::to_string(t.line) + ":" + std::to_string(t.column);
        out.push_back(d);
        lx.clearScratch();
    }
    return out;
}

using V = std::vector<std::string>;

}  // namespace

TEST_CASE("whitespace: space, tab, LF, CR, CRLF, lines and columns", "[lexer]") {
    CHECK(lex("Sides\t1\r\nSides 2\rSides\n\n 3") ==
          V{"N Sides @1:1", "I 1 @1:7", "N Sides @2:1", "I 2 @2:7", "N Sides @3:1", "I 3 @5:2"});
    // Form feed and vertical tab are whitespace too (consistently, never part of a name).
    CHECK(lex("Sides\f1\vSides") == V{"N Sides @1:1", "I 1 @1:7", "N Sides @1:9"});
}

TEST_CASE("comments and structure comments run to the end of the line", "[lexer]") {
    CHECK(lex("# plain\n##RenderMan RIB\nSides 1 # trailing\r\n#") ==
          V{"C  plain @1:1", "SC RenderMan RIB @2:1", "N Sides @3:1", "I 1 @3:7", "C  trailing @3:9", "C  @4:1"});
    // '#' inside a string is not a comment.
    CHECK(lex("\"a#b\"") == V{"S \"a#b\" @1:1"});
}

TEST_CASE("integers versus reals", "[lexer]") {
    CHECK(lex("0 -7 +12 0256") == V{"I 0 @1:1", "I -7 @1:3", "I 12 @1:6", "I 256 @1:10"});
    CHECK(lex("1. .5 -.34 1e-3 12.E+10 +2.5e2 7E1") ==
          V{"R 1 @1:1", "R 0.5 @1:4", "R -0.34 @1:7", "R 0.001 @1:12", "R 1.2e+11 @1:17", "R 250 @1:25",
            "R 70 @1:32"});
    CHECK(lex("2147483647 -2147483648") == V{"I 2147483647 @1:1", "I -2147483648 @1:12"});
}

TEST_CASE("integer overflow wraps and keeps the exact float value", "[lexer]") {
    SourceManager sm;
    FileId id = sm.addMemory("o.rib", "4294967295 2147483648 123456789012345678901234567890");
    auto s = sm.stream(id);
    Lexer lx(*s, id);
    const Token& a = lx.next();
    CHECK(a.kind == TokenKind::Integer);
    CHECK(a.overflow);
    CHECK(a.i == -1);   // catrib 3.7 wrapped 4294967295 to -1
    CHECK(a.f == 4294967296.0f);
    const Token& b = lx.next();
    CHECK(b.overflow);
    CHECK(b.i == INT32_MIN);
    const Token& c = lx.next();
    CHECK(c.overflow);
    CHECK(c.f == 1.23456789e29f);
}

TEST_CASE("decimal only: 0x10 is 0 then a name", "[lexer]") {
    CHECK(lex("0x10") == V{"I 0 @1:1", "N x10 @1:2"});
}

TEST_CASE("numbers glued to brackets, strings and request names", "[lexer]") {
    CHECK(lex("Color[1 0 .5]") == V{"N Color @1:1", "[ @1:6", "I 1 @1:7", "I 0 @1:9", "R 0.5 @1:11", "] @1:13"});
    CHECK(lex("Sides 1Sides 0") == V{"N Sides @1:1", "I 1 @1:7", "N Sides @1:8", "I 0 @1:14"});
    CHECK(lex("1\"a\"") == V{"I 1 @1:1", "S \"a\" @1:2"});
    // A following name starting with e/E: the number ends before it (catrib looseness).
    CHECK(lex("Sides 1Exposure 1 1") == V{"N Sides @1:1", "I 1 @1:7", "N Exposure @1:8", "I 1 @1:17", "I 1 @1:19"});
    CHECK(lex("2.5e3Sides") == V{"R 2500 @1:1", "N Sides @1:6"});
}

TEST_CASE("malformed numbers: lone sign or dot, exponent without digits", "[lexer]") {
    CHECK(lex("- 1") == V{"X bad-number @1:1", "I 1 @1:3"});
    CHECK(lex(". ") == V{"X bad-number @1:1"});
    CHECK(lex("1e 2") == V{"X bad-number @1:1", "I 2 @1:4"});
    CHECK(lex("1e+ 2") == V{"X bad-number @1:1", "I 2 @1:5"});
    // Bytes glued to a lone sign belong to the bad token (one error for `-x`).
    CHECK(lex("set -x\n") == V{"N set @1:1", "X bad-number @1:5"});
}

TEST_CASE("strings: every escape form", "[lexer]") {
    CHECK(lex(R"("a\nb\rc\td\be\ff\\g\"h")") == V{"S \"a\\nb\\rc\\td\\010e\\014f\\\\g\\\"h\" @1:1"});
    // Octal escapes take 1 to 3 digits.
    CHECK(lex(R"("\101\60\7x\1234")") == V{"S \"A0\\007xS4\" @1:1"});
    // Backslash + newline is a line continuation; backslash + other byte yields the byte.
    CHECK(lex("\"jo\\\nined\" \"x\\\r\ny\" \"\\z\\q\"") == V{"S \"joined\" @1:1", "S \"xy\" @2:7", "S \"zq\" @3:4"});
    // Raw line breaks and tabs are part of the string; lines are still counted.
    CHECK(lex("\"a\n\tb\" Sides") == V{"S \"a\\n\\tb\" @1:1", "N Sides @2:5"});
    CHECK(lex("\"\"\"xx\"\"\"") == V{"S \"\" @1:1", "S \"xx\" @1:3", "S \"\" @1:7"});
}

TEST_CASE("strings: rawBackslashes keeps backslashes verbatim", "[lexer]") {
    LexOptions raw;
    raw.rawBackslashes = true;
    CHECK(lex(R"("C:\tex\a.tx" "C:\dir\")", raw) == V{"S \"C:\\\\tex\\\\a.tx\" @1:1", "S \"C:\\\\dir\\\\\" @1:15"});
}

TEST_CASE("strings: an unterminated string is an error at its quote", "[lexer]") {
    CHECK(lex("Surface \"plastic\nSides 2") == V{"N Surface @1:1", "X unterminated-string @1:9"});
}

TEST_CASE("arrays and request names", "[lexer]") {
    CHECK(lex("[]") == V{"[ @1:1", "] @1:2"});
    CHECK(lex("[\"a\"\"b\"]") == V{"[ @1:1", "S \"a\" @1:2", "S \"b\" @1:5", "] @1:8"});
    // Names end at whitespace, quotes, brackets and '#'; digits continue a name.
    CHECK(lex("WorldBegin#c\nSurface\"m\" Foo_2.x]") ==
          V{"N WorldBegin @1:1", "C c @1:11", "N Surface @2:1", "S \"m\" @2:8", "N Foo_2.x @2:12", "] @2:19"});
    // Control bytes cannot start a token.
    CHECK(lex(std::string("Sides\x01 1", 8)) == V{"N Sides @1:1", "X invalid-character @1:6", "I 1 @1:8"});
}

TEST_CASE("version is a lower-case request name", "[lexer]") {
    SourceManager sm;
    FileId id = sm.addMemory("v.rib", "version 3.04");
    auto s = sm.stream(id);
    Lexer lx(*s, id);
    const Token& t = lx.next();
    REQUIRE(t.kind == TokenKind::Name);
    CHECK(t.knownRequest);
    CHECK(t.request == RequestId::version);
}
