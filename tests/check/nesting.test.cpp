// SPDX-License-Identifier: Apache-2.0
// The nesting budget (parse, DocumentReader), grouped unclosed blocks, and cheap pushes of
// the graphics state.
#include <catch2/catch.hpp>

#include <string>

#include "check_support.hpp"
#include "rib/document.hpp"
#include "rib/model/state.hpp"

using namespace rib;
using namespace rib::test;

namespace {

std::string nested(std::size_t depth, bool close) {
    std::string rib = "WorldBegin\n";
    for (std::size_t i = 0; i < depth; ++i) rib += "AttributeBegin\n";
    rib += "Sphere 1 -1 1 360\n";
    if (close)
        for (std::size_t i = 0; i < depth; ++i) rib += "AttributeEnd\n";
    if (close) rib += "WorldEnd\n";
    return rib;
}

}  // namespace

TEST_CASE("a Begin past the nesting budget stops the parse with one nesting-too-deep", "[check][nesting]") {
    CheckOptions o;
    o.maxBlockDepth = 4;   // WorldBegin and three AttributeBegin fit
    const auto f = check(nested(5, true), o);
    INFO(show(f));
    REQUIRE(!f.empty());
    CHECK(f[0].id == "nesting-too-deep");
    CHECK(f[0].where() == "5:1");   // the fourth AttributeBegin, block level 5
    CHECK(f[0].severity == Severity::Fatal);
    CHECK(f[0].message.find("nesting budget of 4") != std::string::npos);
    CHECK(f[0].message.find("--max-depth") != std::string::npos);
    // The blocks left open by the stop are reported once each, innermost first.
    CHECK(ids(f) == std::vector<std::string>{"nesting-too-deep", "unclosed-block", "unclosed-block",
                                             "unclosed-block", "unclosed-block"});
    CHECK(f[1].where() == "4:1");

    o.maxBlockDepth = 6;
    CHECK(check(nested(5, true), o).empty());
}

TEST_CASE("the default nesting budget is the documented one", "[check][nesting]") {
    CHECK(ParseOptions{}.maxBlockDepth == kDefaultMaxBlockDepth);
    CHECK(CheckOptions{}.maxBlockDepth == kDefaultMaxBlockDepth);
    CHECK(check(nested(kDefaultMaxBlockDepth - 1, true)).empty());
    const auto f = check(nested(kDefaultMaxBlockDepth, true));
    REQUIRE(!f.empty());
    CHECK(f[0].id == "nesting-too-deep");
    CHECK(f[0].line == kDefaultMaxBlockDepth + 1);
}

TEST_CASE("many unclosed blocks are reported as a few findings", "[check][nesting]") {
    const auto f = check(nested(50, false));
    INFO(show(f));
    // Eight innermost one by one, then one finding for the 42 blocks around them.
    REQUIRE(f.size() == 9);
    for (const Finding& x : f) CHECK(x.id == "unclosed-block");
    CHECK(f[0].where() == "51:1");
    CHECK(f[8].where() == "43:1");
    CHECK(f[8].message == "this block and the 42 blocks around it are never closed");
    REQUIRE(f[8].notes.size() == 2);
    CHECK(f[8].notes[1].range.line == 1);   // WorldBegin, the outermost

    // Nine unclosed blocks are still nine findings.
    CHECK(check(nested(8, false)).size() == 9);
}

TEST_CASE("DocumentReader stops at the nesting budget with a diagnostic", "[check][nesting]") {
    SourceManager sources;
    const FileId file = sources.addMemory("deep.rib", nested(10, true));
    CollectingSink sink;
    DiagnosticEngine diags(sink, sources);
    DocumentReader reader(sources, file, diags, {}, 3);
    std::size_t items = 0;
    while (reader.next()) ++items;
    CHECK(items == 3);   // WorldBegin and two AttributeBegin
    CHECK(reader.hasErrors());
    REQUIRE(sink.diagnostics.size() == 1);
    CHECK(sink.diagnostics[0].code == DiagCode::NestingTooDeep);
    CHECK(sink.diagnostics[0].range.line == 4);
    CHECK(sink.diagnostics[0].range.column == 1);
}

TEST_CASE("pushed attribute blocks share the state until one is written", "[check][nesting][model]") {
    GraphicsState s;
    SourceManager sources;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sources);
    struct Apply final : RequestHandler {
        GraphicsState* state = nullptr;
        void request(const Call& c) override { state->apply(c); }
    } apply;
    apply.state = &s;
    auto run = [&](const std::string& rib) {
        const FileId f = sources.addMemory("s.rib", rib);
        parse(sources, f, apply, diags);
    };
    run("WorldBegin Color [0.5 0.5 0.5] Sides 1\n");
    const AttributeState* outer = &s.attributes();
    run("AttributeBegin AttributeBegin\n");
    CHECK(&s.attributes() == outer);   // no copy for a push
    CHECK(s.attributeDepth() == 3);
    run("Sides 2\n");
    CHECK(&s.attributes() != outer);   // the first write copies
    CHECK(s.attributes().sides == 2);
    CHECK(s.attributes().color == std::vector<float>{0.5f, 0.5f, 0.5f});
    run("AttributeEnd\n");
    CHECK(s.attributes().sides == 1);
    run("AttributeEnd\n");
    CHECK(&s.attributes() == outer);
    CHECK(s.attributes().sides == 1);
    run("TransformEnd AttributeEnd\n");   // nothing of the kind open: ignored
    CHECK(s.attributeDepth() == 1);
    CHECK(&s.attributes() == outer);
    run("WorldEnd\n");
    CHECK(s.attributeDepth() == 0);
    CHECK(s.attributes().sides == 2);   // the default again
    CHECK(sink.diagnostics.empty());
}
