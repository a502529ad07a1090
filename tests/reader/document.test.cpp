// SPDX-License-Identifier: Apache-2.0
// The lossless document: tokens, comments, line breaks, request grouping, binary spellings.
#include <catch2/catch.hpp>

#include <bit>
#include <charconv>
#include <cstdint>
#include <string>
#include <type_traits>

#include "reader_helpers.hpp"
#include "rib/document.hpp"

using namespace rib;

namespace {
struct Doc {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de{sink, sm};
    Document d;
    explicit Doc(const std::string& text) { d = parseDocument(sm, sm.addMemory("d.rib", text), de); }
    std::vector<std::string> texts() const {
        std::vector<std::string> out;
        for (const auto& t : d.tokens) out.emplace_back(t.text);
        return out;
    }
};
using V = std::vector<std::string>;
}  // namespace

TEST_CASE("document: every token with its exact text and line breaks", "[document]") {
    Doc doc("##RenderMan RIB\nversion 3.04\n\n# lights\nLightSource \"spot\\tlight\" 1 \"from\" [0 0 -1]\n"
            "Surface \"plastic\" # trailing\n  \"Kd\" .5\n\n");
    CHECK(doc.sink.diagnostics.empty());
    CHECK_FALSE(doc.d.hasErrors);
    CHECK(doc.texts() == V{"##RenderMan RIB", "version", "3.04", "# lights", "LightSource", "\"spot\\tlight\"", "1",
                           "\"from\"", "[", "0", "0", "-1", "]", "Surface", "\"plastic\"", "# trailing", "\"Kd\"",
                           ".5"});
    std::vector<std::uint32_t> nl;
    for (const auto& t : doc.d.tokens) nl.push_back(t.newlinesBefore);
    CHECK(nl == std::vector<std::uint32_t>{0, 1, 0, 2, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0});
    CHECK(doc.d.trailingNewlines == 2);
    CHECK(doc.d.tokens[3].kind == SyntaxKind::Comment);
    CHECK(doc.d.tokens[0].kind == SyntaxKind::StructureComment);
    CHECK(doc.d.tokens[16].range == SourceRange{doc.d.file, 7, 3, 114, 118});

    REQUIRE(doc.d.requests.size() == 3);
    const auto& ls = doc.d.requests[1];
    CHECK(ls.id == RequestId::LightSource);
    CHECK(ls.firstToken == 4);
    CHECK(ls.paramsBegin == 7);   // "from"
    CHECK(ls.endToken == 13);
    const auto& surf = doc.d.requests[2];
    CHECK(surf.firstToken == 13);
    CHECK(surf.paramsBegin == 16);   // the comment inside the request belongs to it
    CHECK(surf.endToken == 18);
    CHECK(doc.d.requests[0].endToken == 3);   // "# lights" is between requests
}

TEST_CASE("document: positional split follows the signature", "[document]") {
    Doc doc("Sphere 1 -1 1 360 \"Kd\" 1\nSphere [1 -1 1 360]\nPolygon \"P\" [0 0 0]\nDepthOfField\n"
            "SubdivisionMesh \"loop\" [3] [0 1 2] [\"crease\"] [2 1] [0 1] [1] \"P\" [0 0 0]\nFoo 1 2\n");
    REQUIRE(doc.d.requests.size() == 6);
    CHECK(doc.d.requests[0].paramsBegin == 5);
    CHECK(doc.d.requests[1].paramsBegin == doc.d.requests[1].endToken);
    CHECK(doc.d.requests[2].paramsBegin == doc.d.requests[2].firstToken + 1);
    CHECK(doc.d.requests[3].endToken == doc.d.requests[3].firstToken + 1);
    const auto& sd = doc.d.requests[4];
    CHECK(doc.d.tokens[sd.paramsBegin].text == "\"P\"");
    CHECK_FALSE(doc.d.requests[5].id);
    CHECK(doc.d.hasErrors);   // the unknown request
}

TEST_CASE("document: binary tokens get an owned ASCII spelling", "[document]") {
    auto b = [](std::initializer_list<int> bytes) {
        std::string out;
        for (int x : bytes) out += static_cast<char>(x);
        return out;
    };
    const std::string bin = b({0314, 0000, 0226, 'S', 'p', 'h', 'e', 'r', 'e', 0246, 0000}) +   // define + use Sphere
                            b({0244, 0077, 0200, 0000, 0000}) +                                 // float 1.0
                            b({0200, 0377}) +                                                   // int -1
                            b({0310, 0002, 0000, 0000, 0000, 0000, 0077, 0300, 0000, 0000}) +   // [0 1.5]
                            b({0222, 'K', 'd'});                                                // "Kd"
    Doc doc(bin);
    CHECK(doc.texts() == V{"Sphere", "1.0", "-1", "[0.0 1.5]", "\"Kd\""});
    CHECK(doc.d.tokens[0].binary);
    CHECK(doc.d.tokens[0].range.isBinary());
    CHECK(doc.d.tokens[3].kind == SyntaxKind::FloatArray);
}

TEST_CASE("document: integral binary reals are spelled as reals with the same bits", "[document]") {
    auto b = [](std::initializer_list<int> bytes) {
        std::string out;
        for (int x : bytes) out += static_cast<char>(x);
        return out;
    };
    const std::string bin = b({0244, 0300, 0200, 0000, 0000}) +                          // float -4
                            b({0244, 0200, 0000, 0000, 0000}) +                          // float -0
                            b({0245, 0100, 0010, 0000, 0000, 0000, 0000, 0000, 0000}) +  // double 3
                            b({0205, 0002, 0000}) +                                      // fixed 2.0 (1 fraction byte)
                            b({0310, 0002, 0200, 0000, 0000, 0000, 0100, 0200, 0000, 0000});   // [-0 4]
    Doc doc(bin);
    CHECK(doc.texts() == V{"-4.0", "-0.0", "3.0", "2.0", "[-0.0 4.0]"});
    // Read back as ASCII they are reals again, with the same bits (the sign of zero kept).
    Doc back(doc.texts()[0] + " " + doc.texts()[1] + " " + doc.texts()[2] + " " + doc.texts()[3]);
    REQUIRE(back.d.tokens.size() == 4);
    for (const auto& t : back.d.tokens) CHECK(t.kind == SyntaxKind::Real);
    const float want[] = {-4.0f, -0.0f, 3.0f, 2.0f};
    for (int k = 0; k < 4; ++k) {
        const std::string s = doc.texts()[static_cast<std::size_t>(k)];
        float f = 1;
        std::from_chars(s.data(), s.data() + s.size(), f);
        CHECK(std::bit_cast<std::uint32_t>(f) == std::bit_cast<std::uint32_t>(want[k]));
    }
}

TEST_CASE("document: syntax errors are reported and bytes kept", "[document]") {
    Doc doc("Sides 1\n1e+ Color [1 0 0\nWorldBegin ]\n");
    std::vector<std::string> codes;
    for (const auto& d : doc.sink.diagnostics) codes.emplace_back(diagInfo(d.code).id);
    CHECK(codes == V{"bad-number", "unbalanced-bracket", "unbalanced-bracket"});
    CHECK(doc.d.hasErrors);
    CHECK(doc.texts() == V{"Sides", "1", "1e+", "Color", "[", "1", "0", "0", "WorldBegin", "]"});
    CHECK(doc.d.tokens[2].kind == SyntaxKind::Invalid);
}

namespace {

/// Items as "R<id>|P<paramsBegin>|L<first>-<last>|N<newlines>|tok|tok..." (requests) or
/// "T|L..|N..|tok" (lone tokens), with every token as "kind:text/newlines".
using Items = std::vector<std::string>;

/// Concatenates by appending (`"a" + std::string` trips a false -Wrestrict in g++ 12 -O3).
template <class... Parts>
std::string cat(const Parts&... parts) {
    std::string s;
    auto add = [&s](const auto& p) {
        if constexpr (std::is_arithmetic_v<std::decay_t<decltype(p)>>) s += std::to_string(p);
        else s += p;
    };
    (add(parts), ...);
    return s;
}

std::string tokenText(SyntaxKind k, std::string_view text, std::uint32_t nl) {
    return cat(toString(k), ":", text, "/", nl);
}

struct Streamed {
    Items items;
    std::vector<std::string> diags;
    bool errors = false;
    std::uint32_t trailing = 0;
};

Streamed readItems(const std::string& bytes) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    FileId id = sm.addMemory("d.rib", bytes);
    DocumentReader reader(sm, id, de);
    Streamed s;
    while (const DocumentItem* it = reader.next()) {
        std::string line = it->request ? cat("R", it->id ? requestInfo(*it->id).name : "?", "|P", it->paramsBegin)
                                       : std::string("T");
        line += cat("|L", it->firstLine, "-", it->lastLine, "|N", it->newlinesBefore, "|B", it->begin, "-", it->end);
        for (const ItemToken& t : it->tokens) {
            line += '|';
            line += tokenText(t.kind, it->text(t), t.newlinesBefore);
        }
        s.items.push_back(line);
    }
    CHECK(reader.atEnd());
    s.errors = reader.hasErrors();
    s.trailing = reader.trailingNewlines();
    for (const auto& d : sink.diagnostics)
        s.diags.push_back(cat(diagInfo(d.code).id, "@", d.range.begin));
    return s;
}

/// The same items from the whole Document (float arrays as `[` elements `]`).
Streamed documentItems(const std::string& bytes) {
    Doc doc(bytes);
    Streamed s;
    const auto& toks = doc.d.tokens;
    auto add = [&](std::string& line, const SyntaxToken& t, std::uint32_t& count) {
        if (t.kind != SyntaxKind::FloatArray) {
            line += '|';
            line += tokenText(t.kind, t.text, t.newlinesBefore);
            ++count;
            return;
        }
        std::string_view body = t.text.substr(1, t.text.size() - 2);
        line += '|';
        line += tokenText(SyntaxKind::ArrayBegin, "[", t.newlinesBefore);
        ++count;
        while (!body.empty()) {
            const std::size_t sp = body.find(' ');
            line += '|';
            line += tokenText(SyntaxKind::Real, body.substr(0, sp), 0);
            ++count;
            body = sp == std::string_view::npos ? std::string_view() : body.substr(sp + 1);
        }
        line += '|';
        line += tokenText(SyntaxKind::ArrayEnd, "]", 0);
        ++count;
    };
    std::size_t r = 0;
    for (std::uint32_t t = 0; t < toks.size();) {
        std::string line, body;
        std::uint32_t first = t, end = t + 1, count = 0, params = 0;
        if (r < doc.d.requests.size() && doc.d.requests[r].firstToken == t) {
            const SyntaxRequest& q = doc.d.requests[r++];
            end = q.endToken;
            for (std::uint32_t k = first; k < end; ++k) {
                if (k == q.paramsBegin) params = count;
                add(body, toks[k], count);
            }
            if (q.paramsBegin >= end) params = count;
            line = cat("R", q.id ? requestInfo(*q.id).name : "?", "|P", params);
        } else {
            add(body, toks[t], count);
            line.push_back('T');
        }
        line += cat("|L", toks[first].range.line, "-", toks[end - 1].range.line, "|N", toks[first].newlinesBefore, "|B",
                    toks[first].range.begin, "-", toks[end - 1].range.end);
        s.items.push_back(line + body);
        t = end;
    }
    s.errors = doc.d.hasErrors;
    s.trailing = doc.d.trailingNewlines;
    for (const auto& d : doc.sink.diagnostics)
        s.diags.push_back(cat(diagInfo(d.code).id, "@", d.range.begin));
    return s;
}

void sameAsDocument(const std::string& bytes) {
    const Streamed a = readItems(bytes), b = documentItems(bytes);
    CHECK(a.items == b.items);
    CHECK(a.diags == b.diags);
    CHECK(a.errors == b.errors);
    CHECK(a.trailing == b.trailing);
}

}  // namespace

TEST_CASE("document reader: items, tokens and diagnostics match the whole document", "[document][stream]") {
    sameAsDocument("");
    sameAsDocument("# only a comment\n\n");
    sameAsDocument("##RenderMan RIB\nversion 3.04\n\n# lights\nLightSource \"spot\" 1 \"from\" [0 0 -1]\n"
                   "Surface \"plastic\" # trailing\n  \"Kd\" .5 # after\n# between\n\nSides 2\n# tail\n\n\n");
    sameAsDocument("Sides 1\n1e+ Color [1 0 0\nWorldBegin ]\n");      // errors
    sameAsDocument("1 2 # stray\nSides 1\nFoo 3 \"a\"\nSidez 2\n");      // stray tokens, unknown names
    sameAsDocument("ColorSamples [1 0 0 0 1 0] [1 0 0 0 1 0]\nColor 1 0\nColor [1 0]\n");
    sameAsDocument("Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] # m\nBasis \"bezier\" 3 \"bspline\" 1\n");
    auto b = [](std::initializer_list<int> bytes) {
        std::string out;
        for (int x : bytes) out += static_cast<char>(x);
        return out;
    };
    sameAsDocument(b({0314, 0000, 0226, 'S', 'p', 'h', 'e', 'r', 'e', 0246, 0000, 0244, 0077, 0200, 0000, 0000,
                      0200, 0377, 0310, 0002, 0000, 0000, 0000, 0000, 0077, 0300, 0000, 0000, 0222, 'K', 'd'}) +
                   "\n# c\nSides 1\n" + b({0246, 0000, 0310, 0000}));
}

TEST_CASE("document reader: runs of numbers taken at once keep every token, line and break", "[document][stream]") {
    std::string many;
    for (int k = 0; k < 60; ++k) many += std::to_string(k * 7) + (k % 3 ? ".5 " : " ");
    auto b = [](std::initializer_list<int> bytes) {
        std::string out;
        for (int x : bytes) out += static_cast<char>(x);
        return out;
    };
    // Plain runs, line breaks (LF, CR, CRLF) and comments inside, a run up to the end.
    sameAsDocument("Polygon \"P\" [" + many + "\n" + many + "]\nSides 1\n");
    sameAsDocument("Polygon \"P\" [" + many + "\r" + many + "\r\n  # inside\n" + many + "]\r\n# after\r\nSides 2");
    sameAsDocument("Polygon \"P\" [\n\n" + many + "\n\n]\n\n# c\n");
    // Numbers the fast path leaves to next(): out of range, malformed, over-long.
    sameAsDocument("Polygon \"P\" [" + many + "1e50 " + many + "99999999999999999999 " + many + "1.2.3 " + many + "]\n");
    // A binary number after ASCII ones, and ASCII numbers glued to other bytes.
    sameAsDocument("Polygon \"P\" [" + many + b({0200, 0005}) + " " + many + "]\n");
    sameAsDocument("Polygon \"P\" [" + many + "12]\"st\" [" + many + "\"s\" 3]\n");
    sameAsDocument("Polygon \"P\" [" + many + "12abc " + many + "]\n");
    // The end of input inside a run (unclosed array: an error, still every token).
    sameAsDocument("Polygon \"P\" [" + many + many);
}

TEST_CASE("document: a binary NaN has no ASCII spelling and is an error at its byte offset", "[document]") {
    using namespace std::string_literals;
    // Translate NaN 0 0, then Points "P" with a float array holding a NaN.
    const std::string scalar = "Translate \244\177\300\000\000 0 0\n"s;
    const std::string array = "Points \"P\" \310\002\077\200\000\000\377\300\000\001\n"s;
    for (const auto& [bytes, offset] : {std::pair{scalar, 10u}, std::pair{array, 11u}}) {
        Doc doc(bytes);
        CHECK(doc.d.hasErrors);
        REQUIRE(doc.sink.diagnostics.size() == 1);
        const Diagnostic& e = doc.sink.diagnostics[0];
        CHECK(e.code == DiagCode::NanInAscii);
        CHECK(e.range.isBinary());
        CHECK(e.range.begin == offset);
        // The streaming reader (ribfmt) says the same.
        SourceManager sm;
        CollectingSink sink;
        DiagnosticEngine de(sink, sm);
        DocumentReader reader(sm, sm.addMemory("s.rib", bytes), de);
        while (reader.next()) {
        }
        CHECK(reader.hasErrors());
        REQUIRE(sink.diagnostics.size() == 1);
        CHECK(sink.diagnostics[0].code == DiagCode::NanInAscii);
        CHECK(sink.diagnostics[0].range.begin == offset);
    }
    // Infinity has a spelling that reads back as infinity: no error.
    CHECK_FALSE(Doc("Translate \244\177\200\000\000 0 0\n"s).d.hasErrors);
}
