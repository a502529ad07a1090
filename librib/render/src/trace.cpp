// SPDX-License-Identifier: Apache-2.0
// Closest-hit traversal: 4-wide float boxes tested in double, nearer children first, a
// leaf's triangles through the watertight double kernel two lanes at a time.
#include "trace.hpp"

#include <cmath>
#include <cstring>

#include "scene_data.hpp"
#include "triangle.hpp"

namespace rib::render::detail {
namespace {

// Two doubles: one SSE2 register on x86-64, two lanes of NEON on arm64 (GCC and Clang
// vector extensions; no intrinsics, no new dependency).
typedef double D2 __attribute__((vector_size(16)));
using M2 = decltype(D2{} < D2{});

inline D2 load2(const double* p) {
    D2 r;
    std::memcpy(&r, p, sizeof r);
    return r;
}
inline D2 widen2(const float* p) { return D2{static_cast<double>(p[0]), static_cast<double>(p[1])}; }
inline D2 splat(double x) { return D2{x, x}; }

struct StackEntry {
    std::uint32_t ref;      ///< node index, or first block of a leaf
    std::uint32_t blocks;   ///< 0: inner node
    double entry;           ///< where the ray enters the box: skipped once a hit is nearer
};
// The builder stops splitting at depth 61, so a path has at most 62 wide nodes; each leaves
// at most 3 entries behind on the stack, plus the 4 of the last one.
constexpr int kStack = 3 * 62 + 4;

}  // namespace

bool closestHit(const SceneData& s, const Vec3& o, const Vec3& d, double tmin, double tmax, Hit& hit) {
    const Bvh& bvh = s.bvh;
    if (bvh.nodes.empty()) return false;
    const double org[3] = {o.x, o.y, o.z};
    const double inv[3] = {1.0 / d.x, 1.0 / d.y, 1.0 / d.z};
    // The slab the ray enters first on each axis: hi when it runs towards -axis. A zero
    // component gives an infinite inverse whose sign picks the slab; 0 * inf (origin on a
    // slab plane) is NaN, and the max/min below keep the old bound for NaN, never culling.
    bool nearHi[3];
    for (int a = 0; a < 3; ++a) nearHi[a] = std::signbit(inv[a]);
    TriRay tr;
    tr.setup(d);
    const double okx = org[tr.kx], oky = org[tr.ky], okz = org[tr.kz];
    const D2 zero = splat(0), vtmin = splat(tmin);

    double best = tmax, bestU = 0, bestV = 0;
    std::uint32_t bestPos = 0;   // with best == tmax, "pos < bestPos" never holds: tmax is open
    Vec3 bestPo;
    bool found = false;
    // Equal distances go to the earlier primitive in bvh.prims, whatever the visiting order.
    auto better = [&](double t, std::uint32_t pos) { return t < best || (t == best && pos < bestPos); };

    StackEntry stack[kStack];
    int sp = 0;
    stack[sp++] = {0, 0, tmin};
    while (sp > 0) {
        const StackEntry e = stack[--sp];
        if (e.entry > best) continue;
        if (e.blocks == 0) {
            const WideNode& n = bvh.nodes[e.ref];
            double entry[4];
            M2 inside[2];
            const D2 vbest = splat(best);
            for (int h = 0; h < 4; h += 2) {
                D2 tn = vtmin, tf = vbest;
                for (int a = 0; a < 3; ++a) {
                    const float* np = nearHi[a] ? n.hi[a] : n.lo[a];
                    const float* fp = nearHi[a] ? n.lo[a] : n.hi[a];
                    const D2 t0 = (widen2(np + h) - org[a]) * inv[a];
                    const D2 t1 = (widen2(fp + h) - org[a]) * inv[a];
                    tn = t0 > tn ? t0 : tn;
                    tf = t1 < tf ? t1 : tf;
                }
                inside[h / 2] = tn <= tf;
                entry[h] = tn[0];
                entry[h + 1] = tn[1];
            }
            // Children the ray enters, farthest first, so the nearest is popped next.
            StackEntry kids[4];
            int nk = 0;
            for (int i = 0; i < 4; ++i) {
                if (!inside[i / 2][i % 2] || n.child[i] == WideNode::kEmpty) continue;
                const StackEntry k{n.child[i], n.blocks[i], entry[i]};
                int j = nk++;
                while (j > 0 && kids[j - 1].entry < k.entry) {
                    kids[j] = kids[j - 1];
                    --j;
                }
                kids[j] = k;
            }
            // The tree is far larger than the caches: start loading what will be popped.
            for (int i = 0; i < nk; ++i) {
                const StackEntry& k = kids[i];
                const char* p = k.blocks == 0 ? reinterpret_cast<const char*>(&bvh.nodes[k.ref])
                                              : reinterpret_cast<const char*>(&bvh.blocks[k.ref]);
                __builtin_prefetch(p);
                __builtin_prefetch(p + 64);
                if (k.blocks != 0) {
                    __builtin_prefetch(p + 128);
                    __builtin_prefetch(p + 192);
                    __builtin_prefetch(p + 256);
                }
                stack[sp++] = k;
            }
            continue;
        }
        for (std::uint32_t bi = e.ref; bi < e.ref + e.blocks; ++bi) {
            const TriBlock& b = bvh.blocks[bi];
            // The watertight kernel of triangle.hpp, the same operations in the same order
            // per lane (so the same bits), two triangles at a time.
            for (int h = 0; h < TriBlock::kLanes; h += 2) {
                if (((b.triangles >> h) & 3u) == 0) continue;
                const D2 Ax = load2(&b.v[0][tr.kx][h]) - okx, Ay = load2(&b.v[0][tr.ky][h]) - oky,
                         Az = load2(&b.v[0][tr.kz][h]) - okz;
                const D2 Bx = load2(&b.v[1][tr.kx][h]) - okx, By = load2(&b.v[1][tr.ky][h]) - oky,
                         Bz = load2(&b.v[1][tr.kz][h]) - okz;
                const D2 Cx = load2(&b.v[2][tr.kx][h]) - okx, Cy = load2(&b.v[2][tr.ky][h]) - oky,
                         Cz = load2(&b.v[2][tr.kz][h]) - okz;
                const D2 ax = Ax - tr.sx * Az, ay = Ay - tr.sy * Az;
                const D2 bx = Bx - tr.sx * Bz, by = By - tr.sy * Bz;
                const D2 cx = Cx - tr.sx * Cz, cy = Cy - tr.sy * Cz;
                const D2 U = cx * by - cy * bx, V = ax * cy - ay * cx, W = bx * ay - by * ax;
                const M2 mixed = ((U < zero) | (V < zero) | (W < zero)) & ((U > zero) | (V > zero) | (W > zero));
                const D2 det = U + V + W;
                // det - det == 0 is isfinite(det).
                M2 ok = ~mixed & (det != zero) & (det - det == zero);
                if (!(ok[0] | ok[1])) continue;
                const D2 T = U * (tr.sz * Az) + V * (tr.sz * Bz) + W * (tr.sz * Cz);
                const D2 tt = T / det;
                // tt <= best lets a tie reach the index rule.
                ok &= (tt > vtmin) & (tt <= splat(best));
                for (int l = 0; l < 2; ++l) {
                    if (!ok[l] || !((b.triangles >> (h + l)) & 1u)) continue;
                    const std::uint32_t pos = b.prim[h + l];
                    if (!better(tt[l], pos)) continue;
                    best = tt[l];
                    bestPos = pos;
                    bestU = V[l] / det[l];
                    bestV = W[l] / det[l];
                    bestPo = Vec3{};
                    found = true;
                }
            }
            if (b.quadrics == 0) continue;
            for (int l = 0; l < TriBlock::kLanes; ++l) {
                if (!((b.quadrics >> l) & 1u)) continue;
                const std::uint32_t pos = b.prim[l];
                double t = 0, u = 0, v = 0;
                Vec3 po;
                // The caller's (tmin, tmax), not the closest hit so far: the torus's root
                // bracketing depends on the interval, and the result must not depend on order.
                if (!intersectQuadric(s.quadrics[bvh.prims[pos].index], o, d, tmin, tmax, t, u, v, &po)) continue;
                if (!better(t, pos)) continue;
                best = t;
                bestPos = pos;
                bestU = u;
                bestV = v;
                bestPo = po;
                found = true;
            }
        }
    }
    if (!found) return false;
    hit = {best, bvh.prims[bestPos], bestU, bestV, bestPo};
    return true;
}

}  // namespace rib::render::detail
