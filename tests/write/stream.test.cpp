// SPDX-License-Identifier: Apache-2.0
// The streaming formatter: same bytes as the whole-document formatter, over moving windows
// (gzip input decoded 1 MiB at a time), with --lines, and its output/input comparison.
#include <catch2/catch.hpp>

#include "corpus.hpp"
#include "write_test_util.hpp"

using namespace rib;
using namespace rib::test;

namespace {

std::string gzip(std::string_view bytes) {
    std::string out;
    StringSink inner(out);
    GzipSink gz(inner, 1);
    gz.write(bytes);
    gz.close();
    return out;
}

struct Streamed {
    std::string text;
    FormatResult result;
};

/// formatStream over in-memory bytes (gzip is detected and streamed).
Streamed stream(const std::string& bytes, const FormatStyle& style, FormatRun run = {}, bool sink = true) {
    SourceManager sm;
    CollectingSink diagSink;
    DiagnosticEngine diags(diagSink, sm);
    FileId id = sm.addMemory("mem.rib", bytes);
    DocumentReader reader(sm, id, diags);
    Streamed s;
    StringSink os(s.text);
    s.result = formatStream(reader, sink ? &os : nullptr, style, run);
    return s;
}

/// A file of `n` copies of `unit` (each with its own lines, so the copies are independent).
std::string repeat(const std::string& unit, std::size_t minBytes) {
    std::string s;
    while (s.size() < minBytes) s += unit;
    return s;
}

}  // namespace

TEST_CASE("stream: the streaming formatter writes what the document formatter writes", "[write][stream]") {
    FormatStyle narrow;
    narrow.width = 30;
    FormatStyle norm;
    norm.normaliseNumbers = true;
    const std::string in =
        "##RenderMan RIB\n# head\nWorldBegin # trailing\n\n\n  AttributeBegin\n"
        "Declare \"w\" \"uniform point\"\nSurface \"plastic\" # inside\n \"Kd\" 0.50 \"w\" [1 2 3 4 5 6]\n"
        "PointsPolygons [3] [0 1 2] \"P\" [0 0 0 1 0 0 1 1 0] # after\n# between\n"
        "AttributeEnd\nWorldEnd\n# tail\n\n";
    for (const FormatStyle& style : {FormatStyle{}, narrow, norm}) {
        bool e1 = true, e2 = true;
        const std::string whole = formatWhole(in, style, &e1);
        CHECK_FALSE(e1);
        CHECK(format(in, style, &e2) == whole);
        CHECK_FALSE(e2);
        const LineRange ranges[] = {{4, 8}, {12, 12}};
        for (const LineRange& r : ranges) {
            CAPTURE(r.first, r.last);
            const LineRange one[] = {r};
            CHECK(format(in, style, nullptr, one) == formatWhole(in, style, nullptr, one));
        }
    }
    // Binary float arrays come as elements; the document spells them as one token.
    std::string bin = "Color ";
    bin += '\310';
    bin += '\003';
    const unsigned char one[4] = {0x3F, 0x80, 0, 0};   // 1.0f
    for (int k = 0; k < 3; ++k) bin.append(reinterpret_cast<const char*>(one), 4);
    bin += "\nSides 1\n";
    CHECK(format(bin, FormatStyle{}) == "Color [1.0 1.0 1.0]\nSides 1\n");
    CHECK(formatWhole(bin, FormatStyle{}) == format(bin, FormatStyle{}));
}

TEST_CASE("stream: moving windows over a large input give the same bytes", "[write][stream]") {
    const std::string unit =
        "AttributeBegin # a\n  Declare \"st2\" \"varying float[2]\"\n"
        "  Patch \"bilinear\" \"P\" [0 0 0 1 0 0 0 1 0 1 1 0] \"st2\" [0 0 1 0 0 1 1 1]\n"
        "# between\n\n\nSurface   \"matte\"\nAttributeEnd\n";
    const std::string big = repeat(unit, std::size_t{3} << 20);   // three 1 MiB windows
    FormatStyle narrow;
    narrow.width = 40;
    for (const FormatStyle& style : {FormatStyle{}, narrow}) {
        const std::string whole = formatWhole(big, style);
        REQUIRE(whole.size() > (std::size_t{2} << 20));
        const Streamed s = stream(gzip(big), style);
        CHECK_FALSE(s.result.hasErrors);
        CHECK(s.text == whole);
        // --lines across window boundaries: only those lines change.
        const LineRange ranges[] = {{100, 120}, {30000, 30050}, {70000, 70003}};
        FormatRun run;
        run.lines = ranges;
        CHECK(stream(gzip(big), style, run).text == formatWhole(big, style, nullptr, ranges));
        // Comparison with the input as both stream.
        FormatRun cmp;
        cmp.compare = true;
        CHECK(stream(gzip(big), style, cmp).result.changed);
        CHECK_FALSE(stream(gzip(whole), style, cmp).result.changed);
        CHECK_FALSE(stream(whole, style, cmp).result.changed);
        cmp.stopAtChange = true;
        const Streamed stopped = stream(gzip(big), style, cmp);
        CHECK(stopped.result.changed);
        CHECK(stopped.text.size() < whole.size());   // stopped writing at the difference
        // Changed only at the very end, or only by a missing final newline.
        std::string late(whole, 0, whole.size() - 12);
        late.push_back(' ');
        late.append(whole, whole.size() - 12);
        CHECK(stream(gzip(late), style, cmp).result.changed);
        CHECK(stream(whole.substr(0, whole.size() - 1), style, cmp).result.changed);
        CHECK(stream(whole + "\n", style, cmp).result.changed);
        // Binary input over moving windows: float arrays, string definitions, requests.
        const std::string bin = convert(big, true);
        REQUIRE(bin.size() > (std::size_t{1} << 20));   // more than one window
        const std::string binWhole = formatWhole(bin, style);
        const Streamed b = stream(gzip(bin), style);
        CHECK(b.result.binary);
        CHECK_FALSE(b.result.hasErrors);
        CHECK(b.text == binWhole);
        CHECK(transcribe(b.text).text == transcribe(big).text);
    }
}

TEST_CASE("stream: every shared corpus file formats the same streamed and whole", "[write][stream][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    FormatStyle narrow;
    narrow.width = 40;
    narrow.normaliseNumbers = true;
    std::size_t files = 0;
    for (const auto& path : sharedRibFiles()) {
        CAPTURE(path.string());
        const std::string bytes = readFile(path);
        SourceManager sm;
        FileId id = sm.addMemory("x", bytes);
        const std::string decoded(*sm.contents(id));
        for (const FormatStyle& style : {FormatStyle{}, narrow}) {
            bool errors = false;
            const std::string whole = formatWhole(decoded, style, &errors);
            const Streamed s = stream(bytes, style);
            CHECK(s.result.hasErrors == errors);
            if (errors) continue;
            CHECK(s.text == whole);
            CHECK(stream(gzip(decoded), style).text == whole);
            const LineRange ranges[] = {{3, 9}, {40, 41}};
            CHECK(format(decoded, style, nullptr, ranges) == formatWhole(decoded, style, nullptr, ranges));
            FormatRun cmp;
            cmp.compare = true;
            CHECK(stream(decoded, style, cmp, false).result.changed == (whole != decoded));
            CHECK_FALSE(stream(whole, style, cmp, false).result.changed);
        }
        ++files;
    }
    CHECK(files > 50);
}
