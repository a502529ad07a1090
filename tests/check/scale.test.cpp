// SPDX-License-Identifier: Apache-2.0
// Findings that must stay the same when a request is very large (the checks are linear).
#include <catch2/catch.hpp>

#include <string>

#include "check_support.hpp"

using namespace rib;
using namespace rib::test;

TEST_CASE("duplicate parameters are found among many parameters", "[check][scale]") {
    for (const std::size_t n : {std::size_t{3}, std::size_t{40}, std::size_t{20000}}) {
        std::string rib = "WorldBegin\nSurface \"plastic\"";
        for (std::size_t i = 0; i < n; ++i) rib += " \"float k" + std::to_string(i) + "\" 1";
        rib += " \"float k1\" 2 \"float k0\" 3\nSurface \"matte\" \"float k1\" 1 \"float k2\" 1\nWorldEnd\n";
        const auto f = check(rib);
        INFO(n << "\n" << show(f));
        REQUIRE(f.size() == 2);
        CHECK(f[0].id == "duplicate-parameter");
        CHECK(f[0].message == "parameter 'k1' given twice; the last value wins");
        REQUIRE(f[0].notes.size() == 1);
        CHECK(f[0].notes[0].range.column == 32);   // the first "float k1"
        CHECK(f[1].message == "parameter 'k0' given twice; the last value wins");
    }
}

TEST_CASE("many unused declarations are reported as a few findings", "[check][scale]") {
    std::string rib = "WorldBegin\n";
    for (int i = 0; i < 30; ++i) rib += "Declare \"d" + std::to_string(i) + "\" \"float\"\n";
    rib += "Sphere 1 -1 1 360 \"d3\" 1\nWorldEnd\n";
    const auto f = check(rib);
    INFO(show(f));
    REQUIRE(f.size() == 9);   // d0 .. d8 but d3, then one for d9 .. d29
    for (const Finding& x : f) CHECK(x.id == "unused-declaration");
    CHECK(f[0].message == "'d0' is declared but never used");
    CHECK(f[7].message == "'d8' is declared but never used");
    CHECK(f[8].message == "'d9' and 20 more declarations after it are never used");
    CHECK(f[8].line == 11);
    REQUIRE(f[8].notes.size() == 1);
    CHECK(f[8].notes[0].range.line == 31);
    // Nine unused declarations are still nine findings.
    std::string nine = "WorldBegin\n";
    for (int i = 0; i < 9; ++i) nine += "Declare \"e" + std::to_string(i) + "\" \"float\"\n";
    CHECK(check(nine + "WorldEnd\n").size() == 9);
}
