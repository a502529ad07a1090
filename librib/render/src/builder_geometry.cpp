// SPDX-License-Identifier: Apache-2.0
// SceneBuilder geometry intake: model's rules for every primitive (admitPrimitive), primitive
// variables, the tessellation budgets, quadrics, polygons and the meshes and grids every
// tessellator emits (tessellate.cpp, subdivide.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "builder.hpp"
#include "rib/geom/triangulate.hpp"

namespace rib::render::detail {

namespace {
/// A quadric under a projective CTM is tessellated into this many segments in u and in v.
constexpr int kQuadricMeshSegments = 64;

}  // namespace

std::string ruleNote(DiagCode rule, std::string_view why) {
    return "[" + std::string(diagInfo(rule).id) + "] " + std::string(why);
}

void Impl::addPrim(PrimRef ref, const Vec3& lo, const Vec3& hi) {
    refs.push_back(ref);
    rlo.push_back(lo);
    rhi.push_back(hi);
}

// The inverse used to intersect quadrics; a singular matrix is regularised by a relative
// 1e-12 on its diagonal, so a surface squashed to zero thickness renders as the limit of
// the nearly squashed ones (continuously) instead of vanishing.
bool Impl::quadricInverse(const Matrix4& m, Matrix4& inv) {
    if (invert(m, inv)) return true;
    double scale = 0;
    for (int r = 0; r < 3; ++r) scale = std::max(scale, std::hypot(m(r, 0), m(r, 1), m(r, 2)));
    if (!(scale > 0) || !std::isfinite(scale)) return false;
    Matrix4 reg = m;
    for (int k = 0; k < 3; ++k) reg(k, k) += 1e-12 * scale;
    return invert(reg, inv);
}

bool Impl::allFinite(const Call& c) {
    for (const Value& v : c.args)
        for (float f : v.floats)
            if (!std::isfinite(f)) return nonFinite(c, "a positional argument");
    for (const Param& p : c.params)
        for (float f : p.value.floats)
            if (!std::isfinite(f)) return nonFinite(c, "parameter \"" + std::string(p.name) + "\"");
    return true;
}

bool Impl::nonFinite(const Call& c, const std::string& where) {
    diags.report(DiagCode::RenderNonFiniteInput, c.range,
                 "NaN or Inf in " + where + " of " + std::string(c.name()) + "; skipped",
                 {DiagnosticNote{SourceRange{}, ruleNote(DiagCode::NonFinite, "a value is NaN or infinite")}});
    ++stats.skipped;
    return false;
}

// ---- Primitive variables ------------------------------------------------------------

std::optional<PrimVar> Impl::primvar(const Call& c, std::string_view name, std::uint32_t components,
                                     const ClassCounts& counts) {
    const Param* p = c.param(name);
    if (!p || p->value.floats.empty()) return std::nullopt;
    if (const auto i = static_cast<std::size_t>(p - c.params.data()); i < ignoredParams.size() && ignoredParams[i])
        return std::nullopt;   // reported by admitPrimitive
    // One classification with the validator (model): an undeclared or malformed parameter
    // has no known class, so its values are not used.
    const std::optional<StorageClass> storage = countedClass(*p);
    if (!storage) return std::nullopt;
    PrimVar pv;
    pv.param = p;
    pv.storage = *storage;
    pv.values = p->value.floats;
    pv.components = components;
    // The counts are model's (admitPrimitive); `components` is what the renderer reads per
    // element, which a declaration may not give (a "vertex float st").
    const std::optional<std::uint64_t> needValues = checkedMul(counts.of(pv.storage), components);
    if (!needValues || pv.values.size() < *needValues) {
        std::ostringstream os;
        os << "\"" << name << "\" has " << pv.values.size() << " values, " << toString(pv.storage) << " needs ";
        if (needValues) os << *needValues;
        else os << "more than 2^64";
        os << "; ignored";
        diags.report(DiagCode::RenderBadPrimvar, p->tokenRange.valid() ? p->tokenRange : c.range, os.str());
        return std::nullopt;
    }
    return pv;
}

Vec3 Impl::pvColor(const PrimVar& pv, std::size_t i) const {
    const std::size_t k = pv.storage == StorageClass::Constant ? 0 : i;
    return {pv.values[k * 3], pv.values[k * 3 + 1], pv.values[k * 3 + 2]};
}

// Gathers Cs and Os as corner colours of a parametric primitive (quadrics, patches).
void Impl::cornerColors(const Call& c, const ClassCounts& counts, CornerColor& Cs, CornerColor& Os,
                        const std::array<std::size_t, 4>& varyingIndex) {
    Cs.c.fill(attr.color);
    Os.c.fill(attr.opacity);
    auto fill = [&](std::string_view name, CornerColor& out) {
        auto pv = primvar(c, name, 3, counts);
        if (!pv) return;
        if (pv->storage == StorageClass::Constant || pv->storage == StorageClass::Uniform) {
            out.c.fill(pvColor(*pv, 0));
            return;
        }
        out.varying = true;
        for (int k = 0; k < 4; ++k) out.c[static_cast<std::size_t>(k)] = pvColor(*pv, varyingIndex[static_cast<std::size_t>(k)]);
    };
    fill("Cs", Cs);
    fill("Os", Os);
}

// ---- Geometry: quadrics ------------------------------------------------------------------

void Impl::quadric(const Call& c, QuadricKind kind) {
    if (!geometryWanted() || !allFinite(c)) return;
    const std::optional<ClassCounts> counts = admitPrimitive(c);
    if (!counts) return;
    warnIfSingularTransform(c);
    const std::span<const float> a = c.args.empty() ? std::span<const float>{} : c.args[0].floats;
    Quadric q;
    q.kind = kind;
    const double deg = std::numbers::pi / 180.0;
    auto arg = [&](std::size_t i) { return i < a.size() ? static_cast<double>(a[i]) : 0.0; };
    switch (kind) {
    case QuadricKind::Sphere:
    case QuadricKind::Cylinder:
    case QuadricKind::Paraboloid:
        q.p = {arg(0), arg(1), arg(2)};
        q.thetaMax = arg(3) * deg;
        break;
    case QuadricKind::Cone:
    case QuadricKind::Disk:
        q.p = {arg(0), arg(1)};
        q.thetaMax = arg(2) * deg;
        break;
    case QuadricKind::Hyperboloid:
        q.p = {arg(0), arg(1), arg(2), arg(3), arg(4), arg(5)};
        q.thetaMax = arg(6) * deg;
        break;
    case QuadricKind::Torus:
        q.p = {arg(0), arg(1), arg(2) * deg, arg(3) * deg};
        q.thetaMax = arg(4) * deg;
        break;
    }
    q.thetaMax = std::clamp(q.thetaMax, -2 * std::numbers::pi, 2 * std::numbers::pi);
    if (q.thetaMax == 0 || (kind == QuadricKind::Sphere && q.p[0] == 0) ||
        (kind == QuadricKind::Torus && q.p[1] == 0)) {
        diags.report(DiagCode::RenderDegeneratePrimitive, c.range,
                     std::string(c.name()) + " has zero size or zero sweep; nothing to render");
        ++stats.skipped;
        return;
    }
    // Before its primitive variables are read: a file of millions of quadrics over the budget
    // costs a count each.
    if (!admitTriangles(c, ctm.isAffine() ? kQuadricTriangleCost : 2 * kQuadricMeshSegments * kQuadricMeshSegments)) return;
    cornerColors(c, *counts, q.Cs, q.Os, {0, 1, 2, 3});
    q.st = attr.st;
    if (auto st = primvar(c, "st", 2, *counts); st && st->storage != StorageClass::Constant &&
                                                 st->storage != StorageClass::Uniform)
        for (std::size_t k = 0; k < 8; ++k) q.st[k] = st->values[k];
    q.material = currentMaterial();
    q.twoSided = attr.sides != 1;
    if (!ctm.isAffine()) {
        // A projective CTM (Perspective inside the world) does not keep quadrics quadric:
        // tessellate the surface instead.
        quadricAsMesh(c, q);
        return;
    }
    q.toCamera = ctm;
    if (!quadricInverse(ctm, q.toObject)) {
        diags.report(DiagCode::RenderSingularTransform, c.range, "the current transformation is zero; skipped");
        ++stats.skipped;
        return;
    }
    orientQuadric(q, orientationSign());
    Vec3 lo, hi;
    quadricBound(q, lo, hi);
    Vec3 blo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity()};
    Vec3 bhi = -blo;
    for (int k = 0; k < 8; ++k) {
        const Vec3 corner{(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
        const Vec3 pc = xformPoint(corner, ctm);
        blo = vmin(blo, pc);
        bhi = vmax(bhi, pc);
    }
    data->quadrics.push_back(q);
    ++stats.quadrics;
    addPrim({PrimRef::kQuadricGeom, static_cast<std::uint32_t>(data->quadrics.size() - 1)}, blo, bhi);
}

void Impl::quadricAsMesh(const Call& c, const Quadric& q) {
    const int n = kQuadricMeshSegments;
    Grid g;
    g.nu = n + 1, g.nv = n + 1;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
            g.P.push_back(quadricPoint(q, u, v));
            g.uv.push_back({u, v});
        }
    diags.report(DiagCode::RenderUnsupportedFeature, c.range,
                 "projective transformation on a quadric: rendered tessellated (64 x 64)");
    emitGrid(g, q.Cs, q.Os, q.st);
}

// ---- Geometry: polygons --------------------------------------------------------------

void Impl::polygons(const Call& c, std::span<const std::int32_t> nloops, std::span<const std::int32_t> nverts,
                    std::span<const std::int32_t> verts) {
    if (!geometryWanted() || !allFinite(c)) return;
    const std::optional<ClassCounts> admitted = admitPrimitive(c);
    if (!admitted) return;
    const ClassCounts& counts = *admitted;
    warnIfSingularTransform(c);
    const Param* P = c.param("P");
    if (!P || P->value.floats.size() < 3) {
        if (!P) {   // model accepts Pw and Pz
            diags.report(DiagCode::RenderUnsupportedFeature, c.range, "polygons with Pw: only P is supported; skipped");
        } else {
            diags.report(DiagCode::RenderDegeneratePrimitive, c.range, std::string(c.name()) + " has no vertices; skipped");
        }
        ++stats.skipped;
        return;
    }
    // Model checked the topology: the counts add up and every index is below the vertex
    // count (max index + 1, at most the points in "P"; unreferenced ones are not used).
    const std::size_t nvertex = counts.vertex;
    for (auto n : nloops)
        if (n < 1) return degenerate(c, "a face has no loop");
    // A face of V vertices in L loops triangulates into at most V + 2 L - 4 triangles.
    std::uint64_t triangles = 0;
    for (std::size_t f = 0, loop = 0; f < nloops.size(); ++f) {
        std::uint64_t v = 0;
        for (std::int32_t l = 0; l < nloops[f]; ++l, ++loop) v += static_cast<std::uint64_t>(nverts[loop]);
        const std::uint64_t bound = v + 2 * static_cast<std::uint64_t>(nloops[f]);
        if (bound > 4) triangles += bound - 4;
    }
    if (!admitTriangles(c, triangles)) return;

    auto Cs = primvar(c, "Cs", 3, counts);
    auto Os = primvar(c, "Os", 3, counts);
    auto N = primvar(c, "N", 3, counts);
    auto st = primvar(c, "st", 2, counts);
    auto sp = primvar(c, "s", 1, counts), tp = primvar(c, "t", 1, counts);
    auto isFace = [](const std::optional<PrimVar>& pv) {
        return pv && (pv->storage == StorageClass::FaceVarying || pv->storage == StorageClass::FaceVertex);
    };
    const bool perCorner = isFace(Cs) || isFace(Os) || isFace(N) || isFace(st) || isFace(sp) || isFace(tp);

    Mesh m;
    m.material = currentMaterial();
    m.twoSided = attr.sides != 1;
    m.constCs = attr.color;
    m.constOs = attr.opacity;
    const double det = determinant3(ctm);
    m.flip = (orientationSign() < 0) != (det < 0);   // camera-space P: det < 0 reverses the cross product
    Matrix4 inv;
    invert(ctm, inv);
    const std::size_t nOut = perCorner ? verts.size() : nvertex;
    auto vertexOf = [&](std::size_t outIndex) { return perCorner ? static_cast<std::size_t>(verts[outIndex]) : outIndex; };
    m.P.resize(nOut);
    for (std::size_t i = 0; i < nOut; ++i) {
        const std::size_t v = vertexOf(i);
        m.P[i] = xformPoint({P->value.floats[v * 3], P->value.floats[v * 3 + 1], P->value.floats[v * 3 + 2]}, ctm);
    }
    // Index of the value for output vertex i and face f.
    auto valueIndex = [&](const PrimVar& pv, std::size_t outIndex, std::size_t face) -> std::size_t {
        switch (pv.storage) {
        case StorageClass::Constant: return 0;
        case StorageClass::Uniform: return face;
        case StorageClass::FaceVarying:
        case StorageClass::FaceVertex: return outIndex;   // perCorner is set
        default: return vertexOf(outIndex);
        }
    };
    // Uniform values are per face; vertex-like values per output vertex. A face index per
    // output vertex is needed only for uniform classes with per-corner output.
    std::vector<std::size_t> cornerFace;
    if (perCorner) {
        cornerFace.resize(verts.size());
        std::size_t corner = 0, loop = 0;
        for (std::size_t f = 0; f < nloops.size(); ++f)
            for (std::int32_t l = 0; l < nloops[f]; ++l, ++loop)
                for (std::int32_t k = 0; k < nverts[loop]; ++k) cornerFace[corner++] = f;
    }
    auto perVertexColor = [&](const std::optional<PrimVar>& pv, std::vector<Vec3>& out, std::vector<Vec3>& face, Vec3& cst) {
        if (!pv) return;
        if (pv->storage == StorageClass::Constant) {
            cst = pvColor(*pv, 0);
        } else if (pv->storage == StorageClass::Uniform) {
            face.resize(nloops.size());
            for (std::size_t f = 0; f < nloops.size(); ++f) face[f] = pvColor(*pv, f);
        } else {
            out.resize(nOut);
            for (std::size_t i = 0; i < nOut; ++i) out[i] = pvColor(*pv, valueIndex(*pv, i, perCorner ? cornerFace[i] : 0));
        }
    };
    perVertexColor(Cs, m.Cs, m.faceCs, m.constCs);
    perVertexColor(Os, m.Os, m.faceOs, m.constOs);
    if (N && N->storage != StorageClass::Constant && N->storage != StorageClass::Uniform) {
        m.N.resize(nOut);
        for (std::size_t i = 0; i < nOut; ++i) m.N[i] = normalize(xformNormal(pvColor(*N, valueIndex(*N, i, 0)), inv));
    }
    if (st || (sp && tp)) {
        m.st.resize(nOut);
        for (std::size_t i = 0; i < nOut; ++i) {
            const std::size_t f = perCorner ? cornerFace[i] : 0;
            if (st) {
                const std::size_t k = valueIndex(*st, i, f);
                m.st[i] = {st->values[k * 2], st->values[k * 2 + 1]};
            } else {
                m.st[i] = {sp->values[valueIndex(*sp, i, f)], tp->values[valueIndex(*tp, i, f)]};
            }
        }
    }

    // Triangulate each face: convex single loops as fans, everything else through CGAL.
    std::size_t loop = 0, corner = 0;
    std::vector<Vec3> pts;
    std::vector<std::uint32_t> loopSizes, tris, cornerIds;
    bool reported = false;
    for (std::size_t f = 0; f < nloops.size(); ++f) {
        pts.clear(), loopSizes.clear(), tris.clear(), cornerIds.clear();
        for (std::int32_t l = 0; l < nloops[f]; ++l, ++loop) {
            loopSizes.push_back(static_cast<std::uint32_t>(nverts[loop]));
            for (std::int32_t k = 0; k < nverts[loop]; ++k, ++corner) {
                const std::size_t out = perCorner ? corner : static_cast<std::size_t>(verts[corner]);
                cornerIds.push_back(static_cast<std::uint32_t>(out));
                pts.push_back(m.P[out]);
            }
        }
        const std::size_t before = m.tri.size();
        if (loopSizes.size() == 1 && loopSizes[0] >= 3 && convexLoop(pts)) {
            for (std::uint32_t k = 1; k + 1 < loopSizes[0]; ++k)
                m.tri.insert(m.tri.end(), {cornerIds[0], cornerIds[k], cornerIds[k + 1]});
        } else {
            std::string why;
            if (geom::triangulatePolygon(pts, loopSizes, tris, &why)) {
                for (std::uint32_t t : tris) m.tri.push_back(cornerIds[t]);
            } else if (!reported) {
                reported = true;
                diags.report(DiagCode::RenderDegeneratePrimitive, c.range,
                             std::string(c.name()) + ": face " + std::to_string(f) + " not rendered: " + why);
            }
        }
        for (std::size_t t = before; t < m.tri.size(); t += 3) m.face.push_back(static_cast<std::uint32_t>(f));
    }
    addMesh(std::move(m));
}

bool Impl::convexLoop(const std::vector<Vec3>& p) {
    const std::size_t n = p.size();
    if (n == 3) return true;
    Vec3 nrm{};
    for (std::size_t i = 0; i < n; ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % n];
        nrm.x += (a[1] - b[1]) * (a[2] + b[2]);
        nrm.y += (a[2] - b[2]) * (a[0] + b[0]);
        nrm.z += (a[0] - b[0]) * (a[1] + b[1]);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % n];
        const auto& cc = p[(i + 2) % n];
        const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{cc[0] - b[0], cc[1] - b[1], cc[2] - b[2]};
        if (dot(cross(e1, e2), nrm) < 0) return false;
    }
    return true;
}

void Impl::degenerate(const Call& c, const std::string& why) {
    diags.report(DiagCode::RenderDegeneratePrimitive, c.range, std::string(c.name()) + ": " + why + "; skipped");
    ++stats.skipped;
}

void Impl::badCounts(const Call& c, const std::string& why) {
    diags.report(DiagCode::RenderBadCounts, c.range, std::string(c.name()) + ": " + why + "; skipped");
    ++stats.skipped;
}

std::optional<ClassCounts> Impl::admitPrimitive(const Call& c) {
    const PrimitiveContext context{attr.ubasis.step, attr.vbasis.step, colorSamples};
    Findings findings;
    for (std::size_t i = 0; i < c.params.size(); ++i) {
        if (auto f = declarationFinding(c, i)) findings.push_back(std::move(*f));
        else if (auto t = elementTypeFinding(c, i)) findings.push_back(std::move(*t));
    }
    const std::optional<PrimitiveCounts> counts = checkPrimitive(c, context, findings);
    // A rule broken by a parameter other than the position loses that parameter; any other
    // rule broken (the position, the topology, the arguments) skips the primitive.
    const Param* position = positionOf(c).param;
    ignoredParams.assign(c.params.size(), false);
    std::vector<std::vector<DiagnosticNote>> paramRules(c.params.size());
    std::vector<DiagnosticNote> skip;
    for (const Finding& f : findings) {
        if (!f.isError()) continue;
        DiagnosticNote rule{f.range, ruleNote(f.code, f.message)};
        if (f.param && &c.params[*f.param] != position) paramRules[*f.param].push_back(std::move(rule));
        else skip.push_back(std::move(rule));
    }
    for (std::size_t i = 0; i < c.params.size(); ++i) {
        if (paramRules[i].empty()) continue;
        ignoredParams[i] = true;
        diags.report(DiagCode::RenderIgnoredParameter, c.range,
                     std::string(c.name()) + ": parameter \"" + std::string(c.params[i].name) + "\" is ignored",
                     std::move(paramRules[i]));
    }
    if (!skip.empty() || !counts || counts->vertexOnly) {
        if (skip.empty()) return std::nullopt;   // not countable without a rule broken: nothing to render
        const std::string first = skip.front().message.substr(skip.front().message.find("] ") + 2);
        diags.report(DiagCode::RenderBadCounts, c.range, std::string(c.name()) + ": " + first + "; skipped",
                     std::move(skip));
        ++stats.skipped;
        return std::nullopt;
    }
    return counts->counts;
}

bool Impl::fitsPrimitiveBudget(std::uint64_t triangles) const { return triangles <= opt.maxPrimitiveTriangles; }

bool Impl::admitTriangles(const Call& c, std::uint64_t triangles) {
    // One error per budget (at the first primitive over it); the others are counted in the
    // stand-in summary, so a file of a million such primitives does not print a million lines,
    // nor build a million messages: after the first, a primitive over a budget is only counted.
    const auto countedAgain = [&](std::string_view key) {
        const auto it = things.find(key);
        if (it == things.end()) return false;
        ++it->second.count;
        return true;
    };
    constexpr std::string_view kPrimitiveKey = "over the per-primitive triangle budget";
    constexpr std::string_view kFrameKey = "over the frame triangle budget";
    if (!fitsPrimitiveBudget(triangles)) {
        ++stats.skipped;
        if (countedAgain(kPrimitiveKey)) return false;
        const std::string name(c.name());
        note(std::string(kPrimitiveKey), c.range, DiagCode::RenderPrimitiveBudget,
             name + " would be tessellated into " + std::to_string(triangles) +
                 " triangles, over the per-primitive budget of " + std::to_string(opt.maxPrimitiveTriangles) +
                 " (raise it with ribrender --max-primitive-triangles); skipped",
             "");
        return false;
    }
    if (triangles > opt.maxFrameTriangles || frameTriangles > opt.maxFrameTriangles - triangles) {
        ++stats.skipped;
        if (countedAgain(kFrameKey)) return false;
        const std::string name(c.name());
        note(std::string(kFrameKey), c.range, DiagCode::RenderFrameBudget,
             name + " would bring the frame to " + std::to_string(frameTriangles) + " + " +
                 std::to_string(triangles) + " triangles, over the frame budget of " +
                 std::to_string(opt.maxFrameTriangles) +
                 " (raise it with ribrender --max-frame-triangles); this and later primitives over it are skipped",
             "");
        return false;
    }
    frameTriangles += triangles;
    return true;
}

void Impl::addMesh(Mesh&& m) {
    if (m.tri.empty()) return;
    data->meshes.push_back(std::move(m));
    const Mesh& mesh = data->meshes.back();
    const auto gi = static_cast<std::uint32_t>(data->meshes.size() - 1);
    // Grow once per mesh (geometrically, so many small meshes stay linear).
    const std::size_t need = refs.size() + mesh.tri.size() / 3;
    if (need > refs.capacity()) {
        const std::size_t cap = std::max(need, 2 * refs.capacity());
        refs.reserve(cap), rlo.reserve(cap), rhi.reserve(cap);
    }
    for (std::size_t t = 0; t < mesh.tri.size() / 3; ++t) {
        const Vec3& a = mesh.P[mesh.tri[t * 3]];
        const Vec3& b = mesh.P[mesh.tri[t * 3 + 1]];
        const Vec3& cc = mesh.P[mesh.tri[t * 3 + 2]];
        addPrim({gi, static_cast<std::uint32_t>(t)}, vmin(a, vmin(b, cc)), vmax(a, vmax(b, cc)));
    }
    stats.triangles += mesh.tri.size() / 3;
}

// A tessellated parametric grid (object space) -> camera-space mesh with bilinear corner
// colours and st.
void Impl::emitGrid(const Grid& g, const CornerColor& Cs, const CornerColor& Os, const std::array<double, 8>& st) {
    Mesh m;
    m.material = currentMaterial();
    m.twoSided = attr.sides != 1;
    const double det = determinant3(ctm);
    m.flip = (orientationSign() < 0) != (det < 0);   // camera-space P: det < 0 reverses the cross product
    m.P.reserve(g.P.size());
    for (const Vec3& p : g.P) m.P.push_back(xformPoint(p, ctm));
    const bool perVertexColor = Cs.varying || Os.varying || !g.Cs.empty();
    m.constCs = Cs.c[0];
    m.constOs = Os.c[0];
    if (perVertexColor) {
        m.Cs.resize(g.P.size());
        m.Os.resize(g.P.size());
        for (std::size_t i = 0; i < g.P.size(); ++i) {
            m.Cs[i] = g.Cs.empty() ? Cs.at(g.uv[i][0], g.uv[i][1]) : g.Cs[i];
            m.Os[i] = g.Os.empty() ? Os.at(g.uv[i][0], g.uv[i][1]) : g.Os[i];
        }
    }
    m.st.resize(g.P.size());
    for (std::size_t i = 0; i < g.P.size(); ++i) {
        const double u = g.uv[i][0], v = g.uv[i][1];
        m.st[i] = {(st[0] * (1 - u) + st[2] * u) * (1 - v) + (st[4] * (1 - u) + st[6] * u) * v,
                   (st[1] * (1 - u) + st[3] * u) * (1 - v) + (st[5] * (1 - u) + st[7] * u) * v};
    }
    for (int j = 0; j + 1 < g.nv; ++j)
        for (int i = 0; i + 1 < g.nu; ++i) {
            const auto a = static_cast<std::uint32_t>(j * g.nu + i), b = a + 1,
                       d = static_cast<std::uint32_t>((j + 1) * g.nu + i), e = d + 1;
            // Split along the shorter diagonal; skip collapsed triangles (poles, apexes).
            auto push = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
                if (length(cross(m.P[y] - m.P[x], m.P[z] - m.P[x])) > 0) m.tri.insert(m.tri.end(), {x, y, z});
            };
            push(a, b, e);
            push(a, e, d);
        }
    // Smooth shading normals: area-weighted averages of the incident triangles' normals
    // (shared grid vertices make tessellated surfaces shade like the smooth surface).
    m.N.assign(m.P.size(), Vec3{});
    for (std::size_t t = 0; t + 2 < m.tri.size(); t += 3) {
        const Vec3 fn = cross(m.P[m.tri[t + 1]] - m.P[m.tri[t]], m.P[m.tri[t + 2]] - m.P[m.tri[t]]);
        for (int k = 0; k < 3; ++k) m.N[m.tri[t + static_cast<std::size_t>(k)]] += fn;
    }
    for (Vec3& n : m.N) n = normalize(m.flip ? -n : n);
    m.face.assign(m.tri.size() / 3, 0);
    addMesh(std::move(m));
}

// Raster pixels per object-space unit near the given camera-space point (for tessellation
// tolerances).
double Impl::pixelsPerUnit(const Vec3& pc) const {
    const auto sw = cam.effectiveScreenWindow();
    const double sx = cam.xres / std::max(1e-300, static_cast<double>(sw[1] - sw[0]));
    if (cam.projection == ProjectionKind::Orthographic) return sx;
    const double tanHalf = std::tan(std::clamp(cam.fov, 1e-9, 179.9999) * std::numbers::pi / 360.0);
    const double z = std::max(pc.z, std::max(cam.nearClip, 1e-300));
    return sx / (tanHalf * z);
}

double Impl::hullPixelsPerUnit(const std::vector<Vec3>& hull) const {
    if (hull.empty()) return 0;
    Vec3 lo = hull[0], hi = hull[0];
    for (const Vec3& p : hull) lo = vmin(lo, p), hi = vmax(hi, p);
    if (cam.projection == ProjectionKind::Perspective && hi.z < cam.nearClip) return 0;   // behind: invisible
    const Vec3 e = hi - lo;
    // Parts closer than a twentieth of the hull's size are at most that close to the eye;
    // this bounds the density for hulls that straddle the camera plane.
    const double z = std::max({lo.z, cam.nearClip, 0.05 * std::max({e.x, e.y, e.z})});
    return pixelsPerUnit({0, 0, z});
}

double Impl::tolerance() const {
    if (opt.tessellationTolerance > 0) return opt.tessellationTolerance;
    // The knee measured in docs/accuracy.md: the edge error of a 0.25 px tolerance matches the
    // sampling error of the default 2 x 2 PixelSamples.
    return 0.25 * std::sqrt(std::max(attr.shadingRate, 1e-6));
}

// Segments needed for a curve whose control polygon has second differences `d2px` pixels:
// a cubic's chord error is about |P''| / (8 n^2) with |P''| <= 6 |second difference|.
int Impl::segmentsFor(double d2px, int maxSegments) const {
    if (!(d2px > 0)) return 1;
    const double n = std::ceil(std::sqrt(0.75 * d2px / tolerance()));
    return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(maxSegments)));
}

}  // namespace rib::render::detail
