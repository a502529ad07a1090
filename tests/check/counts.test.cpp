// SPDX-License-Identifier: Apache-2.0
// Value counts of primitives (facts §6) computed from lying sizes: exact, never wrapped.
#include <catch2/catch.hpp>

#include "check_support.hpp"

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
