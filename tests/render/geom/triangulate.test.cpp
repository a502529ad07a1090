// SPDX-License-Identifier: Apache-2.0
// Tests of rib::geom::triangulatePolygon: holes, non-convex loops, winding, degenerate input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "rib/geom/triangulate.hpp"

using rib::Vec3;
using rib::geom::triangulatePolygon;

namespace {

// Signed area of the triangles projected on the xy plane (all test polygons lie in z=c).
double signedAreaXY(const std::vector<Vec3>& p, const std::vector<std::uint32_t>& t) {
    double a = 0;
    for (std::size_t i = 0; i + 2 < t.size(); i += 3) {
        const Vec3 &p0 = p[t[i]], &p1 = p[t[i + 1]], &p2 = p[t[i + 2]];
        a += 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]));
    }
    return a;
}

}  // namespace

TEST_CASE("triangulatePolygon triangulates a square with a square hole", "[geom]") {
    std::vector<Vec3> pts = {{0, 0, 1}, {4, 0, 1}, {4, 4, 1}, {0, 4, 1},
                               {1, 1, 1}, {1, 3, 1}, {3, 3, 1}, {3, 1, 1}};
    std::vector<std::uint32_t> loops = {4, 4}, tris;
    std::string why;
    REQUIRE(triangulatePolygon(pts, loops, tris, &why));
    CHECK(why.empty());
    CHECK(tris.size() == 8 * 3);  // 8 vertices, 2 loops: 8 triangles for an annulus
    CHECK(signedAreaXY(pts, tris) == Approx(16.0 - 4.0).epsilon(1e-12));
    // Every triangle is wound like the (counter-clockwise) outer loop.
    for (std::size_t i = 0; i < tris.size(); i += 3) {
        std::vector<std::uint32_t> one(tris.begin() + i, tris.begin() + i + 3);
        CHECK(signedAreaXY(pts, one) > 0);
    }
}

TEST_CASE("triangulatePolygon keeps the winding of a clockwise outer loop", "[geom]") {
    std::vector<Vec3> pts = {{0, 0, 0}, {0, 2, 0}, {2, 2, 0}, {2, 0, 0}};
    std::vector<std::uint32_t> loops = {4}, tris;
    REQUIRE(triangulatePolygon(pts, loops, tris));
    CHECK(tris.size() == 6);
    CHECK(signedAreaXY(pts, tris) == Approx(-4.0).epsilon(1e-12));
}

TEST_CASE("triangulatePolygon handles a non-convex L shape in a tilted plane", "[geom]") {
    // L shape in the plane x = y (area 3 in its own plane).
    const double s = std::sqrt(0.5);
    std::vector<std::array<double, 2>> l2 = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    std::vector<Vec3> pts;
    for (auto [a, b] : l2) pts.push_back({a * s, a * s, b});
    std::vector<std::uint32_t> loops = {6}, tris;
    REQUIRE(triangulatePolygon(pts, loops, tris));
    CHECK(tris.size() == 4 * 3);
    double area = 0;
    for (std::size_t i = 0; i < tris.size(); i += 3) {
        const Vec3 &p0 = pts[tris[i]], &p1 = pts[tris[i + 1]], &p2 = pts[tris[i + 2]];
        double e1[3], e2[3];
        for (int k = 0; k < 3; ++k) e1[k] = p1[k] - p0[k], e2[k] = p2[k] - p0[k];
        const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                             e1[0] * e2[1] - e1[1] * e2[0]};
        area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
    CHECK(area == Approx(3.0).epsilon(1e-12));
}

TEST_CASE("triangulatePolygon is scale-free from 1e-30 to 1e30", "[geom]") {
    for (double scale : {1e-30, 1e-10, 1.0, 1e10, 1e30}) {
        std::vector<Vec3> pts = {{0, 0, 0}, {3 * scale, 0, 0}, {3 * scale, 3 * scale, 0},
                                   {2 * scale, 3 * scale, 0}, {2 * scale, scale, 0}, {scale, scale, 0},
                                   {scale, 3 * scale, 0}, {0, 3 * scale, 0}};
        std::vector<std::uint32_t> loops = {8}, tris;
        REQUIRE(triangulatePolygon(pts, loops, tris));
        CHECK(tris.size() == 6 * 3);
        CHECK(signedAreaXY(pts, tris) == Approx(7.0 * scale * scale).epsilon(1e-9));
    }
}

TEST_CASE("triangulatePolygon rejects degenerate input with a reason", "[geom]") {
    std::vector<std::uint32_t> tris;
    std::string why;
    SECTION("collinear") {
        std::vector<Vec3> pts = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
        std::vector<std::uint32_t> loops = {3};
        CHECK_FALSE(triangulatePolygon(pts, loops, tris, &why));
        CHECK(why == "zero area (collinear or coincident points)");
    }
    SECTION("coincident") {
        std::vector<Vec3> pts = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
        std::vector<std::uint32_t> loops = {4};
        CHECK_FALSE(triangulatePolygon(pts, loops, tris, &why));
        CHECK(why == "zero area (collinear or coincident points)");
    }
    SECTION("non-finite") {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {nan, 1, 0}};
        std::vector<std::uint32_t> loops = {3};
        CHECK_FALSE(triangulatePolygon(pts, loops, tris, &why));
        CHECK(why == "non-finite coordinate");
    }
    SECTION("too few points") {
        std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}};
        std::vector<std::uint32_t> loops = {2};
        CHECK_FALSE(triangulatePolygon(pts, loops, tris, &why));
    }
    SECTION("loop sizes exceed the points") {
        std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        std::vector<std::uint32_t> loops = {3, 3};
        CHECK_FALSE(triangulatePolygon(pts, loops, tris, &why));
    }
    CHECK(tris.empty());
}

TEST_CASE("triangulatePolygon merges duplicate points and snaps self-intersections", "[geom]") {
    SECTION("repeated vertex") {
        std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
        std::vector<std::uint32_t> loops = {5}, tris;
        REQUIRE(triangulatePolygon(pts, loops, tris));
        CHECK(signedAreaXY(pts, tris) == Approx(1.0).epsilon(1e-12));
    }
    SECTION("self-intersecting outer loop") {
        // The edge (1,4)-(3,-1) crosses the edge (0,0)-(4,0): CGAL splits the constraints,
        // and the crossing point is snapped to its nearest input vertex instead of throwing.
        std::vector<Vec3> pts = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {1, 4, 0}, {3, -1, 0}};
        std::vector<std::uint32_t> loops = {5}, tris;
        std::string why;
        REQUIRE(triangulatePolygon(pts, loops, tris, &why));
        CHECK(why == "self-intersecting loops: intersection points snapped to the nearest vertex");
        REQUIRE_FALSE(tris.empty());
        for (std::uint32_t i : tris) CHECK(i < pts.size());
    }
}
