// SPDX-License-Identifier: Apache-2.0
// Closest-hit ray traversal of the scene's BVH (private; the Embree benchmark calls it too).
#pragma once

#include "bvh.hpp"
#include "math.hpp"

namespace rib::render::detail {

struct SceneData;

struct Hit {
    double t = 0;
    PrimRef ref;
    double u = 0, v = 0;   ///< quadric (u, v), or barycentrics of vertices 1 and 2
    Vec3 po;               ///< quadric: object-space hit point
};

/// Nearest hit of o + t d with t in (tmin, tmax). Triangles use the watertight double
/// kernel (triangle.hpp), quadrics intersectQuadric with the caller's (tmin, tmax). Equal
/// distances go to the primitive first in Bvh::prims, so the result does not depend on the
/// order the tree is walked in.
bool closestHit(const SceneData& s, const Vec3& o, const Vec3& d, double tmin, double tmax, Hit& hit);

}  // namespace rib::render::detail
