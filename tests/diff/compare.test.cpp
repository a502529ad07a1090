// SPDX-License-Identifier: Apache-2.0
// librib::diff: what compare() reports between two inputs, and what it normalises away.
#include <catch2/catch.hpp>

#include <bit>
#include <filesystem>
#include <string>
#include <vector>

#include "corpus.hpp"
#include "rib/diff/diff.hpp"
#include "rib/diff/image.hpp"
#include "rib/document.hpp"
#include "rib/write/format.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/writer.hpp"

using namespace rib;
namespace fs = std::filesystem;

namespace {

fs::path diffCorpus(const std::string& name) {
    const fs::path p = test::projectCorpus() / "diff" / name;
    REQUIRE(fs::is_regular_file(p));   // a missing input fails, it never passes
    return p;
}

class Collecting final : public diff::ChangeSink {
public:
    void change(const diff::Change& c) override { changes.push_back(c); }
    std::vector<diff::Change> changes;
};

struct Result {
    diff::Summary summary;
    std::vector<diff::Change> changes;
    std::size_t errors = 0;
    std::vector<std::string> lines() const {
        std::vector<std::string> out;
        for (const auto& c : changes) out.push_back(diff::formatChange(c));
        return out;
    }
};

/// One input: a file, or bytes in memory (named `name`).
struct Source {
    fs::path path;
    std::string name, bytes;
};

Result run(const Source& a, const Source& b, const diff::Options& options = {}, bool follow = false) {
    SourceManager sa, sb, none;
    CollectingSink ca, cb, cd;
    DiagnosticEngine da(ca, sa), db(cb, sb), dd(cd, none);
    diff::Input ia, ib;
    auto open = [&](const Source& s, SourceManager& sources, DiagnosticEngine& diags, diff::Input& in) {
        if (s.path.empty()) {
            in.file = sources.addMemory(s.name, s.bytes);
        } else {
            auto f = sources.open(s.path);
            REQUIRE(f);
            in.file = *f;
            in.parse.search.inputFile = fs::absolute(s.path);
        }
        in.sources = &sources;
        in.diags = &diags;
        in.parse.followArchives = follow;
    };
    open(a, sa, da, ia);
    open(b, sb, db, ib);
    Collecting sink;
    Result r;
    r.summary = diff::compare(ia, ib, options, sink, dd);
    r.changes = std::move(sink.changes);
    r.errors = da.errorCount() + db.errorCount();
    return r;
}

Source file(const std::string& name) { return {diffCorpus(name), {}, {}}; }
Source memory(std::string name, std::string bytes) { return {{}, std::move(name), std::move(bytes)}; }

/// The file written again through an encoder (binary or ASCII), optionally gzipped.
std::string reencode(const fs::path& path, bool binary, bool gzip) {
    SourceManager sources;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sources);
    auto f = sources.open(path);
    REQUIRE(f);
    std::string out;
    StringSink str(out);
    GzipSink gz(str);
    ByteSink& base = gzip ? static_cast<ByteSink&>(gz) : str;
    std::unique_ptr<Encoder> enc;
    if (binary) enc = std::make_unique<BinaryEncoder>(base);
    else enc = std::make_unique<AsciiEncoder>(base);
    Writer writer(*enc);
    REQUIRE(parse(sources, *f, writer, diags));
    REQUIRE(enc->finish());
    if (gzip) REQUIRE(gz.close());
    return out;
}

/// The file as ribfmt writes it.
std::string formatted(const fs::path& path) {
    SourceManager sources;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sources);
    auto f = sources.open(path);
    REQUIRE(f);
    const Document doc = parseDocument(sources, *f, diags);
    REQUIRE(diags.errorCount() == 0);
    return formatDocument(doc);
}

}  // namespace

TEST_CASE("the same scene in ASCII, binary, gzip, reformatted and respelled has no difference", "[diff]") {
    const fs::path scene = diffCorpus("scene.rib");
    std::vector<Source> twins = {
        memory("binary", reencode(scene, true, false)),
        memory("gzip", reencode(scene, false, true)),
        memory("binary-gzip", reencode(scene, true, true)),
        memory("formatted", formatted(scene)),
        file("scene_respelled.rib"),   // inline vs Declare, parameter order, spellings, # comments
    };
    for (const Source& twin : twins) {
        INFO(twin.name << twin.path);
        // Structure comments survive every one of these (ribconv keeps them in binary).
        const Result r = run(file("scene.rib"), twin);
        CHECK(r.errors == 0);
        CHECK(r.lines() == std::vector<std::string>{});
        CHECK(r.summary.same());
        CHECK(r.summary.requestsA == r.summary.requestsB);
        CHECK(r.summary.requestsA > 20);
        CHECK(r.summary.alignedWindows == 0);   // identical streams: lockstep only
    }
}

TEST_CASE("one float changed by 1 ULP is found at its line in both files", "[diff]") {
    const Result r = run(file("scene.rib"), file("one_ulp.rib"));
    REQUIRE(r.changes.size() == 1);
    const diff::Change& c = r.changes[0];
    CHECK(c.kind == diff::ChangeKind::ArgumentChanged);
    CHECK(c.a.line == 24);
    CHECK(c.a.column == 9);
    CHECK(c.b.line == 24);
    CHECK(c.path == "Frame 1 / World / Attribute \"lamp\"");
    CHECK(c.request == "Translate");
    CHECK(c.ulps == std::uint64_t{1});
    CHECK(diff::formatChange(c).ends_with("scene.rib:24:9 " + diffCorpus("one_ulp.rib").string() +
                                          ":24:9: Frame 1 / World / Attribute \"lamp\" / Translate: argument 2: "
                                          "0.6 -> 0.6000001 (1 ULP)"));
}

TEST_CASE("the ULP change is found in the binary twin too, at its byte offset", "[diff]") {
    const Result r = run(memory("binary", reencode(diffCorpus("scene.rib"), true, false)), file("one_ulp.rib"));
    REQUIRE(r.changes.size() == 1);
    CHECK(r.changes[0].a.line == 0);   // binary: an offset
    CHECK(r.changes[0].a.offset > 0);
    CHECK(r.changes[0].b.line == 24);
    CHECK(diff::toString(r.changes[0].a).starts_with("binary:@"));
}

TEST_CASE("tolerances in ULPs, absolute and relative accept the 1 ULP change and tighter ones do not", "[diff]") {
    diff::Options o;
    o.tolerance.ulps = 1;
    CHECK(run(file("scene.rib"), file("one_ulp.rib"), o).summary.same());
    o = {};
    o.tolerance.abs = 1e-7;
    CHECK(run(file("scene.rib"), file("one_ulp.rib"), o).summary.same());
    o = {};
    o.tolerance.rel = 1e-7;
    CHECK(run(file("scene.rib"), file("one_ulp.rib"), o).summary.same());
    o = {};
    o.tolerance.rel = 1e-8;
    o.tolerance.abs = 1e-9;
    const Result r = run(file("scene.rib"), file("one_ulp.rib"), o);
    REQUIRE(r.changes.size() == 1);
    CHECK(r.changes[0].ulps == std::uint64_t{1});
}

TEST_CASE("Tolerance and ulpDistance on the float line", "[diff]") {
    CHECK(diff::ulpDistance(1.0f, 1.0f) == 0);
    CHECK(diff::ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)) == 1);
    CHECK(diff::ulpDistance(0.0f, -0.0f) == 1);
    CHECK(diff::ulpDistance(-std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::denorm_min()) == 3);
    CHECK(diff::ulpDistance(-1.0f, 1.0f) == 2 * std::uint64_t{std::bit_cast<std::uint32_t>(1.0f)} + 1);
    diff::Tolerance exact;
    CHECK_FALSE(exact.equal(0.0f, -0.0f));   // a renderer may see the sign (1/x)
    diff::Tolerance t;
    t.ulps = 2;
    CHECK(t.equal(1.0f, std::nextafter(std::nextafter(1.0f, 2.0f), 2.0f)));
    CHECK_FALSE(t.equal(1.0f, 1.0001f));
    CHECK_FALSE(t.equal(std::nanf(""), std::nanf("1")));
}

TEST_CASE("a moved attribute block is one change with both positions", "[diff]") {
    const Result r = run(file("scene.rib"), file("moved_block.rib"));
    REQUIRE(r.changes.size() == 1);
    const diff::Change& c = r.changes[0];
    CHECK(c.kind == diff::ChangeKind::BlockMoved);
    CHECK(c.what == "Attribute \"lamp\"");
    CHECK(c.path == "Frame 1 / World");
    CHECK(c.a.line == 22);
    CHECK(c.b.line == 14);
    CHECK(c.requests == 5);
}

TEST_CASE("a deleted mesh is one removed request in its block", "[diff]") {
    const Result r = run(file("scene.rib"), file("deleted_mesh.rib"));
    REQUIRE(r.changes.size() == 1);
    CHECK(r.changes[0].kind == diff::ChangeKind::RequestRemoved);
    CHECK(r.changes[0].request == "PointsPolygons");
    CHECK(r.changes[0].path == "Frame 1 / World / Attribute \"chair\"");
    CHECK(r.changes[0].a.line == 18);
    // And the other way round it was added.
    const Result back = run(file("deleted_mesh.rib"), file("scene.rib"));
    REQUIRE(back.changes.size() == 1);
    CHECK(back.changes[0].kind == diff::ChangeKind::RequestAdded);
    CHECK(back.changes[0].b.line == 18);
}

TEST_CASE("a changed declaration type is a difference, reported with both types", "[diff]") {
    const Result r = run(file("scene.rib"), file("declaration_type.rib"));
    REQUIRE(r.changes.size() == 1);
    CHECK(r.changes[0].kind == diff::ChangeKind::DeclarationChanged);
    CHECK(r.changes[0].what == "parameter \"s\"");
    CHECK(r.changes[0].oldValue == "varying float");
    CHECK(r.changes[0].newValue == "vertex float");
}

TEST_CASE("an inlined and a referenced archive are the same with archives followed", "[diff]") {
    CHECK(run(file("scene.rib"), file("archive_reference.rib"), {}, true).lines() == std::vector<std::string>{});
    const Result notFollowed = run(file("scene.rib"), file("archive_reference.rib"));
    CHECK_FALSE(notFollowed.summary.same());
    bool readArchiveAdded = false;
    for (const auto& c : notFollowed.changes)
        readArchiveAdded |= c.kind == diff::ChangeKind::RequestAdded && c.request == "ReadArchive";
    CHECK(readArchiveAdded);
}

TEST_CASE("parameter order swapped is the same and a parameter removed or changed is not", "[diff]") {
    const Result same = run(memory("a", "Sphere 1 -1 1 360 \"Kd\" [0.5] \"uniform float Ks\" 0.25\n"),
                            memory("b", "Declare \"Ks\" \"uniform float\"\nSphere 1 -1 1 360 \"Ks\" [0.25] \"Kd\" 0.5\n"));
    CHECK(same.lines() == std::vector<std::string>{});
    const Result r = run(memory("a", "Sphere 1 -1 1 360 \"Kd\" [0.5] \"Ks\" 0.25\n"),
                         memory("b", "Sphere 1 -1 1 360 \"Kd\" [0.75] \"Cs\" [1 0 0]\n"));
    CHECK(r.lines() == std::vector<std::string>{
                           "a:1:1 b:1:1: Sphere: parameter \"Cs\" added: [1 0 0]",
                           "a:1:1 b:1:1: Sphere: parameter \"Kd\": 0.5 -> 0.75 (4194304 ULPs)",
                           "a:1:1 b:1:1: Sphere: parameter \"Ks\" removed: 0.25",
                       });
}

TEST_CASE("ignore rules and ignoreComments leave requests and structure comments out", "[diff]") {
    const Result all = run(file("scene.rib"), file("display_changed.rib"));
    CHECK(all.summary.byKind[static_cast<int>(diff::ChangeKind::CommentRemoved)] == 1);
    CHECK(all.summary.byKind[static_cast<int>(diff::ChangeKind::CommentAdded)] == 1);
    CHECK(all.summary.changes == 6);
    diff::Options o;
    o.ignoreComments = true;
    o.ignore.push_back(*diff::parseIgnoreRule("Display"));
    CHECK(run(file("scene.rib"), file("display_changed.rib"), o).summary.changes == 1);   // Option "statistics"
    o.ignore.push_back(*diff::parseIgnoreRule("Option \"statistics\""));
    CHECK(run(file("scene.rib"), file("display_changed.rib"), o).summary.same());
    // Option:other leaves Option "statistics" in.
    o.ignore.back() = *diff::parseIgnoreRule("Option:other");
    CHECK(run(file("scene.rib"), file("display_changed.rib"), o).summary.changes == 1);
    std::string why;
    CHECK_FALSE(diff::parseIgnoreRule("Displya", &why));
    CHECK(why == "unknown request 'Displya'");
}

TEST_CASE("a block's identifier names it in paths (A's name) and a renamed one is one changed value", "[diff]") {
    const std::string a = "WorldBegin\nAttributeBegin\nAttribute \"identifier\" \"name\" \"chair\"\nSphere 1 -1 1 360\n"
                          "AttributeEnd\nWorldEnd\n";
    std::string b = a;
    b.replace(b.find("chair"), 5, "table");
    b.replace(b.find("Sphere 1"), 8, "Sphere 2");
    const Result r = run(memory("a", a), memory("b", b));
    CHECK(r.lines() == std::vector<std::string>{
                           "a:3:1 b:3:1: World / Attribute \"chair\" / Attribute: parameter \"name\": \"chair\" -> \"table\"",
                           "a:4:1 b:4:1: World / Attribute \"chair\" / Sphere: argument 1: [1 -1 1 360] -> [2 -1 1 360] (8388608 ULPs)",
                       });
}

TEST_CASE("blocks with identifiers pair by name across a window: moved and changed", "[diff]") {
    const std::string chair = "AttributeBegin\nAttribute \"identifier\" \"name\" \"chair\"\nSphere 1 -1 1 360\nAttributeEnd\n";
    const std::string lamp = "AttributeBegin\nAttribute \"identifier\" \"name\" \"lamp\"\nDisk 0 1 360\nAttributeEnd\n";
    std::string movedChair = chair;
    movedChair.replace(movedChair.find("Sphere 1"), 8, "Sphere 3");
    const Result r = run(memory("a", "WorldBegin\n" + chair + lamp + "WorldEnd\n"),
                         memory("b", "WorldBegin\n" + lamp + movedChair + "WorldEnd\n"));
    CHECK(r.lines() == std::vector<std::string>{
                           "a:2:1 b:6:1: World: block moved: Attribute \"chair\" (4 requests)",
                           "a:4:1 b:8:1: World / Attribute \"chair\" / Sphere: argument 1: [1 -1 1 360] -> [3 -1 1 360] (12582912 ULPs)",
                       });
}

TEST_CASE("long arrays report the first differing element, how many differ and the largest ULPs", "[diff]") {
    std::string a = "Points \"P\" [", b = a;
    for (int i = 0; i < 30; ++i) {
        a += "1 ";
        b += i == 7 ? "1.0000002 " : i == 20 ? "1.0000001 " : "1 ";
    }
    a += "]\n";
    b += "]\n";
    const Result r = run(memory("a", a), memory("b", b));
    REQUIRE(r.changes.size() == 1);
    CHECK(r.changes[0].firstIndex == 7);
    CHECK(r.changes[0].differing == 2);
    CHECK(r.changes[0].elements == 30);
    CHECK(r.lines()[0] == "a:1:1 b:1:1: Points: parameter \"P\" [7]: 1 -> 1.0000002 (2 of 30 values differ, at most 2 ULPs)");
}

TEST_CASE("unrelated inputs beyond maxEdits are reported as replaced, in bounded work", "[diff]") {
    std::string a, b;
    for (int i = 0; i < 3000; ++i) {
        a += "Sphere " + std::to_string(i) + " -1 1 360\n";
        b += "Cone " + std::to_string(i) + " 1 360\n";
    }
    diff::Options o;
    o.maxEdits = 100;
    o.windowRequests = 1000;
    const Result r = run(memory("a", a), memory("b", b), o);
    CHECK(r.summary.limitedWindows == 3);
    CHECK(r.summary.changes == 6000);
    CHECK(r.summary.byKind[static_cast<int>(diff::ChangeKind::RequestRemoved)] == 3000);
}

TEST_CASE("a block of more requests than maxEdits inserted is found through unique anchors", "[diff]") {
    std::string a, b, inserted = "AttributeBegin\n";
    for (int i = 0; i < 3000; ++i) inserted += "Sphere " + std::to_string(i + 1) + " -1 1 360\n";
    inserted += "AttributeEnd\n";
    for (int i = 0; i < 200; ++i) {
        const std::string line = "Translate " + std::to_string(i) + " 0 0\n";
        a += line;
        b += line;
        if (i == 100) b += inserted;
    }
    const Result r = run(memory("a", a), memory("b", b));
    CHECK(r.summary.limitedWindows == 0);
    CHECK(r.lines() == std::vector<std::string>{"a:102:1 b:102:1: (top level): block added: Attribute (3002 requests)"});
}

TEST_CASE("a change far into a stream realigns and the rest is the same", "[diff]") {
    std::string a, b;
    for (int i = 0; i < 5000; ++i) {
        const std::string line = "AttributeBegin\nTranslate " + std::to_string(i) + " 0 0\nSphere 1 -1 1 360\nAttributeEnd\n";
        a += line;
        if (i != 2500) b += line;   // one block deleted
        if (i == 4000) b += "Disk 0 1 360\n";   // one request added later
    }
    diff::Options o;
    o.windowRequests = 64;   // many windows
    const Result r = run(memory("a", a), memory("b", b), o);
    REQUIRE(r.changes.size() == 2);
    CHECK(r.changes[0].kind == diff::ChangeKind::BlockRemoved);
    CHECK(r.changes[0].a.line == 2500 * 4 + 1);
    CHECK(r.changes[1].kind == diff::ChangeKind::RequestAdded);
    CHECK(r.changes[1].request == "Disk");
}

TEST_CASE("compareImages gives the largest and RMS differences and a difference image", "[diff]") {
    const std::vector<float> a = {0, 0, 0, 1, 1, 1, 1, 1}, b = {0, 0, 0, 1, 1, 0.5f, 1, 1};
    const diff::ImageDifference d = diff::compareImages(a, b, 4);
    CHECK(d.maxDifference == 0.5);
    CHECK(d.rmsDifference == Approx(std::sqrt(0.25 / 8)));
    CHECK(d.differingPixels == 1);
    CHECK(d.image == std::vector<float>{0, 0, 0, 1, 0, 0.5f, 0, 1});
    CHECK(diff::compareImages(a, std::vector<float>(4), 4).image.empty());
}

TEST_CASE("every shared-corpus RIB file equals its binary encoding", "[diff][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    std::size_t compared = 0;
    for (const fs::path& p : test::sharedRibFiles()) {
        if (p.extension() != ".rib") continue;
        INFO(p.string());
        SourceManager probe;
        CollectingSink sink;
        DiagnosticEngine diags(sink, probe);
        auto f = probe.open(p);
        if (!f) continue;
        std::string out;
        StringSink str(out);
        BinaryEncoder enc(str);
        Writer writer(enc);
        parse(probe, *f, writer, diags);
        REQUIRE(enc.finish());
        if (diags.errorCount() > 0) continue;   // files with reading errors do not round-trip by design
        const Result r = run({p, {}, {}}, memory("binary", out));
        CHECK(r.lines() == std::vector<std::string>{});
        ++compared;
    }
    CHECK(compared > 20);
}
