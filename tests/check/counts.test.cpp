// SPDX-License-Identifier: Apache-2.0
// Value counts of primitives (facts §6) computed from lying sizes: exact, never wrapped.
#include <catch2/catch.hpp>

#include "check_support.hpp"
#include "rib/model/counts.hpp"

using namespace rib;
using namespace rib::test;

TEST_CASE("a component count past 32 bits is counted exactly, not wrapped to 0", "[check][counts]") {
    // 16 x 268435456 is 2^32: in 32-bit arithmetic 0, then a divisor (the SIGFPE of issue 12).
    const auto f = check("WorldBegin\nPointsPolygons [3] [0 1 2] \"vertex matrix[268435456] P\" [0 0 0 1 0 0 0 1 0]\nWorldEnd\n");
    INFO(show(f));
    REQUIRE(f.size() == 1);
    CHECK(f[0].id == "value-count-short");
    CHECK(f[0].message == "vertex 'P' on PointsPolygons needs 3 × 4294967296 = 12884901888 values, has 9");
    CHECK(parseTypeSpec("matrix[268435456]")->componentsPerElement() == std::uint64_t{1} << 32);
    CHECK(parseTypeSpec("color[4294967295]")->componentsPerElement(4294967295u) == 0xFFFFFFFEu * std::uint64_t{0xFFFFFFFFu} + 0xFFFFFFFFu);
}

TEST_CASE("the segment rule of patch meshes and curves (facts §6.3)", "[check][counts][model]") {
    CHECK(segmentsAlong(2, false, false, 3) == 1u);
    CHECK(segmentsAlong(2, false, true, 3) == 2u);
    CHECK(segmentsAlong(1, false, false, 3) == std::nullopt);
    CHECK(segmentsAlong(7, true, false, 3) == 2u);      // Bezier: 4, 7, 10, ...
    CHECK(segmentsAlong(8, true, false, 3) == std::nullopt);
    CHECK(segmentsAlong(6, true, true, 3) == 2u);
    CHECK(segmentsAlong(7, true, true, 3) == std::nullopt);
    CHECK(segmentsAlong(-3, true, true, 3) == std::nullopt);   // never a negative count
    CHECK(segmentsAlong(5, true, false, 1) == 2u);      // B-spline: nu - 3
    CHECK(segmentsAlong(5, true, false, 0) == std::nullopt);
    CHECK(segmentsAlong(2147483647, true, true, 1) == 2147483647u);
    CHECK(varyingAlong(7, true, false, 3) == 3u);
    CHECK(varyingAlong(6, true, true, 3) == 2u);
    CHECK(varyingAlong(5, false, false, 3) == 5u);
    CHECK(varyingAlong(5, false, true, 3) == 5u);
}

TEST_CASE("expected values: class counts times components, checked", "[check][counts][model]") {
    Param p;
    p.source = DeclSource::Inline;
    p.spec = *parseTypeSpec("varying color");
    ClassCounts k;
    k.varying = 10;
    auto e = expectedValues(p, k, 4);
    REQUIRE(e);
    CHECK(e->elements == 10);
    CHECK(e->perElement == 4);
    CHECK(e->total == 40u);
    p.spec = *parseTypeSpec("varying matrix[4294967295]");
    k.varying = std::uint64_t{1} << 40;
    e = expectedValues(p, k, 3);
    REQUIRE(e);
    CHECK(e->total == std::nullopt);   // 2^40 x 16 x (2^32 - 1) does not fit 64 bits
    p.spec = *parseTypeSpec("float[]");
    CHECK_FALSE(expectedValues(p, k, 3));
    p.spec = *parseTypeSpec("vertex point");
    p.source = DeclSource::Unknown;   // undeclared: no class, no count, not used
    CHECK(countedClass(p) == std::nullopt);
    CHECK_FALSE(expectedValues(p, k, 3));
    p.source = DeclSource::Predefined;
    CHECK(countedClass(p) == StorageClass::Vertex);
}

TEST_CASE("count products past 64 bits are value-count-short, not wrapped", "[check][counts]") {
    const auto f = check("WorldBegin\nBasis \"b-spline\" 1 \"b-spline\" 1\n"
                         "PatchMesh \"bicubic\" 2147483647 \"periodic\" 2147483647 \"periodic\" \"P\" [0 0 0] "
                         "\"uniform matrix[4294967295] s\" [1]\nWorldEnd\n");
    INFO(show(f));
    REQUIRE(f.size() == 2);
    CHECK(f[0].id == "value-count-short");
    CHECK(f[0].message.find("needs 4611686014132420609 × 3 = 13835058042397261827 values, has 3") != std::string::npos);
    CHECK(f[1].id == "value-count-short");
    CHECK(f[1].message == "uniform 's' on PatchMesh needs 4611686014132420609 × 68719476720 = more than 2^64 values, has 1");
}
