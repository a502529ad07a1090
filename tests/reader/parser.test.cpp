// SPDX-License-Identifier: Apache-2.0
// Parser: binding to the request table, parameter lists, Declare, recovery, archives.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "reader_helpers.hpp"

using namespace rib;
using rib::test::parseText;
using V = std::vector<std::string>;

TEST_CASE("positional arguments bind to the signature's kinds", "[parser]") {
    auto p = parseText(
        "Format 640 480 1\n"                       // I I F (int literal converted for F)
        "Sphere 1 -1 1 360\n"                      // F4 bare
        "Sphere [1 -1 1 360]\n"                    // F4 bracketed
        "Color [1 0 0.5]\n"                        // C bracketed
        "Color 1 0 0.5\n"                          // C bare
        "ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1]\n"
        "Bound -1 1 -1 1 -1 1\n"                   // BA bare
        "LightSource \"pointlight\" 1\n"           // S H (int handle)
        "LightSource \"spotlight\" \"key\"\n"      // S H (string handle)
        "GeneralPolygon [4] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]\n"
        "Basis \"bezier\" 3 [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] 3\n"
        "MotionBegin [0 1]\n"
        "DepthOfField\n"                           // optional tail absent
        "DepthOfField 8 0.1 10\n");
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"Format i:640 i:480 f:1",
                       "Sphere f[1 -1 1 360]",
                       "Sphere f[1 -1 1 360]",
                       "Color f[1 0 0.5]",
                       "Color f[1 0 0.5]",
                       "ConcatTransform f[1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1]",
                       "Bound f[-1 1 -1 1 -1 1]",
                       "LightSource s:\"pointlight\" i:1",
                       "LightSource s:\"spotlight\" s:\"key\"",
                       "GeneralPolygon i[4] \"P\"{vertex point}=f[0 0 0 1 0 0 1 1 0 0 1 0]",
                       "Basis s:\"bezier\" i:3 f[1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1] i:3",
                       "MotionBegin f[0 1]",
                       "DepthOfField",
                       "DepthOfField f:8 f:0.1 f:10"});
}

TEST_CASE("SubdivisionMesh optional tail, present or absent", "[parser]") {
    auto p = parseText(
        "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]\n"
        "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"crease\"] [2 1] [0 1] [2.5] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]\n"
        "SubdivisionMesh \"loop\" [3] [0 1 2] [] [] [] [] \"P\" [0 0 0 1 0 0 1 1 0]\n");
    CHECK(p.diags.empty());
    CHECK(p.lines ==
          V{"SubdivisionMesh s:\"catmull-clark\" i[4] i[0 1 2 3] \"P\"{vertex point}=f[0 0 0 1 0 0 1 1 0 0 1 0]",
            "SubdivisionMesh s:\"catmull-clark\" i[4] i[0 1 2 3] s[\"crease\"] i[2 1] i[0 1] f[2.5] "
            "\"P\"{vertex point}=f[0 0 0 1 0 0 1 1 0 0 1 0]",
            "SubdivisionMesh s:\"loop\" i[3] i[0 1 2] s[] i[] i[] f[] \"P\"{vertex point}=f[0 0 0 1 0 0 1 1 0]"});
}

TEST_CASE("parameter lists: bare values, inline declarations, conversion", "[parser]") {
    auto p = parseText(
        "Surface \"plastic\" \"Kd\" 0.5 \"Ks\" [1] \"texturename\" \"a.tx\" \"uniform color Kd2\" [1 0 0]\n"
        "Option \"limits\" \"bucketsize\" [16 16]\n"
        "Attribute \"user\" \"float[2] st2\" [0 1] \"unknown\" 3 \"string[2] names\" [\"a\" \"b\"]\n"
        "Surface \"s\" \"Kd\" []\n");
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"Surface s:\"plastic\" \"Kd\"{uniform float}=f[0.5] \"Ks\"{uniform float}=f[1] "
                       "\"texturename\"{uniform string}=s[\"a.tx\"] \"uniform color Kd2\"{uniform color}=f[1 0 0]",
                       "Option s:\"limits\" \"bucketsize\"{uniform int[2]}=i[16 16]",
                       "Attribute s:\"user\" \"float[2] st2\"{float[2]}=f[0 1] \"unknown\"{?}=i[3] "
                       "\"string[2] names\"{string[2]}=s[\"a\" \"b\"]",
                       "Surface s:\"s\" \"Kd\"{uniform float}=f[]"});
}

TEST_CASE("Declare updates the declaration table for later requests", "[parser]") {
    auto p = parseText(
        "Surface \"s\" \"foo\" 1\n"
        "Declare \"foo\" \"uniform float\"\n"
        "Surface \"s\" \"foo\" 1\n"
        "Declare \"foo\" \"varying string\"\n"
        "Surface \"s\" \"foo\" \"x\"\n");
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"Surface s:\"s\" \"foo\"{?}=i[1]", "Declare s:\"foo\" s:\"uniform float\"",
                       "Surface s:\"s\" \"foo\"{uniform float}=f[1]", "Declare s:\"foo\" s:\"varying string\"",
                       "Surface s:\"s\" \"foo\"{varying string}=s[\"x\"]"});
}

TEST_CASE("ColorSamples changes the Color argument count", "[parser]") {
    auto p = parseText("ColorSamples [1 0 0 0 1 0] [1 0 0 1 0 0]\nColor [0.5 0.25]\nColor 1 0 0\n");
    CHECK(p.where() == V{"argument-count 3:11"});   // after ColorSamples 2, the third float is extra
    CHECK(p.lines == V{"ColorSamples f[1 0 0 0 1 0] f[1 0 0 1 0 0]", "Color f[0.5 0.25]"});
}

TEST_CASE("ColorSamples sets the Opacity count too, bare or bracketed, the last one wins", "[parser]") {
    auto p = parseText(
        "ColorSamples [0.3 0.3 0.3] [1 1 1]\nOpacity 0.5\nColor [0.25]\nOpacity [1 2]\n"
        "ColorSamples [1 0 0 0 1 0] [1 0 0 1 0 0]\nOpacity 0.5 0.75 Surface \"plastic\"\n");
    CHECK(p.where() == V{"argument-count 4:9"});
    CHECK(p.lines == V{"ColorSamples f[0.3 0.3 0.3] f[1 1 1]", "Opacity f[0.5]", "Color f[0.25]",
                       "ColorSamples f[1 0 0 0 1 0] f[1 0 0 1 0 0]", "Opacity f[0.5 0.75]", "Surface s:\"plastic\""});
}

TEST_CASE("integral reals where integers are required: accepted with a warning", "[parser]") {
    auto p = parseText("Format 800.0 600.0 1.0\nSides 1.5\nSides 2\n");
    CHECK(p.where() == V{"real-for-integer 1:8", "real-for-integer 1:14", "argument-type 2:7"});
    CHECK(p.lines == V{"Format i:800 i:600 f:1", "Sides i:2"});
    CHECK(diagInfo(DiagCode::RealForInteger).severity == Severity::Warning);
}

TEST_CASE("argument count and type errors name the position and skip the request", "[parser]") {
    auto p = parseText(
        "Sphere 1 -1 1\n"            // too few floats
        "Translate 1 2 3 4\n"        // one too many
        "Surface 3\n"                // type
        "WorldBegin 1\n"             // takes nothing
        "Rotate 90 0 0 1\n");
    CHECK(p.where() == V{"argument-count 1:8", "argument-count 2:17", "argument-type 3:9", "argument-count 4:12"});
    CHECK(p.lines == V{"Rotate f:90 f:0 f:0 f:1"});
    CHECK_FALSE(p.ok);
}

TEST_CASE("parameter list syntax errors", "[parser]") {
    auto p = parseText("Surface \"s\" \"Kd\" 1 2\nSurface \"s\" \"Kd\"\nSides 1\n");
    CHECK(p.where() == V{"parameter-syntax 1:20", "parameter-syntax 2:13"});
    CHECK(p.lines == V{"Sides i:1"});
}

TEST_CASE("array errors: unbalanced, nested, mixed", "[parser]") {
    auto p = parseText("Color [1 0 0\nSides 1\nColor 1 0 0]\nColor [[1 0 0]]\nSurface \"s\" \"a\" [1 \"x\"]\nSides 2\n");
    CHECK(p.where() == V{"unbalanced-bracket 1:7", "unbalanced-bracket 3:12", "nested-array 4:8", "mixed-array 5:20"});
    CHECK(p.lines == V{"Sides i:1", "Sides i:2"});
}

TEST_CASE("unknown requests suggest a near name and are skipped", "[parser]") {
    auto p = parseText("TransforBegin\nFoo 1 2 \"x\"\nTransformBegin\n");
    REQUIRE(p.diags.size() == 2);
    CHECK(p.where() == V{"unknown-request 1:1", "unknown-request 2:1"});
    CHECK(p.diags[0].message == "unknown request 'TransforBegin'; did you mean 'TransformBegin'?");
    CHECK(p.lines == V{"TransformBegin"});
}

TEST_CASE("NaN and Inf are not RIB numbers", "[parser]") {
    auto p = parseText("Rotate NaN 0 1 0\nRotate 1 0 1 0\nScale inf 1 1\n");
    CHECK(p.where() == V{"not-a-number 1:8", "not-a-number 3:7"});
    CHECK(p.lines == V{"Rotate f:1 f:0 f:1 f:0"});
}

TEST_CASE("recovery: one error per broken request, then the next request", "[parser]") {
    auto p = parseText("Sides - 1e+ \"unterminated\nSides 2\n");
    CHECK(p.where() == V{"bad-number 1:7", "unterminated-string 1:13"});
    p = parseText("Sides -x 1e+\nSides 2\n");
    CHECK(p.where() == V{"bad-number 1:7"});
    CHECK(p.lines == V{"Sides i:2"});
    p = parseText("1 2 [3] WorldBegin\n");   // stray values before any request: one error
    CHECK(p.where() == V{"unexpected-token 1:1"});
    CHECK(p.lines == V{"WorldBegin"});
}

TEST_CASE("maxErrors stops the parse", "[parser]") {
    ParseOptions o;
    o.maxErrors = 2;
    auto p = parseText("Foo\nBar\nBaz\nSides 1\n", o);
    CHECK(p.where() == V{"unknown-request 1:1", "unknown-request 2:1", "too-many-errors 2:1"});
    CHECK(p.lines.empty());
}

TEST_CASE("integer overflow is a warning where an integer is used", "[parser]") {
    auto p = parseText("FrameBegin 4294967295\nClipping 1 10000000000\n");
    CHECK(p.where() == V{"integer-overflow 1:12"});
    CHECK(p.lines == V{"FrameBegin i:-1", "Clipping f:1 f:1e+10"});
}

TEST_CASE("real literals beyond float range warn and become infinite", "[parser]") {
    auto p = parseText("Clipping 1 1e39\n");
    CHECK(p.where() == V{"number-out-of-range 1:12"});
    CHECK(p.lines == V{"Clipping f:1 f:inf"});
}

TEST_CASE("comments are forwarded in order, after the request they follow", "[parser]") {
    test::RecordingOptions rec;
    rec.comments = true;
    auto p = parseText("##RenderMan RIB\n# a\nWorldBegin # b\n# c\nSphere 1 -1 1 360 # d\nWorldEnd", {}, rec);
    CHECK(p.lines == V{"##RenderMan RIB", "# a", "WorldBegin", "# b", "# c", "Sphere f[1 -1 1 360]", "# d",
                       "WorldEnd"});
}

TEST_CASE("rawBackslashes reaches strings through ParseOptions", "[parser]") {
    ParseOptions o;
    o.rawBackslashes = true;
    CHECK(parseText("Surface \"C:\\tex\\n.sl\"", o).lines == V{"Surface s:\"C:\\\\tex\\\\n.sl\""});
    CHECK(parseText("Surface \"C:\\tex\\n.sl\"").lines == V{"Surface s:\"C:\\tex\\n.sl\""});
}

TEST_CASE("call ranges cover the request, values carry their ranges", "[parser]") {
    struct H : RequestHandler {
        std::vector<Call> calls;
        std::vector<SourceRange> ranges;
        void request(const Call& c) override {
            ranges.push_back(c.range);
            ranges.push_back(c.nameRange);
            for (const auto& a : c.args) ranges.push_back(a.range);
            for (const auto& p : c.params) {
                ranges.push_back(p.tokenRange);
                ranges.push_back(p.value.range);
            }
        }
    } h;
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    FileId id = sm.addMemory("r.rib", "WorldBegin\n  Sphere 1 -1\n 1 360 \"Kd\" [ 1 ]\n");
    REQUIRE(parse(sm, id, h, de));
    REQUIRE(h.ranges.size() == 7);
    CHECK(h.ranges[2] == SourceRange{id, 2, 3, 13, 42});      // Sphere ... ]
    CHECK(h.ranges[3] == SourceRange{id, 2, 3, 13, 19});      // name
    CHECK(h.ranges[4] == SourceRange{id, 2, 10, 20, 31});     // the 4 bare floats
    CHECK(h.ranges[5] == SourceRange{id, 3, 8, 32, 36});      // "Kd"
    CHECK(h.ranges[6] == SourceRange{id, 3, 13, 37, 42});     // [ 1 ]
}

namespace {
using test::TempDir;

}  // namespace

TEST_CASE("ReadArchive is followed relative to the including file and search paths", "[parser][archive]") {
    TempDir d;
    d.write("main.rib", "WorldBegin\nReadArchive \"sub/a.rib\"\nOption \"searchpath\" \"archive\" \"lib:&\"\n"
                        "ReadArchive \"b.rib\"\nWorldEnd\n");
    d.write("sub/a.rib", "Sphere 1 -1 1 360\nReadArchive \"c.rib\"\n");
    d.write("sub/c.rib", "Sides 1\n");
    d.write("lib/b.rib", "Sides 2\n");
    auto p = test::parseFollowingArchives(d.path / "main.rib");
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"> begin 0", "WorldBegin", "> begin 1", "Sphere f[1 -1 1 360]", "> begin 2", "Sides i:1",
                       "< end 2", "< end 1", "Option s:\"searchpath\" \"archive\"{uniform string}=s[\"lib:&\"]",
                       "> begin 3", "Sides i:2", "< end 3", "WorldEnd", "< end 0"});
}

TEST_CASE("ReadArchive: not found, cycles, depth limit, inline archives", "[parser][archive]") {
    TempDir d;
    d.write("missing.rib", "ReadArchive \"nope.rib\"\nSides 1\n");
    auto p = test::parseFollowingArchives(d.path / "missing.rib");
    CHECK(p.where() == V{"archive-not-found 1:13"});
    REQUIRE(p.diags.size() == 1);
    CHECK(p.diags[0].notes.size() == 1);
    CHECK(p.lines == V{"> begin 0", "Sides i:1", "< end 0"});

    d.write("a.rib", "Sides 1\nReadArchive \"b.rib\"\n");
    d.write("b.rib", "Sides 2\nReadArchive \"a.rib\"\n");
    p = test::parseFollowingArchives(d.path / "a.rib");
    CHECK(p.where() == V{"archive-cycle 2:13"});
    CHECK(p.lines == V{"> begin 0", "Sides i:1", "> begin 1", "Sides i:2", "< end 1", "< end 0"});

    d.write("self.rib", "ReadArchive \"self2.rib\"\n");
    d.write("self2.rib", "ReadArchive \"self3.rib\"\n");
    d.write("self3.rib", "Sides 3\n");
    ParseOptions o;
    o.archiveBudget.maxDepth = 1;
    p = test::parseFollowingArchives(d.path / "self.rib", o);
    CHECK(p.where() == V{"archive-depth 1:13"});

    d.write("inline.rib", "ArchiveBegin \"box\"\nSides 1\nArchiveEnd\nReadArchive \"box\"\n");
    p = test::parseFollowingArchives(d.path / "inline.rib");
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"> begin 0", "ArchiveBegin s:\"box\"", "Sides i:1", "ArchiveEnd", "ReadArchive s:\"box\"",
                       "< end 0"});
}

TEST_CASE("ReadArchive: undefined variables are passed on, zip members are read", "[parser][archive]") {
    TempDir d;
    d.write("m.rib", "ReadArchive \"${MATDIR}/x.rib\"\nReadArchive \"$HOME/y.rib\"\n"
                     "ReadArchive \"geo.zip!a.rib\"\nReadArchive \"gone.zip!b.rib\"\nSides 1\n");
    d.write("geo.zip", "PK not really a zip");
    ParseOptions o;
    o.search.environment = [](std::string_view) { return std::optional<std::string>{}; };   // nothing defined
    auto p = test::parseFollowingArchives(d.path / "m.rib", o);
    CHECK(p.where() == V{"archive-read-error 3:13", "archive-not-found 4:13"});
    REQUIRE(p.diags.size() == 2);
    CHECK(p.diags[1].message == "cannot find zip archive 'gone.zip' (for 'gone.zip!b.rib')");
    REQUIRE(p.diags[1].notes.size() == 1);
    CHECK(p.diags[1].notes[0].message == "tried '" + (d.path / "gone.zip").string() + "'");
    CHECK(p.lines == V{"> begin 0", "ReadArchive s:\"${MATDIR}/x.rib\"", "ReadArchive s:\"$HOME/y.rib\"", "Sides i:1",
                       "< end 0"});
}

TEST_CASE("resolveArchive replaces the default lookup", "[parser][archive]") {
    TempDir d;
    d.write("m.rib", "ReadArchive \"virtual:thing\"\n");
    d.write("real.rib", "Sides 2\n");
    ParseOptions o;
    std::string asked;
    o.resolveArchive = [&](std::string_view name, FileId) -> std::optional<std::filesystem::path> {
        asked = std::string(name);
        return d.path / "real.rib";
    };
    auto p = test::parseFollowingArchives(d.path / "m.rib", o);
    CHECK(asked == "virtual:thing");
    CHECK(p.lines == V{"> begin 0", "> begin 1", "Sides i:2", "< end 1", "< end 0"});
}

TEST_CASE("ReadArchive is passed through when not following", "[parser][archive]") {
    CHECK(parseText("ReadArchive \"x.rib\"\n").lines == V{"ReadArchive s:\"x.rib\""});
}

TEST_CASE("ArchiveSearch: candidates in order", "[parser][archive]") {
    ArchiveSearch s;
    s.currentDirectory = "/work";
    s.extraPaths = {"/opt/x"};
    s.setSearchPath("/a:b");
    s.setSearchPath("/c:&:@");
    auto c = s.candidates("f.rib", "/scene/main.rib");
    CHECK(c == std::vector<std::filesystem::path>{"/c/f.rib", "/a/f.rib", "/work/b/f.rib", "/scene/b/f.rib",
                                                  "/work/f.rib", "/scene/f.rib", "/opt/x/f.rib"});
    CHECK(s.candidates("/abs.rib", "/scene/main.rib") == std::vector<std::filesystem::path>{"/abs.rib"});
}

TEST_CASE("repeats of one finding are grouped per request, across its lines", "[parser][diagnostics]") {
    // 100 out-of-range values of one request on 100 lines, then one in the next request.
    std::string text = "Points \"P\" [\n";
    for (int i = 0; i < 100; ++i) text += "1e39 0 0\n";
    text += "]\nPoints \"P\" [1e39 0 0]\n";
    SourceManager sources;
    const FileId f = sources.addMemory("mesh.rib", text);
    CollectingSink sink;
    DiagnosticEngine engine(sink, sources);
    test::RecordingHandler h;
    parse(sources, f, h, engine);
    REQUIRE(sink.diagnostics.size() == DiagnosticEngine::kRepeatsShown + 2);
    CHECK(sink.diagnostics[DiagnosticEngine::kRepeatsShown].message ==
          "more [number-out-of-range] findings in this request are counted but not shown");
    CHECK(sink.diagnostics.back().range.line == 103);   // the next request starts afresh
    CHECK(engine.count(DiagCode::NumberOutOfRange) == 101);
    CHECK(engine.warningCount() == 101);
}
