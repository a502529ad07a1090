// SPDX-License-Identifier: Apache-2.0
// Binned SAH BVH construction (16 bins per axis, leaves of up to 4 primitives), collapsed
// into the 4-wide float-box tree the renderer traverses.
#include "bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "scene_data.hpp"

namespace rib::render::detail {
namespace {

// The binary tree of the build: inner nodes have their left child next, right at `first`.
struct BvhNode {
    Vec3 lo, hi;
    std::uint32_t first = 0;   ///< leaf: first primitive; inner: right child (left is next)
    std::uint32_t count = 0;   ///< 0 for inner nodes
};

constexpr int kBins = 16;
constexpr std::uint32_t kMaxLeaf = 4;

double area(const Vec3& lo, const Vec3& hi) {
    const Vec3 e = hi - lo;
    if (!(e.x >= 0)) return 0;
    return 2 * (e.x * e.y + e.y * e.z + e.z * e.x);
}

struct Builder {
    std::vector<PrimRef>& refs;
    const std::vector<Vec3>& plo;
    const std::vector<Vec3>& phi;
    std::vector<std::uint32_t> order;   // primitive ids, partitioned in place
    std::vector<Vec3> centre;
    std::vector<BvhNode>& nodes;

    std::uint32_t build(std::uint32_t begin, std::uint32_t end, int depth) {
        const auto nodeIndex = static_cast<std::uint32_t>(nodes.size());
        nodes.emplace_back();
        Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity()};
        Vec3 hi = -lo;
        Vec3 clo = lo, chi = hi;
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::uint32_t p = order[i];
            lo = vmin(lo, plo[p]);
            hi = vmax(hi, phi[p]);
            clo = vmin(clo, centre[p]);
            chi = vmax(chi, centre[p]);
        }
        nodes[nodeIndex].lo = lo;
        nodes[nodeIndex].hi = hi;
        const std::uint32_t n = end - begin;
        auto makeLeaf = [&] {
            nodes[nodeIndex].first = begin;
            nodes[nodeIndex].count = n;
            return nodeIndex;
        };
        if (n <= kMaxLeaf || depth > 60) return makeLeaf();

        // Best split over the three axes, binned by centroid in one pass over the primitives.
        int bestAxis = -1, bestBin = 0;
        double bestCost = std::numeric_limits<double>::infinity();
        const double inf = std::numeric_limits<double>::infinity();
        std::array<std::array<Vec3, kBins>, 3> blo, bhi;
        std::array<std::array<std::uint32_t, kBins>, 3> bcount{};
        double scale[3];
        for (int axis = 0; axis < 3; ++axis) {
            blo[static_cast<std::size_t>(axis)].fill(Vec3{inf, inf, inf});
            bhi[static_cast<std::size_t>(axis)].fill(Vec3{-inf, -inf, -inf});
            const double extent = chi[axis] - clo[axis];
            scale[axis] = extent > 0 ? kBins / extent : 0;
        }
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::uint32_t p = order[i];
            for (int axis = 0; axis < 3; ++axis) {
                const auto a = static_cast<std::size_t>(axis);
                const auto b = static_cast<std::size_t>(std::clamp(static_cast<int>((centre[p][axis] - clo[axis]) * scale[axis]), 0, kBins - 1));
                ++bcount[a][b];
                blo[a][b] = vmin(blo[a][b], plo[p]);
                bhi[a][b] = vmax(bhi[a][b], phi[p]);
            }
        }
        for (int axis = 0; axis < 3; ++axis) {
            if (!(scale[axis] > 0)) continue;
            const auto a = static_cast<std::size_t>(axis);
            // Sweep from the right, then evaluate each split from the left.
            std::array<double, kBins> rightArea{};
            std::array<std::uint32_t, kBins> rightCount{};
            Vec3 rlo{inf, inf, inf}, rhi{-inf, -inf, -inf};
            std::uint32_t rc = 0;
            for (int b = kBins - 1; b > 0; --b) {
                const auto bb = static_cast<std::size_t>(b);
                rlo = vmin(rlo, blo[a][bb]);
                rhi = vmax(rhi, bhi[a][bb]);
                rc += bcount[a][bb];
                rightArea[bb] = area(rlo, rhi);
                rightCount[bb] = rc;
            }
            Vec3 llo{inf, inf, inf}, lhi{-inf, -inf, -inf};
            std::uint32_t lc = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                const auto bb = static_cast<std::size_t>(b);
                llo = vmin(llo, blo[a][bb]);
                lhi = vmax(lhi, bhi[a][bb]);
                lc += bcount[a][bb];
                const std::uint32_t rcount = rightCount[bb + 1];
                if (lc == 0 || rcount == 0) continue;
                const double cost = area(llo, lhi) * lc + rightArea[bb + 1] * rcount;
                if (cost < bestCost) bestCost = cost, bestAxis = axis, bestBin = b;
            }
        }
        const double leafCost = area(lo, hi) * n;
        std::uint32_t mid = begin;
        if (bestAxis >= 0 && (bestCost < leafCost || n > 16)) {
            const double s = scale[bestAxis];
            auto it = std::partition(order.begin() + begin, order.begin() + end, [&](std::uint32_t p) {
                int b = static_cast<int>((centre[p][bestAxis] - clo[bestAxis]) * s);
                return std::clamp(b, 0, kBins - 1) <= bestBin;
            });
            mid = static_cast<std::uint32_t>(it - order.begin());
        }
        if (mid == begin || mid == end) {
            if (n <= 16 || bestAxis < 0) {
                if (n <= 64) return makeLeaf();
            }
            // Coincident centroids: split in the middle of the list.
            mid = begin + n / 2;
        }
        build(begin, mid, depth + 1);
        const std::uint32_t right = build(mid, end, depth + 1);
        nodes[nodeIndex].first = right;
        nodes[nodeIndex].count = 0;
        return nodeIndex;
    }
};

// Float bounds that contain the double ones: round down / up when the conversion did not.
float floatDown(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}
float floatUp(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

double nodeArea(const BvhNode& n) { return area(n.lo, n.hi); }

// Collapses the binary tree into 4-wide nodes (each wide node takes up to four descendants,
// opening the largest inner one first) and copies each leaf's primitives into blocks, in
// depth-first order so that a subtree's nodes and triangles lie together.
struct Collapser {
    const std::vector<BvhNode>& bin;
    const std::vector<PrimRef>& prims;
    const std::vector<Mesh>& meshes;
    std::vector<WideNode>& wide;
    std::vector<TriBlock>& blocks;

    std::uint32_t leafBlocks(const BvhNode& leaf) {
        const auto first = static_cast<std::uint32_t>(blocks.size());
        for (std::uint32_t i = 0; i < leaf.count; i += TriBlock::kLanes) {
            TriBlock& b = blocks.emplace_back();   // value-initialised: zero vertices
            for (int lane = 0; lane < TriBlock::kLanes; ++lane) {
                const std::uint32_t p = leaf.first + i + static_cast<std::uint32_t>(lane);
                const auto l = static_cast<std::size_t>(lane);
                if (i + static_cast<std::uint32_t>(lane) >= leaf.count) {
                    b.prim[l] = TriBlock::kNoPrim;
                    continue;
                }
                b.prim[l] = p;
                const PrimRef& ref = prims[p];
                if (ref.geom == PrimRef::kQuadricGeom) {
                    b.quadrics |= 1u << lane;
                    continue;
                }
                b.triangles |= 1u << lane;
                const Mesh& m = meshes[ref.geom];
                for (int k = 0; k < 3; ++k) {
                    const Vec3& P = m.P[m.tri[std::size_t{ref.index} * 3 + static_cast<std::size_t>(k)]];
                    b.v[k][0][l] = P.x;
                    b.v[k][1][l] = P.y;
                    b.v[k][2][l] = P.z;
                }
            }
        }
        return first;
    }

    void setSlot(std::uint32_t w, int slot, std::uint32_t b) {
        const BvhNode& n = bin[b];
        for (int a = 0; a < 3; ++a) {
            wide[w].lo[a][slot] = floatDown(n.lo[a]);
            wide[w].hi[a][slot] = floatUp(n.hi[a]);
        }
        if (n.count > 0) {
            const std::uint32_t first = leafBlocks(n);
            wide[w].child[slot] = first;
            wide[w].blocks[slot] = static_cast<std::uint32_t>(blocks.size()) - first;
        } else {
            const std::uint32_t c = collapse(b);
            wide[w].child[slot] = c;
            wide[w].blocks[slot] = 0;
        }
    }

    // b: a binary node; returns the wide node made from it (a leaf becomes a one-child node).
    std::uint32_t collapse(std::uint32_t b) {
        std::array<std::uint32_t, 4> kids{};
        int nk = 0;
        if (bin[b].count > 0) {
            kids[nk++] = b;
        } else {
            kids[nk++] = b + 1;
            kids[nk++] = bin[b].first;
            while (nk < 4) {
                int open = -1;
                double best = -1;
                for (int i = 0; i < nk; ++i) {
                    const BvhNode& k = bin[kids[static_cast<std::size_t>(i)]];
                    if (k.count == 0 && nodeArea(k) > best) best = nodeArea(k), open = i;
                }
                if (open < 0) break;
                const std::uint32_t o = kids[static_cast<std::size_t>(open)];
                kids[static_cast<std::size_t>(open)] = o + 1;
                kids[static_cast<std::size_t>(nk++)] = bin[o].first;
            }
        }
        const auto w = static_cast<std::uint32_t>(wide.size());
        WideNode empty{};
        const float inf = std::numeric_limits<float>::infinity();
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < 4; ++i) empty.lo[a][i] = inf, empty.hi[a][i] = -inf;
        for (int i = 0; i < 4; ++i) empty.child[i] = WideNode::kEmpty, empty.blocks[i] = 0;
        wide.push_back(empty);
        for (int i = 0; i < nk; ++i) setSlot(w, i, kids[static_cast<std::size_t>(i)]);
        return w;
    }
};

}  // namespace

void Bvh::build(std::vector<PrimRef> refs, std::vector<Vec3> plo, std::vector<Vec3> phi, const std::vector<Mesh>& meshes) {
    nodes.clear();
    blocks.clear();
    prims.clear();
    if (refs.empty()) return;
    // Pad every box by a relative epsilon so rounding in the slab test never culls a hit
    // (in place: the bounds are taken by value, usually moved in).
    for (std::size_t i = 0; i < plo.size(); ++i) {
        const Vec3 lo = plo[i], hi = phi[i];
        const Vec3 e = hi - lo;
        const double pad = 1e-9 * std::max({std::fabs(e.x), std::fabs(e.y), std::fabs(e.z)}) ;
        Vec3 padv{pad + 1e-12 * std::fabs(lo.x), pad + 1e-12 * std::fabs(lo.y), pad + 1e-12 * std::fabs(lo.z)};
        Vec3 padh{pad + 1e-12 * std::fabs(hi.x), pad + 1e-12 * std::fabs(hi.y), pad + 1e-12 * std::fabs(hi.z)};
        plo[i] = lo - padv;
        phi[i] = hi + padh;
    }
    std::vector<BvhNode> bin;
    std::vector<std::uint32_t> order(refs.size());
    std::vector<Vec3> centre(refs.size());
    for (std::uint32_t i = 0; i < refs.size(); ++i) {
        order[i] = i;
        centre[i] = (plo[i] + phi[i]) * 0.5;
    }
    Builder b{refs, plo, phi, std::move(order), std::move(centre), bin};
    bin.reserve(refs.size() * 2);
    b.build(0, static_cast<std::uint32_t>(refs.size()), 0);
    prims.resize(refs.size());
    for (std::size_t i = 0; i < refs.size(); ++i) prims[i] = refs[b.order[i]];
    // Exact block count (a leaf takes ceil(count / 4)); nodes: at most one per inner node.
    std::size_t nblocks = 0, inner = 0;
    for (const BvhNode& n : bin) {
        nblocks += (n.count + TriBlock::kLanes - 1) / TriBlock::kLanes;
        inner += n.count == 0 ? 1 : 0;
    }
    nodes.reserve(std::max<std::size_t>(inner, 1));
    blocks.reserve(nblocks);
    Collapser c{bin, prims, meshes, nodes, blocks};
    c.collapse(0);
}

}  // namespace rib::render::detail
