// SPDX-License-Identifier: Apache-2.0
// Diagnostic catalogue, engine overrides and the text sink's format.
#include <catch2/catch.hpp>

#include <set>
#include <sstream>

#include "rib/diagnostics.hpp"
#include "rib/spelling.hpp"

using namespace rib;

TEST_CASE("diagnostic ids are unique, kebab-case and found by id", "[diagnostics]") {
    std::set<std::string_view> ids;
    std::set<int> codes;
    for (const DiagInfo& d : allDiags()) {
        INFO(d.id);
        CHECK(ids.insert(d.id).second);
        CHECK(codes.insert(static_cast<int>(d.code)).second);
        for (char c : d.id) CHECK(((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'));
        CHECK(findDiag(d.id) == &diagInfo(d.code));
        CHECK_FALSE(d.summary.empty());
    }
    CHECK(findDiag("no-such-rule") == nullptr);
}

TEST_CASE("the engine applies overrides, counts, and --werror", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("a.rib", "Sphere 1 -1 1 360\n");
    CollectingSink sink;
    DiagnosticEngine engine(sink, sources);
    SourceRange r{f, 1, 1, 0, 6};

    engine.report(DiagCode::UnknownRequest, r, "unknown request 'Sphere'");
    REQUIRE(sink.diagnostics.size() == 1);
    CHECK(sink.diagnostics[0].severity == Severity::Error);
    CHECK(sink.diagnostics[0].snippet.text == "Sphere 1 -1 1 360");
    CHECK(engine.errorCount() == 1);

    engine.setSeverity(DiagCode::UnknownRequest, Severity::Warning);
    engine.report(DiagCode::UnknownRequest, r, "again");
    CHECK(sink.diagnostics.back().severity == Severity::Warning);
    CHECK(engine.warningCount() == 1);

    engine.setSeverity(DiagCode::UnknownRequest, std::nullopt);
    engine.report(DiagCode::UnknownRequest, r, "dropped");
    CHECK(sink.diagnostics.size() == 2);

    engine.setWarningsAsErrors(true);
    engine.report(DiagCode::IntegerOverflow, r, "big");
    CHECK(sink.diagnostics.back().severity == Severity::Error);
    CHECK(engine.count(DiagCode::UnknownRequest) == 2);
}

TEST_CASE("the text sink prints file:line:col, the line and a caret", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("scene.rib", "WorldBegin\n  Sphere 1 -1 1 360\n");
    std::ostringstream out;
    TextSink sink(out, sources);
    DiagnosticEngine engine(sink, sources);
    engine.report(DiagCode::UnknownRequest, SourceRange{f, 2, 3, 13, 19}, "unknown request",
                  {DiagnosticNote{SourceRange{f, 1, 1, 0, 10}, "world opened here"}});
    CHECK(out.str() ==
          "scene.rib:2:3: error: unknown request [unknown-request]\n"
          "    Sphere 1 -1 1 360\n"
          "    ^~~~~~\n"
          "scene.rib:1:1: note: world opened here\n"
          "  WorldBegin\n"
          "  ^~~~~~~~~~\n");
}

TEST_CASE("binary positions print a byte offset", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("scene.ribb", std::string("\xA6\x07", 2));
    std::ostringstream out;
    TextSink sink(out, sources);
    DiagnosticEngine engine(sink, sources);
    engine.report(DiagCode::BinaryUndefinedRequest, SourceRange{f, 0, 0, 0, 2}, "request code 7 is not defined");
    CHECK(out.str() == "scene.ribb:@0: error: request code 7 is not defined [binary-undefined-request]\n");
}

TEST_CASE("display text escapes control bytes, invalid UTF-8 and terminal code points", "[diagnostics]") {
    CHECK(displayText("plain ascii\tand tab") == "plain ascii\tand tab");
    CHECK(displayText("caf\xC3\xA9 \xE2\x80\xA6") == "caf\xC3\xA9 \xE2\x80\xA6");   // well-formed UTF-8 kept
    CHECK(displayText("\x1b[31mred\x07\n\r\x7f") == "\\x1B[31mred\\x07\\x0A\\x0D\\x7F");
    CHECK(displayText(std::string_view("a\0b", 3)) == "a\\x00b");
    CHECK(displayText("\xFF\xC3(") == "\\xFF\\xC3(");                  // invalid and truncated sequences
    CHECK(displayText("\xC0\xAF") == "\\xC0\\xAF");                    // overlong '/'
    CHECK(displayText("\xED\xA0\x80") == "\\xED\\xA0\\x80");            // a surrogate
    CHECK(displayText("\xC2\x9B" "2J") == "\\u{009B}2J");              // C1 CSI
    CHECK(displayText("\xE2\x80\xAE" "cba") == "\\u{202E}cba");        // right-to-left override
    CHECK(displayText("\xF0\x9F\x98\x80") == "\xF0\x9F\x98\x80");
    CHECK(displayText("\xF4\x90\x80\x80") == "\\xF4\\x90\\x80\\x80");   // above U+10FFFF
}

TEST_CASE("messages and snippets reach every sink escaped", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("es\x1b" "c.rib", "Surface \"\x1b]0;title\x07\" \xFF\n");
    std::ostringstream out;
    TextSink sink(out, sources);
    DiagnosticEngine engine(sink, sources);
    engine.report(DiagCode::UnknownRequest, SourceRange{f, 1, 9, 8, 20}, "shader '\x1b]0;title\x07' \xFF",
                  {DiagnosticNote{SourceRange{f, 1, 22, 21, 22}, "byte \xFF here"}});
    CHECK(out.str() ==
          "es\\x1Bc.rib:1:9: error: shader '\\x1B]0;title\\x07' \\xFF [unknown-request]\n"
          "  Surface \"\\x1B]0;title\\x07\" \\xFF\n"
          "          ^~~~~~~~~~~~~~~~~~\n"   // the 12 bytes take 18 columns escaped
          "es\\x1Bc.rib:1:22: note: byte \\xFF here\n"
          "  Surface \"\\x1B]0;title\\x07\" \\xFF\n"
          "                             ^~~~\n");
}

TEST_CASE("a long line is shown as a window around the caret, at bounded cost", "[diagnostics]") {
    SourceManager sources;
    std::string line = "PointsPolygons [3] [0 1 2] \"P\" [";
    while (line.size() < 10'000'000) line += "0.25 ";
    const std::size_t bad = line.size();
    line += "oops ]\n";
    FileId f = sources.addMemory("mesh.rib", line);
    const std::uint32_t col = static_cast<std::uint32_t>(bad + 1);
    const std::optional<Snippet> s = snippetOf(sources, SourceRange{f, 1, col, bad, bad + 4});
    REQUIRE(s);
    // Left cut, the caret a third in, the line's end in view.
    CHECK(s->text.rfind("\xE2\x80\xA6", 0) == 0);
    CHECK(s->text.size() <= kSnippetWindow + 6);
    CHECK(s->text.substr(s->caret, s->width) == "oops");
    CHECK(s->text.substr(s->caret) == "oops ]");

    std::ostringstream out;
    TextSink sink(out, sources);
    DiagnosticEngine engine(sink, sources);
    engine.report(DiagCode::UnexpectedToken, SourceRange{f, 1, col, bad, bad + 4}, "unexpected");
    CHECK(out.str().size() < 600);
    const std::string text = out.str();
    const std::size_t l2 = text.find('\n') + 1, l3 = text.find('\n', l2) + 1;
    // The caret line puts '^' under the 'o' of "oops" (the ellipsis is one column).
    const std::string_view shown = std::string_view(text).substr(l2, l3 - l2);
    const std::string_view caret = std::string_view(text).substr(l3);
    CHECK(caret.find('^') == shown.find("oops") - 2);   // "…" is 3 bytes, 1 column

    // The middle of the line: cut on both sides.
    const std::optional<Snippet> mid = snippetOf(sources, SourceRange{f, 1, 5'000'001, 5'000'000, 5'000'001});
    REQUIRE(mid);
    CHECK(mid->text.rfind("\xE2\x80\xA6", 0) == 0);
    CHECK(mid->text.substr(mid->text.size() - 3) == "\xE2\x80\xA6");
    CHECK(mid->text.size() == kSnippetWindow + 6);
}

TEST_CASE("a short line is shown whole, and a long message is cut", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("a.rib", std::string(150, 'x') + "\n");
    const std::optional<Snippet> s = snippetOf(sources, SourceRange{f, 1, 100, 99, 101});
    REQUIRE(s);
    CHECK(s->text == std::string(150, 'x'));
    CHECK(s->caret == 99);
    CHECK(s->width == 2);

    CollectingSink sink;
    DiagnosticEngine engine(sink, sources);
    engine.report(DiagCode::UnknownRequest, SourceRange{f, 1, 1, 0, 1}, std::string(5000, 'y'));
    REQUIRE(sink.diagnostics.size() == 1);
    CHECK(sink.diagnostics[0].message == std::string(DiagnosticEngine::kMaxMessageBytes, 'y') + "\xE2\x80\xA6");
}

TEST_CASE("repeats of one code on one line are held back after a few", "[diagnostics]") {
    SourceManager sources;
    FileId f = sources.addMemory("a.rib", "Points \"P\" [1e39 1e39 1e39]\nPoints\n");
    CollectingSink sink;
    DiagnosticEngine engine(sink, sources);
    for (std::uint32_t i = 0; i < 100; ++i)
        engine.report(DiagCode::NumberOutOfRange, SourceRange{f, 1, 13, 12, 16}, "beyond the float range");
    engine.report(DiagCode::UnknownRequest, SourceRange{f, 1, 1, 0, 6}, "another code on the line");
    engine.report(DiagCode::NumberOutOfRange, SourceRange{f, 2, 1, 28, 34}, "the next line counts afresh");
    REQUIRE(sink.diagnostics.size() == DiagnosticEngine::kRepeatsShown + 3);
    CHECK(sink.diagnostics[DiagnosticEngine::kRepeatsShown].message ==
          "more [number-out-of-range] findings on this line are counted but not shown");
    CHECK(sink.diagnostics[DiagnosticEngine::kRepeatsShown + 1].code == DiagCode::UnknownRequest);
    CHECK(sink.diagnostics.back().message == "the next line counts afresh");
    CHECK(engine.warningCount() == 101);   // every finding still counts for the exit status
    CHECK(engine.count(DiagCode::NumberOutOfRange) == 101);
}
