// SPDX-License-Identifier: Apache-2.0
// ribcheck and ribrender agree (issue 14): on generated valid and invalid inputs for every
// primitive kind the renderer draws and every storage class (counts off by one, wrong class,
// wrong type, undeclared and malformed parameters, broken topology, singular transforms,
// non-finite values), the errors ribcheck reports on a request are exactly the rule ids the
// renderer names when it skips that request or ignores one of its parameters, request for
// request. Each invalid case also names a rule ribcheck must report, so a case that tests
// nothing (both tools silent) fails too.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rib/check/validator.hpp"
#include "rib/diagnostics.hpp"
#include "rib/parser.hpp"
#include "rib/render/scene.hpp"

namespace {

using Rules = std::set<std::string>;
using RulesByLine = std::map<std::uint32_t, Rules>;

/// The errors ribcheck reports, by line.
RulesByLine checkErrors(const std::string& rib, RulesByLine* all = nullptr) {
    rib::SourceManager sources;
    const rib::FileId file = sources.addMemory("agreement.rib", rib);
    rib::CollectingSink sink;
    rib::checkInput(sources, file, sink, rib::CheckOptions{});
    RulesByLine out;
    for (const rib::Diagnostic& d : sink.diagnostics) {
        const std::string id(rib::diagInfo(d.code).id);
        if (all) (*all)[d.range.line].insert(id);
        if (d.severity == rib::Severity::Error) out[d.range.line].insert(id);
    }
    return out;
}

/// The rule named by a renderer note ("[rule-id] why"), or empty.
std::string ruleOf(const rib::DiagnosticNote& n) {
    if (n.message.empty() || n.message[0] != '[') return {};
    const auto close = n.message.find(']');
    return close == std::string::npos ? std::string() : n.message.substr(1, close - 1);
}

/// The rule ids the renderer names when it skips a request or ignores a parameter, by line;
/// an error it reports without naming a rule counts as its own id (so it cannot agree).
RulesByLine renderSkips(const std::string& rib, RulesByLine* named = nullptr) {
    rib::SourceManager sources;
    const rib::FileId file = sources.addMemory("agreement.rib", rib);
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sources);
    rib::render::SceneBuilder builder(diags);
    rib::parse(sources, file, builder, diags);
    builder.finish();
    RulesByLine out;
    for (const rib::Diagnostic& d : sink.diagnostics) {
        Rules rules;
        for (const rib::DiagnosticNote& n : d.notes)
            if (std::string r = ruleOf(n); !r.empty()) rules.insert(r);
        if (named) (*named)[d.range.line].insert(rules.begin(), rules.end());
        const bool skip = d.code == rib::DiagCode::RenderBadCounts || d.code == rib::DiagCode::RenderIgnoredParameter ||
                          d.code == rib::DiagCode::RenderNonFiniteInput;
        if (skip) out[d.range.line].insert(rules.begin(), rules.end());
        if (d.severity == rib::Severity::Error && rules.empty()) out[d.range.line].insert(std::string(rib::diagInfo(d.code).id));
    }
    return out;
}

std::string show(const RulesByLine& m) {
    std::ostringstream os;
    for (const auto& [line, rules] : m) {
        os << "line " << line << ':';
        for (const auto& r : rules) os << ' ' << r;
        os << '\n';
    }
    return os.str();
}

std::string values(std::uint64_t n, const char* v = "0.5") {
    std::string s = "[";
    for (std::uint64_t i = 0; i < n; ++i) s += (i ? " " : "") + std::string(v);
    return s + "]";
}

/// One primitive kind: its request without parameters, its position parameter and the
/// element count of every class (facts §6.2), written out here from the spec.
struct Kind {
    const char* name;
    std::string request;    ///< without the parameter list
    std::string position;   ///< "P" [...] (empty for quadrics)
    std::array<std::uint64_t, 6> elements;   ///< constant, uniform, varying, vertex, facevarying, facevertex
    /// Broken variants of the request (whole request text with its position) and the rule
    /// ribcheck must report for each.
    std::vector<std::pair<std::string, std::string>> broken;
};

constexpr std::array<const char*, 6> kClasses = {"constant", "uniform", "varying", "vertex", "facevarying", "facevertex"};

std::string P(int points) {
    // Points on a unit square (and beyond it), so polygons have area.
    static const float xy[16][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {2, 1}, {3, 0}, {3, 1},
                                   {0, 2}, {1, 2}, {2, 2}, {3, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}};
    std::ostringstream os;
    os << "\"P\" [";
    for (int i = 0; i < points; ++i) os << (i ? " " : "") << xy[i % 16][0] << ' ' << xy[i % 16][1] << " 5";
    os << ']';
    return os.str();
}

std::vector<Kind> kinds() {
    const std::string knots = "[0 0 1 1]";
    return {
        {"Polygon", "Polygon", P(4), {1, 1, 4, 4, 4, 4}, {{"Polygon \"Cs\" [1 1 1]", "missing-position"}}},
        {"GeneralPolygon", "GeneralPolygon [4]", P(4), {1, 1, 4, 4, 4, 4},
         {{"GeneralPolygon [5] " + P(4), "vertex-count-mismatch"}, {"GeneralPolygon [-1 5] " + P(4), "vertex-count-mismatch"}}},
        {"PointsPolygons", "PointsPolygons [3 3] [0 1 2 0 2 3]", P(4), {1, 2, 4, 4, 6, 6},
         {{"PointsPolygons [3 4] [0 1 2 0 2 3] " + P(4), "vertex-count-mismatch"},
          {"PointsPolygons [3 3] [0 1 2 0 2 4] " + P(4), "index-out-of-range"},
          {"PointsPolygons [3 3] [0 1 2 0 2 -1] " + P(4), "index-out-of-range"},
          {"PointsPolygons [3 -3 6] [0 1 2 0 2 3] " + P(4), "vertex-count-mismatch"}}},
        {"PointsGeneralPolygons", "PointsGeneralPolygons [1 1] [3 3] [0 1 2 0 2 3]", P(4), {1, 2, 4, 4, 6, 6},
         {{"PointsGeneralPolygons [1 2] [3 3] [0 1 2 0 2 3] " + P(4), "vertex-count-mismatch"},
          {"PointsGeneralPolygons [1 1] [3 3] [0 1 2 0 2 9] " + P(4), "index-out-of-range"}}},
        {"Patch bilinear", "Patch \"bilinear\"", P(4), {1, 1, 4, 4, 4, 4},
         {{"Patch \"bilinear\" " + P(3), "value-count-short"}, {"Patch \"trilinear\" " + P(4), "invalid-enum"}}},
        {"Patch bicubic", "Patch \"bicubic\"", P(16), {1, 1, 4, 16, 4, 4}, {{"Patch \"bicubic\" " + P(15), "value-count-short"}}},
        {"PatchMesh", "PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\"", P(6), {1, 2, 6, 6, 6, 6},
         {{"PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" " + P(5), "value-count-short"},
          {"PatchMesh \"bilinear\" 0 \"nonperiodic\" 2 \"nonperiodic\" " + P(6), "out-of-range"},
          {"PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" " + P(16), "basis-step-mismatch"},
          {"PatchMesh \"bilinear\" 3 \"sometimes\" 2 \"nonperiodic\" " + P(6), "invalid-enum"}}},
        {"NuPatch", "NuPatch 2 2 " + knots + " 0 1 2 2 " + knots + " 0 1", P(4), {1, 1, 4, 4, 4, 4},
         {{"NuPatch 2 2 [0 0 1] 0 1 2 2 " + knots + " 0 1 " + P(4), "knot-vector"},
          {"NuPatch 2 2 [0 1 0 1] 0 1 2 2 " + knots + " 0 1 " + P(4), "knot-vector"},
          {"NuPatch 2 3 [0 0 0 1 1] 0 1 2 2 " + knots + " 0 1 " + P(4), "out-of-range"},
          {"NuPatch 2 2 " + knots + " 1 1 2 2 " + knots + " 0 1 " + P(4), "out-of-range"},
          {"NuPatch 2 2 " + knots + " 0 1 2 2 " + knots + " 0 1 " + P(3), "value-count-short"}}},
        {"SubdivisionMesh", "SubdivisionMesh \"catmull-clark\" [4 4] [0 1 2 3 1 4 5 2] [] [] [] []", P(6),
         {1, 2, 6, 6, 8, 8},
         {{"SubdivisionMesh \"catmull-clark\" [4 5] [0 1 2 3 1 4 5 2] [] [] [] [] " + P(6), "vertex-count-mismatch"},
          {"SubdivisionMesh \"catmull-clark\" [4 4] [0 1 2 3 1 4 6 2] [] [] [] [] " + P(6), "index-out-of-range"},
          {"SubdivisionMesh \"catmull-clark\" [4 4] [0 1 2 3 1 4 5 2] [\"crease\"] [2 1] [1 2] [] " + P(6), "subdiv-tags"},
          {"SubdivisionMesh \"catmull-clark\" [4 4] [0 1 2 3 1 4 5 2] [\"crease\"] [2] [1 2] [2] " + P(6), "subdiv-tags"}}},
        {"Points", "Points", P(3), {1, 1, 3, 3, 3, 3}, {{"Points \"constantwidth\" [1]", "missing-position"}}},
        {"Curves linear", "Curves \"linear\" [3] \"nonperiodic\"", P(3), {1, 1, 3, 3, 3, 3},
         {{"Curves \"linear\" [3] \"nonperiodic\" " + P(2), "value-count-short"},
          {"Curves \"linear\" [1] \"nonperiodic\" " + P(1), "out-of-range"},
          {"Curves \"quadratic\" [3] \"nonperiodic\" " + P(3), "invalid-enum"}}},
        {"Curves cubic", "Curves \"cubic\" [4 7] \"nonperiodic\"", P(11), {1, 2, 5, 11, 5, 5},
         {{"Curves \"cubic\" [5] \"nonperiodic\" " + P(5), "basis-step-mismatch"}}},
        {"Sphere", "Sphere 1 -1 1 360", "", {1, 1, 4, 4, 4, 4}, {{"Sphere 0 -1 1 360", "out-of-range"}}},
        {"Cone", "Cone 1 1 360", "", {1, 1, 4, 4, 4, 4}, {{"Cone 1 0 360", "out-of-range"}}},
        {"Cylinder", "Cylinder 1 -1 1 360", "", {1, 1, 4, 4, 4, 4}, {{"Cylinder 1 1 1 360", "out-of-range"}}},
        {"Hyperboloid", "Hyperboloid 1 0 0 0 1 1 360", "", {1, 1, 4, 4, 4, 4}, {}},
        {"Paraboloid", "Paraboloid 1 0 1 360", "", {1, 1, 4, 4, 4, 4}, {{"Paraboloid 0 0 1 360", "out-of-range"}}},
        {"Disk", "Disk 0 1 360", "", {1, 1, 4, 4, 4, 4}, {}},
        {"Torus", "Torus 1 0.25 0 360 360", "", {1, 1, 4, 4, 4, 4}, {{"Torus 1 0.25 90 90 360", "out-of-range"}}},
    };
}

struct Case {
    std::string what;
    std::string rib;
    std::string mustReport;   ///< a rule ribcheck must report (empty for valid cases)
};

/// The request on line 3 of a world, after `before` (one line, or a comment).
std::string world(const std::string& before, const std::string& request) {
    return "WorldBegin\n" + (before.empty() ? std::string("# the primitive\n") : before) + request + "\nWorldEnd\n";
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (const Kind& k : kinds()) {
        const std::string base = k.request + (k.position.empty() ? "" : " " + k.position);
        // One parameter per class with exactly its count: valid.
        std::string all;
        for (std::size_t i = 0; i < kClasses.size(); ++i)
            all += std::string(" \"") + kClasses[i] + " color k" + std::to_string(i) + "\" " + values(3 * k.elements[i]);
        out.push_back({std::string(k.name) + ": one parameter of every class", world("", base + all), ""});
        for (std::size_t i = 0; i < kClasses.size(); ++i) {
            const std::string decl = std::string("\"") + kClasses[i] + " color k\" ";
            const std::uint64_t n = 3 * k.elements[i];
            out.push_back({std::string(k.name) + ": " + kClasses[i] + " one value short",
                           world("", base + " " + decl + values(n - 1)), "value-count-short"});
            out.push_back({std::string(k.name) + ": " + kClasses[i] + " one value long",
                           world("", base + " " + decl + values(n + 1)), ""});
            // The values of another class under this one's name (only counts that differ).
            for (std::size_t j = 0; j < kClasses.size(); ++j)
                if (k.elements[j] < k.elements[i])
                    out.push_back({std::string(k.name) + ": " + kClasses[j] + " values declared " + kClasses[i],
                                   world("", base + " " + decl + values(3 * k.elements[j])), "value-count-short"});
            out.push_back({std::string(k.name) + ": " + kClasses[i] + " strings for a color",
                           world("", base + " " + decl + "[\"a\" \"b\" \"c\"]"), "parameter-type"});
        }
        out.push_back({std::string(k.name) + ": an undeclared parameter", world("", base + " \"kk\" [1 2 3]"),
                       "undeclared-parameter"});
        out.push_back({std::string(k.name) + ": a malformed inline declaration",
                       world("", base + " \"vertex colour kk\" [1 2 3]"), "malformed-declaration"});
        out.push_back({std::string(k.name) + ": Cs (varying) one value short",
                       world("", base + " \"Cs\" " + values(3 * k.elements[2] - 1)), "value-count-short"});
        for (const auto& [request, rule] : k.broken) out.push_back({std::string(k.name) + ": " + request, world("", request), rule});
        // Singular transformations: ribcheck warns at the transformation, the renderer draws
        // the flattened limit (no error, no skip on either side).
        out.push_back({std::string(k.name) + " after Scale 0 1 1", world("Scale 0 1 1\n", base), ""});
        out.push_back({std::string(k.name) + " after a singular ConcatTransform",
                       world("ConcatTransform [1 0 0 0 0 1 0 0 0 0 0 0 0 0 0 1]\n", base), ""});
        // A value too large for a float is an infinity.
        out.push_back({std::string(k.name) + ": an infinite parameter value",
                       world("", base + " \"constant float kinf\" [1e39]"), "non-finite"});
    }
    return out;
}

}  // namespace

TEST_CASE("ribcheck's errors and ribrender's skips name the same rule ids, request for request",
          "[agreement]") {
    const std::vector<Case> all = cases();
    REQUIRE(all.size() > 400);
    std::size_t invalid = 0;
    for (const Case& c : all) {
        INFO(c.what << "\n" << c.rib);
        const RulesByLine check = checkErrors(c.rib);
        const RulesByLine render = renderSkips(c.rib);
        INFO("ribcheck errors:\n" << show(check) << "ribrender skips:\n" << show(render));
        CHECK(check == render);
        if (c.mustReport.empty()) {
            CHECK(check.empty());
        } else {
            ++invalid;
            CHECK(check.count(3) == 1);
            CHECK((check.count(3) && check.at(3).count(c.mustReport)));
        }
    }
    CHECK(invalid > 200);
}

TEST_CASE("a singular transformation is ribcheck's singular-transform in both tools", "[agreement]") {
    for (const Kind& k : kinds()) {
        const std::string base = k.request + (k.position.empty() ? "" : " " + k.position);
        for (const char* transform : {"Scale 0 1 1", "ConcatTransform [1 0 0 0 0 1 0 0 0 0 0 0 0 0 0 1]"}) {
            const std::string rib = world(std::string(transform) + "\n", base);
            INFO(rib);
            RulesByLine checked, named;
            checkErrors(rib, &checked);
            renderSkips(rib, &named);
            CHECK((checked.count(2) && checked.at(2).count("singular-transform")));   // at the transformation
            CHECK((named.count(3) && named.at(3).count("singular-transform")));       // at the primitive
        }
    }
}
