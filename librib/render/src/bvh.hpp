// SPDX-License-Identifier: Apache-2.0
// Bounding volume hierarchy over primitive references (private): built as a binary binned
// SAH tree, stored as a 4-wide tree of float boxes with each leaf's triangles copied next
// to each other in traversal order.
#pragma once

#include <cstdint>
#include <vector>

#include "math.hpp"

namespace rib::render::detail {

struct Mesh;

/// One primitive: a triangle of a mesh (geom < kQuadricGeom) or a quadric.
struct PrimRef {
    static constexpr std::uint32_t kQuadricGeom = 0xFFFFFFFFu;
    std::uint32_t geom = 0;
    std::uint32_t index = 0;
};

/// Four children's boxes as floats rounded outward (so a box never shrinks), structure of
/// arrays so that one ray is tested against the four at once.
struct alignas(64) WideNode {
    static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
    float lo[3][4];               ///< [axis][child]; an empty slot has lo = +inf, hi = -inf
    float hi[3][4];
    std::uint32_t child[4];       ///< inner: node index; leaf: first block; kEmpty: no child
    std::uint32_t blocks[4];      ///< 0: inner node; > 0: leaf of this many blocks
};

/// Up to four primitives of one leaf. Triangles' vertices are copied here, [vertex][axis]
/// [lane], so the kernel reads them without going through the mesh's index array. Lanes
/// that are quadrics or padding hold zero vertices, a degenerate triangle the kernel
/// rejects exactly (its determinant is 0).
struct alignas(64) TriBlock {
    static constexpr int kLanes = 4;
    static constexpr std::uint32_t kNoPrim = 0xFFFFFFFFu;
    double v[3][3][kLanes];
    std::uint32_t prim[kLanes];   ///< position in Bvh::prims (the tie-break order), or kNoPrim
    std::uint32_t triangles = 0;  ///< bit per lane: a triangle
    std::uint32_t quadrics = 0;   ///< bit per lane: a quadric
};

struct Bvh {
    std::vector<WideNode> nodes;     ///< nodes[0] is the root (when prims is not empty)
    std::vector<TriBlock> blocks;
    std::vector<PrimRef> prims;      ///< in leaf order; a position here breaks ties between equal hits
    /// Builds from primitive bounds (lo/hi per primitive); `refs` is reordered into prims.
    /// Triangles' vertices are read from `meshes`.
    void build(std::vector<PrimRef> refs, std::vector<Vec3> lo, std::vector<Vec3> hi, const std::vector<Mesh>& meshes);
};

}  // namespace rib::render::detail
