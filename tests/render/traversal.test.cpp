// SPDX-License-Identifier: Apache-2.0
// The BVH traversal against brute force: the same nearest hit, bit for bit, for soups of
// triangles and spheres at every scale, with ties going to the first primitive.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "scene_data.hpp"
#include "trace.hpp"
#include "triangle.hpp"

using namespace rib::render::detail;
using rib::Matrix4, rib::Vec3;

namespace {

struct BruteHit {
    bool found = false;
    double t = 0, u = 0, v = 0;
    PrimRef ref;
};

// Every primitive in bvh.prims order, nearest wins, the first of equal distances wins.
BruteHit bruteForce(const SceneData& s, const Vec3& o, const Vec3& d, double tmin, double tmax) {
    TriRay tr;
    tr.setup(d);
    BruteHit best;
    double bt = tmax;
    for (const PrimRef& ref : s.bvh.prims) {
        double t = 0, u = 0, v = 0;
        bool ok = false;
        if (ref.geom == PrimRef::kQuadricGeom) {
            ok = intersectQuadric(s.quadrics[ref.index], o, d, tmin, tmax, t, u, v);
        } else {
            const Mesh& m = s.meshes[ref.geom];
            const std::uint32_t* tri = &m.tri[std::size_t{ref.index} * 3];
            ok = intersectTriangle(tr, o, m.P[tri[0]], m.P[tri[1]], m.P[tri[2]], tmin, tmax, t, u, v);
        }
        if (ok && t < bt) {
            bt = t;
            best = {true, t, u, v, ref};
        }
    }
    return best;
}

void addSphere(SceneData& s, std::vector<PrimRef>& refs, std::vector<Vec3>& lo, std::vector<Vec3>& hi, const Vec3& c,
               double r) {
    Quadric q;
    q.kind = QuadricKind::Sphere;
    q.p = {r, -r, r, 0, 0, 0, 0};
    q.thetaMax = 2 * std::numbers::pi;
    q.toCamera = Matrix4::translate(c.x, c.y, c.z);
    q.toObject = Matrix4::translate(-c.x, -c.y, -c.z);
    Vec3 a, b;
    quadricBound(q, a, b);
    s.quadrics.push_back(q);
    refs.push_back({PrimRef::kQuadricGeom, static_cast<std::uint32_t>(s.quadrics.size() - 1)});
    lo.push_back(a + c);
    hi.push_back(b + c);
}

void finish(SceneData& s, std::vector<PrimRef>& refs, std::vector<Vec3>& lo, std::vector<Vec3>& hi) {
    for (std::uint32_t g = 0; g < s.meshes.size(); ++g) {
        const Mesh& m = s.meshes[g];
        for (std::uint32_t t = 0; t < m.tri.size() / 3; ++t) {
            const Vec3 &a = m.P[m.tri[3 * t]], &b = m.P[m.tri[3 * t + 1]], &c = m.P[m.tri[3 * t + 2]];
            refs.push_back({g, t});
            lo.push_back(vmin(a, vmin(b, c)));
            hi.push_back(vmax(a, vmax(b, c)));
        }
    }
    s.bvh.build(std::move(refs), std::move(lo), std::move(hi), s.meshes);
}

// Overlapping triangles (coordinates that are not floats) and spheres in [-scale, scale]^3.
SceneData soup(double scale, std::uint64_t seed) {
    SceneData s;
    std::vector<PrimRef> refs;
    std::vector<Vec3> lo, hi;
    Pcg32 rng(seed, 3);
    auto coord = [&] { return scale * (2 * rng.uniform() - 1); };
    Mesh m;
    for (std::uint32_t t = 0; t < 3000; ++t) {
        const Vec3 c{coord(), coord(), coord()};
        for (int k = 0; k < 3; ++k) {
            m.P.push_back(c + Vec3{coord(), coord(), coord()} * 0.15);
            m.tri.push_back(3 * t + static_cast<std::uint32_t>(k));
        }
    }
    s.meshes.push_back(std::move(m));
    for (int k = 0; k < 24; ++k) addSphere(s, refs, lo, hi, {coord(), coord(), coord()}, scale * (0.02 + 0.1 * rng.uniform()));
    finish(s, refs, lo, hi);
    return s;
}

void checkSame(const SceneData& s, const Vec3& o, const Vec3& d, double tmin, double tmax) {
    const BruteHit b = bruteForce(s, o, d, tmin, tmax);
    Hit h;
    const bool found = closestHit(s, o, d, tmin, tmax, h);
    REQUIRE(found == b.found);
    if (!found) return;
    CHECK(h.t == b.t);
    CHECK(h.ref.geom == b.ref.geom);
    CHECK(h.ref.index == b.ref.index);
    CHECK(h.u == b.u);
    CHECK(h.v == b.v);
}

}  // namespace

TEST_CASE("closestHit finds brute force's nearest hit at every scale", "[render][bvh]") {
    // 1e-40 and 1e40 lie outside float's normal range: the boxes' float bounds go subnormal
    // or infinite and must still contain every primitive.
    for (double scale : {1e-40, 1e-30, 1.0, 1e30, 1e40}) {
        INFO("scale " << scale);
        const SceneData s = soup(scale, 5);
        REQUIRE(s.bvh.prims.size() == 3024);
        Pcg32 rng(17, 9);
        int hits = 0;
        for (int i = 0; i < 1500; ++i) {
            const Vec3 o{scale * (3 * rng.uniform() - 1.5), scale * (3 * rng.uniform() - 1.5), scale * (3 * rng.uniform() - 1.5)};
            const double z = 2 * rng.uniform() - 1, a = 2 * std::numbers::pi * rng.uniform();
            const double r = std::sqrt(1 - z * z);
            const Vec3 d{r * std::cos(a), r * std::sin(a), z};
            checkSame(s, o, d, 0, std::numeric_limits<double>::infinity());
            // A layer after the first hit, as the compositing loop asks for.
            Hit h;
            if (closestHit(s, o, d, 0, std::numeric_limits<double>::infinity(), h)) {
                ++hits;
                checkSame(s, o, d, h.t, std::numeric_limits<double>::infinity());
            }
        }
        CHECK(hits > 300);
    }
}

TEST_CASE("axis-parallel rays and rays from box faces are not culled", "[render][bvh]") {
    // Zero direction components give infinite inverses; origins on a slab plane give
    // 0 * inf = NaN in the box test, which must not cull.
    const SceneData s = soup(1.0, 11);
    Pcg32 rng(23, 5);
    for (int i = 0; i < 600; ++i) {
        const int axis = i % 3;
        Vec3 o{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
        Vec3 d{0, 0, 0};
        d[axis] = (i / 3) % 2 ? 1.0 : -1.0;
        if (i % 5 == 0) d[(axis + 1) % 3] = -0.0;
        checkSame(s, o, d, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
        // The origin exactly on a vertex's coordinate plane, which a leaf box touches.
        const Mesh& m = s.meshes[0];
        const Vec3& v = m.P[static_cast<std::size_t>(i) % m.P.size()];
        o[(axis + 1) % 3] = v[(axis + 1) % 3];
        o[(axis + 2) % 3] = v[(axis + 2) % 3];
        checkSame(s, o, d, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
    }
}

TEST_CASE("equal distances go to the first primitive, whatever the traversal order", "[render][bvh]") {
    // A grid of quads, each made twice (coincident duplicates), hit exactly at shared
    // vertices and edges: many primitives at exactly the same distance.
    SceneData s;
    std::vector<PrimRef> refs;
    std::vector<Vec3> lo, hi;
    Mesh m;
    const int n = 24;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.P.push_back({i * 0.25 - 3, j * 0.25 - 3, 4});
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int copy = 0; copy < 2; ++copy)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                m.tri.insert(m.tri.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                m.tri.insert(m.tri.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            }
    s.meshes.push_back(std::move(m));
    finish(s, refs, lo, hi);
    int checked = 0;
    for (int j = 1; j < n; ++j)
        for (int i = 1; i < n; ++i) {
            const Vec3 vertex{i * 0.25 - 3, j * 0.25 - 3, 4};
            checkSame(s, {vertex.x, vertex.y, 0}, {0, 0, 1}, 0, 1e38);             // orthographic, at a vertex
            checkSame(s, {0, 0, 0}, vertex, 0, 1e38);                               // perspective, at a vertex
            checkSame(s, {vertex.x + 0.125, vertex.y, 0}, {0, 0, 1}, 0, 1e38);     // on a shared edge
            checkSame(s, {vertex.x + 0.125, vertex.y + 0.125, 0}, {0, 0, 1}, 0, 1e38);   // on a diagonal
            checked += 4;
        }
    CHECK(checked == 4 * 23 * 23);
}
