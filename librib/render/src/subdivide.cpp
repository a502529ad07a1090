// SPDX-License-Identifier: Apache-2.0
// SubdivisionMesh: Catmull-Clark with crease, corner, hole and interpolateboundary tags.
//
// The mesh structure is an edge map over indexed faces rather than a half-edge library:
// production meshes are often non-manifold (edges with three or more faces), which
// half-edge structures such as OpenMesh's reject; here such edges simply act as sharp.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "builder.hpp"

namespace rib::render::detail {
namespace {

struct CcMesh {
    std::vector<Vec3> P;
    std::vector<Vec3> C, O;               // per-vertex colours (interpolated linearly)
    std::vector<std::uint32_t> start;     // face f: indices [start[f], start[f+1])
    std::vector<std::uint32_t> idx;
    std::vector<char> hole;
    std::vector<double> cornerSharp;      // per vertex
    std::unordered_map<std::uint64_t, double> crease;   // edge key -> sharpness
    std::size_t faces() const { return start.size() - 1; }
};

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | b;
}

CcMesh subdivideOnce(const CcMesh& m, bool interpolateBoundary) {
    const std::size_t nv = m.P.size(), nf = m.faces();
    const bool colours = !m.C.empty();
    // Edges.
    std::unordered_map<std::uint64_t, std::uint32_t> edgeIndex;
    std::vector<std::array<std::uint32_t, 2>> edgeVerts;
    std::vector<std::vector<std::uint32_t>> edgeFaces;
    for (std::uint32_t f = 0; f < nf; ++f)
        for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k) {
            const std::uint32_t a = m.idx[k], b = m.idx[k + 1 < m.start[f + 1] ? k + 1 : m.start[f]];
            auto [it, inserted] = edgeIndex.try_emplace(edgeKey(a, b), static_cast<std::uint32_t>(edgeVerts.size()));
            if (inserted) {
                edgeVerts.push_back({a, b});
                edgeFaces.emplace_back();
            }
            edgeFaces[it->second].push_back(f);
        }
    const std::size_t ne = edgeVerts.size();
    auto sharpness = [&](std::size_t e) {
        const auto it = m.crease.find(edgeKey(edgeVerts[e][0], edgeVerts[e][1]));
        double s = it != m.crease.end() ? it->second : 0;
        if (edgeFaces[e].size() != 2) s = interpolateBoundary || edgeFaces[e].size() > 2 ? 1e9 : s;
        return s;
    };
    CcMesh out;
    out.P.resize(nv + ne + nf);
    if (colours) out.C.resize(out.P.size()), out.O.resize(out.P.size());
    // Face points.
    for (std::uint32_t f = 0; f < nf; ++f) {
        Vec3 s{}, cs{}, os{};
        const double n = m.start[f + 1] - m.start[f];
        for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k) {
            s += m.P[m.idx[k]];
            if (colours) cs += m.C[m.idx[k]], os += m.O[m.idx[k]];
        }
        out.P[nv + ne + f] = s / n;
        if (colours) out.C[nv + ne + f] = cs / n, out.O[nv + ne + f] = os / n;
    }
    // Edge points: smooth average, sharp midpoint, blended for fractional sharpness.
    for (std::size_t e = 0; e < ne; ++e) {
        const Vec3 mid = (m.P[edgeVerts[e][0]] + m.P[edgeVerts[e][1]]) * 0.5;
        const double s = sharpness(e);
        Vec3 p = mid;
        if (edgeFaces[e].size() == 2 && s < 1) {
            const Vec3 smooth = (m.P[edgeVerts[e][0]] + m.P[edgeVerts[e][1]] + out.P[nv + ne + edgeFaces[e][0]] +
                                 out.P[nv + ne + edgeFaces[e][1]]) * 0.25;
            p = smooth * (1 - s) + mid * s;
        }
        out.P[nv + e] = p;
        if (colours) {
            out.C[nv + e] = (m.C[edgeVerts[e][0]] + m.C[edgeVerts[e][1]]) * 0.5;
            out.O[nv + e] = (m.O[edgeVerts[e][0]] + m.O[edgeVerts[e][1]]) * 0.5;
        }
    }
    // Vertex points.
    std::vector<std::vector<std::uint32_t>> vertEdges(nv), vertFaces(nv);
    for (std::size_t e = 0; e < ne; ++e)
        for (auto v : edgeVerts[e]) vertEdges[v].push_back(static_cast<std::uint32_t>(e));
    for (std::uint32_t f = 0; f < nf; ++f)
        for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k) vertFaces[m.idx[k]].push_back(f);
    for (std::size_t v = 0; v < nv; ++v) {
        const Vec3 V = m.P[v];
        if (colours) out.C[v] = m.C[v], out.O[v] = m.O[v];
        const auto& es = vertEdges[v];
        if (es.empty()) {
            out.P[v] = V;
            continue;
        }
        std::vector<std::uint32_t> sharp;
        double sharpSum = 0;
        for (auto e : es)
            if (sharpness(e) > 0) sharp.push_back(e), sharpSum += std::min(1.0, sharpness(e));
        const double corner = v < m.cornerSharp.size() ? m.cornerSharp[v] : 0;
        Vec3 smooth;
        {
            const double n = static_cast<double>(es.size());
            Vec3 Q{}, R{};
            for (auto f : vertFaces[v]) Q += out.P[nv + ne + f];
            Q = Q / static_cast<double>(std::max<std::size_t>(1, vertFaces[v].size()));
            for (auto e : es) R += (m.P[edgeVerts[e][0]] + m.P[edgeVerts[e][1]]) * 0.5;
            R = R / n;
            smooth = (Q + R * 2 + V * (n - 3)) / n;
        }
        Vec3 p = smooth;
        if (corner > 0 || sharp.size() > 2) {
            p = corner > 0 && corner < 1 ? smooth * (1 - corner) + V * corner : V;
        } else if (sharp.size() == 2) {
            auto other = [&](std::uint32_t e) { return edgeVerts[e][0] == v ? edgeVerts[e][1] : edgeVerts[e][0]; };
            const Vec3 creaseP = (V * 6 + m.P[other(sharp[0])] + m.P[other(sharp[1])]) / 8;
            const double s = sharpSum / 2;
            p = s >= 1 ? creaseP : smooth * (1 - s) + creaseP * s;
        }
        out.P[v] = p;
        out.cornerSharp.push_back(std::max(0.0, corner - 1) > 0 ? corner - 1 : (corner >= 1e8 ? corner : 0));
    }
    // Children: each n-gon becomes n quads (v_i, e_i, f, e_{i-1}).
    out.start.push_back(0);
    for (std::uint32_t f = 0; f < nf; ++f) {
        const std::uint32_t s = m.start[f], n = m.start[f + 1] - s;
        for (std::uint32_t k = 0; k < n; ++k) {
            const std::uint32_t v = m.idx[s + k];
            const std::uint32_t next = m.idx[s + (k + 1) % n], prev = m.idx[s + (k + n - 1) % n];
            const auto eNext = static_cast<std::uint32_t>(nv + edgeIndex[edgeKey(v, next)]);
            const auto ePrev = static_cast<std::uint32_t>(nv + edgeIndex[edgeKey(prev, v)]);
            out.idx.insert(out.idx.end(), {v, eNext, static_cast<std::uint32_t>(nv + ne + f), ePrev});
            out.start.push_back(static_cast<std::uint32_t>(out.idx.size()));
            out.hole.push_back(m.hole[f]);
        }
    }
    // Creases halve into two child edges with sharpness - 1.
    for (std::size_t e = 0; e < ne; ++e) {
        const auto it = m.crease.find(edgeKey(edgeVerts[e][0], edgeVerts[e][1]));
        if (it == m.crease.end() || it->second <= 1) continue;
        const double s = it->second >= 1e8 ? it->second : it->second - 1;
        const auto mid = static_cast<std::uint32_t>(nv + e);
        out.crease[edgeKey(edgeVerts[e][0], mid)] = s;
        out.crease[edgeKey(mid, edgeVerts[e][1])] = s;
    }
    return out;
}

}  // namespace

void Impl::subdivisionMesh(const Call& c) {
    if (!geometryWanted() || !allFinite(c)) return;
    const std::optional<ClassCounts> admitted = admitPrimitive(c);   // nvertices, indices, tags, the points
    if (!admitted) return;
    const ClassCounts& counts = *admitted;
    warnIfSingularTransform(c);
    const std::string_view scheme = c.args.empty() || c.args[0].strings.empty() ? std::string_view{} : c.args[0].strings[0];
    if (scheme != "catmull-clark")
        note("SubdivisionMesh " + std::string(scheme), c.range, DiagCode::RenderUnsupportedFeature,
             "subdivision scheme \"" + std::string(scheme) + "\" is not modelled; Catmull-Clark used", "as catmull-clark");
    const auto nverts = c.args.size() > 1 ? c.args[1].ints : std::span<const std::int32_t>{};
    const auto verts = c.args.size() > 2 ? c.args[2].ints : std::span<const std::int32_t>{};
    const Param* P = c.param("P");
    if (!P)
        return note("SubdivisionMesh Pw/Pz", c.range, DiagCode::RenderUnsupportedFeature,
                    "subdivision meshes with Pw or Pz are not modelled; skipped", "");
    // Model checked the counts and that every index is below the points in "P"; the mesh
    // has the referenced ones (max index + 1).
    const std::size_t npts = counts.vertex;
    for (auto n : nverts)
        if (n < 3) return degenerate(c, "a face has fewer than 3 vertices");
    CcMesh m;
    for (std::size_t i = 0; i < npts; ++i)
        m.P.push_back(xformPoint({P->value.floats[i * 3], P->value.floats[i * 3 + 1], P->value.floats[i * 3 + 2]}, ctm));
    m.start.push_back(0);
    for (auto n : nverts) m.start.push_back(m.start.back() + static_cast<std::uint32_t>(n));
    for (auto v : verts) m.idx.push_back(static_cast<std::uint32_t>(v));
    m.hole.assign(nverts.size(), 0);
    m.cornerSharp.assign(npts, 0);
    auto Cs = primvar(c, "Cs", 3, counts), Os = primvar(c, "Os", 3, counts);
    Vec3 constCs = attr.color, constOs = attr.opacity;
    if (Cs && Cs->storage == StorageClass::Constant) constCs = pvColor(*Cs, 0);
    if (Os && Os->storage == StorageClass::Constant) constOs = pvColor(*Os, 0);
    const bool colours = (Cs && (Cs->storage == StorageClass::Vertex || Cs->storage == StorageClass::Varying)) ||
                         (Os && (Os->storage == StorageClass::Vertex || Os->storage == StorageClass::Varying));
    if (colours) {
        m.C.assign(npts, constCs), m.O.assign(npts, constOs);
        for (std::size_t i = 0; i < npts; ++i) {
            if (Cs && Cs->storage != StorageClass::Constant && Cs->storage != StorageClass::Uniform) m.C[i] = pvColor(*Cs, i);
            if (Os && Os->storage != StorageClass::Constant && Os->storage != StorageClass::Uniform) m.O[i] = pvColor(*Os, i);
        }
    }
    // Tags.
    bool interpolateBoundary = false;
    if (c.args.size() >= 7) {
        const auto tags = c.args[3].strings;
        const auto nargs = c.args[4].ints;
        const auto intargs = c.args[5].ints;
        const auto floatargs = c.args[6].floats;
        std::size_t ii = 0, fi = 0;
        // HierarchicalSubdivisionMesh gives 3 counts per tag (ints, floats, strings).
        const std::size_t stride = c.id == RequestId::HierarchicalSubdivisionMesh ? 3 : 2;
        for (std::size_t t = 0; t < tags.size() && stride * t + 1 < nargs.size(); ++t) {
            const auto ni = static_cast<std::size_t>(std::max(0, nargs[stride * t])),
                       nf = static_cast<std::size_t>(std::max(0, nargs[stride * t + 1]));
            if (ii + ni > intargs.size() || fi + nf > floatargs.size()) break;
            const std::string_view tag = tags[t];
            const double sharp = nf > 0 ? floatargs[fi] : 1e9;
            const double s = sharp >= 10 ? 1e9 : sharp;   // RenderMan: 10 and above is infinitely sharp
            if (tag == "interpolateboundary") {
                interpolateBoundary = ni == 0 || intargs[ii] != 0;
            } else if (tag == "crease") {
                for (std::size_t k = 0; k + 1 < ni; ++k) {
                    const auto a = intargs[ii + k], b = intargs[ii + k + 1];
                    if (a >= 0 && b >= 0 && static_cast<std::size_t>(a) < npts && static_cast<std::size_t>(b) < npts)
                        m.crease[edgeKey(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b))] = s;
                }
            } else if (tag == "corner") {
                for (std::size_t k = 0; k < ni; ++k) {
                    const auto v = intargs[ii + k];
                    const double cs = nf > k ? floatargs[fi + k] : s;
                    if (v >= 0 && static_cast<std::size_t>(v) < npts) m.cornerSharp[static_cast<std::size_t>(v)] = cs >= 10 ? 1e9 : cs;
                }
            } else if (tag == "hole") {
                for (std::size_t k = 0; k < ni; ++k) {
                    const auto f = intargs[ii + k];
                    if (f >= 0 && static_cast<std::size_t>(f) < m.hole.size()) m.hole[static_cast<std::size_t>(f)] = 1;
                }
            } else {
                note("subdivision tag " + std::string(tag), c.range, DiagCode::RenderUnsupportedFeature,
                     "subdivision tag \"" + std::string(tag) + "\" is not modelled; ignored", "");
            }
            ii += ni, fi += nf;
        }
    }
    // Without interpolateboundary, faces with a boundary vertex have no limit surface (as
    // for uniform B-spline patches, whose surface spans only the inner control faces): they
    // take part in the refinement but are not drawn, like holes.
    if (!interpolateBoundary) {
        std::unordered_map<std::uint64_t, int> edgeCount;
        for (std::size_t f = 0; f + 1 < m.start.size(); ++f)
            for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k)
                ++edgeCount[edgeKey(m.idx[k], m.idx[k + 1 < m.start[f + 1] ? k + 1 : m.start[f]])];
        std::vector<char> boundaryVertex(m.P.size(), 0);
        for (const auto& [key, n] : edgeCount)
            if (n == 1) boundaryVertex[key >> 32] = 1, boundaryVertex[key & 0xFFFFFFFFu] = 1;
        for (std::size_t f = 0; f + 1 < m.start.size(); ++f)
            for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k)
                if (boundaryVertex[m.idx[k]]) m.hole[f] = 1;
    }
    // Levels: halve the longest projected control edge until it is near the tolerance.
    double longest = 0;
    for (std::size_t f = 0; f + 1 < m.start.size(); ++f)
        for (std::uint32_t k = m.start[f]; k < m.start[f + 1]; ++k) {
            const Vec3& a = m.P[m.idx[k]];
            const Vec3& b = m.P[m.idx[k + 1 < m.start[f + 1] ? k + 1 : m.start[f]]];
            longest = std::max(longest, length(a - b) * hullPixelsPerUnit({a, b}));
        }
    int levels = 1;
    // Control edges end up about 32 tolerances (8 pixels at the default) long: the refined
    // polyhedron is then within the tolerance of the limit surface for smooth regions.
    while (levels < 5 && longest / std::exp2(levels) > 32 * tolerance()) ++levels;
    // Level 1 turns each n-gon into n quads, each later level every quad into 4: 2 triangles
    // per quad. Refined only as deep as the per-primitive budget allows; over it even at
    // level 1, the mesh is skipped.
    auto trianglesAt = [&](int level) {
        return 2 * static_cast<std::uint64_t>(verts.size()) << (2 * (level - 1));
    };
    while (levels > 1 && !fitsPrimitiveBudget(trianglesAt(levels))) --levels;
    if (!admitTriangles(c, trianglesAt(levels))) return;
    for (int l = 0; l < levels; ++l) m = subdivideOnce(m, interpolateBoundary);
    Mesh out;
    out.material = currentMaterial();
    out.twoSided = attr.sides != 1;
    // P is in camera space, where a negative-determinant CTM reverses dPdu x dPdv.
    out.flip = (orientationSign() < 0) != (determinant3(ctm) < 0);
    out.constCs = constCs, out.constOs = constOs;
    out.P = m.P;
    if (colours) out.Cs = m.C, out.Os = m.O;
    out.N.assign(m.P.size(), Vec3{});
    for (std::size_t f = 0; f + 1 < m.start.size(); ++f) {
        if (m.hole[f]) continue;
        const std::uint32_t s = m.start[f], n = m.start[f + 1] - s;
        for (std::uint32_t k = 1; k + 1 < n; ++k) {
            const std::uint32_t a = m.idx[s], b = m.idx[s + k], d = m.idx[s + k + 1];
            const Vec3 fn = cross(m.P[b] - m.P[a], m.P[d] - m.P[a]);
            if (!(length(fn) > 0)) continue;
            out.tri.insert(out.tri.end(), {a, b, d});
            out.N[a] += fn, out.N[b] += fn, out.N[d] += fn;
        }
    }
    for (Vec3& n : out.N) n = normalize(out.flip ? -n : n);
    out.face.assign(out.tri.size() / 3, 0);
    addMesh(std::move(out));
}

}  // namespace rib::render::detail
