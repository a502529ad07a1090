// SPDX-License-Identifier: Apache-2.0
// Polygon triangulation (librib::geom; CGAL lives only in its .cpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rib/model/matrix.hpp"

namespace rib::geom {

/// Triangulates one planar polygon with holes: `loopSizes` splits `points` into loops, the
/// first the outer boundary, the rest holes (GeneralPolygon's convention). Non-convex loops
/// are handled with CGAL's constrained Delaunay triangulation in the polygon's best-fit
/// plane. Appends index triples (into `points`) to `triangles`, wound like the outer loop.
/// Returns false (and a reason) for degenerate input (fewer than 3 distinct points, zero
/// area, non-finite coordinates); never throws.
bool triangulatePolygon(std::span<const Vec3> points, std::span<const std::uint32_t> loopSizes,
                        std::vector<std::uint32_t>& triangles, std::string* why = nullptr);

}  // namespace rib::geom
