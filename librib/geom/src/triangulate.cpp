// SPDX-License-Identifier: Apache-2.0
// Constrained Delaunay triangulation of a polygon with holes in its best-fit plane (CGAL).
#include "rib/geom/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <limits>
#include <list>

namespace rib::geom {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

struct FaceInfo {
    int nesting = -1;
    bool interior() const { return nesting % 2 == 1; }
};
// The default marks vertices CGAL creates itself (at constraint intersections).
struct VertexInfo {
    std::uint32_t index = kNoIndex;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: intersecting constraints (self-intersecting loops in real files)
// are split instead of throwing.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

void setReason(std::string* why, const char* text) {
    if (why) *why = text;
}

// Nesting levels by flood fill from the infinite face: each crossed constraint edge adds
// one level, so odd levels are inside the outer loop and outside every hole (even-odd).
void markDomains(Cdt& cdt) {
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
    std::list<Cdt::Face_handle> border{cdt.infinite_face()};
    int level = 0;
    while (!border.empty()) {
        std::list<Cdt::Face_handle> next;
        while (!border.empty()) {
            std::list<Cdt::Face_handle> queue{border.front()};
            border.pop_front();
            while (!queue.empty()) {
                Cdt::Face_handle fh = queue.front();
                queue.pop_front();
                if (fh->info().nesting != -1) continue;
                fh->info().nesting = level;
                for (int i = 0; i < 3; ++i) {
                    Cdt::Face_handle n = fh->neighbor(i);
                    if (n->info().nesting != -1) continue;
                    if (cdt.is_constrained(Cdt::Edge(fh, i)))
                        next.push_back(n);
                    else
                        queue.push_back(n);
                }
            }
        }
        border.swap(next);
        ++level;
    }
}

}  // namespace

bool triangulatePolygon(std::span<const Vec3> points, std::span<const std::uint32_t> loopSizes,
                        std::vector<std::uint32_t>& triangles, std::string* why) {
    std::size_t total = 0;
    for (std::uint32_t n : loopSizes) total += n;
    if (loopSizes.empty() || total > points.size() || loopSizes[0] < 3) {
        setReason(why, "fewer than 3 points in the outer loop, or loop sizes exceed the points");
        return false;
    }
    for (std::size_t i = 0; i < total; ++i)
        if (!finite(points[i])) {
            setReason(why, "non-finite coordinate");
            return false;
        }

    // Newell normal of the outer loop: its direction fixes the 2-D winding, so triangles
    // come out wound like the outer loop.
    double n[3] = {0, 0, 0};
    const std::uint32_t outer = loopSizes[0];
    double lo[3] = {points[0][0], points[0][1], points[0][2]}, hi[3] = {lo[0], lo[1], lo[2]};
    for (std::uint32_t i = 0; i < outer; ++i) {
        const Vec3& a = points[i];
        const Vec3& b = points[(i + 1) % outer];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], a[k]);
            hi[k] = std::max(hi[k], a[k]);
        }
    }
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double diag2 = (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]);
    // Relative test: scale-free, so 1e-30 and 1e30 sized polygons behave alike.
    if (!(len > 1e-12 * diag2) || !std::isfinite(len)) {
        setReason(why, "zero area (collinear or coincident points)");
        return false;
    }
    for (double& c : n) c /= len;
    // Orthonormal basis (u, v) of the plane with u x v = n.
    double a[3] = {1, 0, 0};
    if (std::fabs(n[0]) > 0.9) a[0] = 0, a[1] = 1;
    double u[3] = {a[1] * n[2] - a[2] * n[1], a[2] * n[0] - a[0] * n[2], a[0] * n[1] - a[1] * n[0]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& c : u) c /= ul;
    const double v[3] = {n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2],
                         n[0] * u[1] - n[1] * u[0]};
    // Centre before projecting so coordinates far from the origin keep their precision.
    const double c0[3] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    auto project = [&](const Vec3& p) {
        const double d[3] = {p[0] - c0[0], p[1] - c0[1], p[2] - c0[2]};
        return K::Point_2(d[0] * u[0] + d[1] * u[1] + d[2] * u[2], d[0] * v[0] + d[1] * v[1] + d[2] * v[2]);
    };

    try {
        Cdt cdt;
        std::size_t start = 0;
        bool snapped = false;
        for (std::uint32_t size : loopSizes) {
            std::vector<Cdt::Vertex_handle> handles;
            handles.reserve(size);
            for (std::uint32_t i = 0; i < size; ++i) {
                Cdt::Vertex_handle h = cdt.insert(project(points[start + i]));
                if (h->info().index == kNoIndex) h->info().index = static_cast<std::uint32_t>(start + i);
                handles.push_back(h);
            }
            // Degenerate holes (fewer than 3 points) add no constraint: they enclose nothing.
            for (std::uint32_t i = 0; size >= 3 && i < size; ++i) {
                Cdt::Vertex_handle p = handles[i], q = handles[(i + 1) % size];
                if (p != q) cdt.insert_constraint(p, q);
            }
            start += size;
        }
        // Vertices created at constraint intersections have no input index: snap each to the
        // nearest input point so the output stays an index list.
        for (auto vh = cdt.finite_vertices_begin(); vh != cdt.finite_vertices_end(); ++vh) {
            if (vh->info().index != kNoIndex) continue;
            snapped = true;
            double best = std::numeric_limits<double>::infinity();
            std::uint32_t bi = 0;
            for (std::uint32_t i = 0; i < total; ++i) {
                const double d = CGAL::squared_distance(vh->point(), project(points[i]));
                if (d < best) best = d, bi = i;
            }
            vh->info().index = bi;
        }
        if (cdt.dimension() < 2) {
            setReason(why, "zero area (collinear or coincident points)");
            return false;
        }
        markDomains(cdt);
        const std::size_t before = triangles.size();
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
            if (!f->info().interior()) continue;
            const std::uint32_t i0 = f->vertex(0)->info().index, i1 = f->vertex(1)->info().index,
                                i2 = f->vertex(2)->info().index;
            if (i0 == i1 || i1 == i2 || i0 == i2) continue;  // collapsed by snapping
            triangles.insert(triangles.end(), {i0, i1, i2});
        }
        if (triangles.size() == before) {
            setReason(why, "no interior triangles (zero area or fully covered by holes)");
            return false;
        }
        if (snapped) setReason(why, "self-intersecting loops: intersection points snapped to the nearest vertex");
        return true;
    } catch (...) {   // CGAL's precondition and assertion exceptions: a reason, never a throw
        setReason(why, "triangulation failed");
        return false;
    }
}

}  // namespace rib::geom
