// SPDX-License-Identifier: Apache-2.0
// Smoothing-group normals with OpenMesh: one PolyMesh per group, OpenMesh's vertex normals.
#include "obj_normals.hpp"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace rib::import::detail {

namespace {
struct Traits : OpenMesh::DefaultTraits {
    VertexAttributes(OpenMesh::Attributes::Normal);
    FaceAttributes(OpenMesh::Attributes::Normal);
};
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

// Newell's method: robust for non-planar and concave polygons.
OpenMesh::Vec3f faceNormal(std::span<const float> P, std::span<const std::int32_t> face) {
    OpenMesh::Vec3f n(0, 0, 0);
    for (std::size_t i = 0; i < face.size(); ++i) {
        const float* a = &P[static_cast<std::size_t>(face[i]) * 3];
        const float* b = &P[static_cast<std::size_t>(face[(i + 1) % face.size()]) * 3];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    float l = n.norm();
    return l > 0 ? n / l : n;
}
bool repeatsAVertex(std::span<const std::int32_t> face) {
    if (face.size() <= 16) {   // the usual face: pairwise, no allocation
        for (std::size_t i = 0; i < face.size(); ++i)
            for (std::size_t j = i + 1; j < face.size(); ++j)
                if (face[i] == face[j]) return true;
        return false;
    }
    std::vector<std::int32_t> sorted(face.begin(), face.end());
    std::sort(sorted.begin(), sorted.end());
    return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}
}  // namespace

void smoothingGroupNormals(std::span<const float> P, std::span<const std::int32_t> nverts,
                           std::span<const std::int32_t> verts, std::span<const std::uint32_t> groups,
                           std::vector<float>& cornerNormals) {
    cornerNormals.assign(verts.size() * 3, 0.f);
    std::vector<std::size_t> start(nverts.size());
    std::size_t off = 0;
    for (std::size_t f = 0; f < nverts.size(); ++f) {
        start[f] = off;
        off += static_cast<std::size_t>(nverts[f]);
    }
    auto setCorner = [&](std::size_t corner, const OpenMesh::Vec3f& n) {
        cornerNormals[corner * 3] = n[0];
        cornerNormals[corner * 3 + 1] = n[1];
        cornerNormals[corner * 3 + 2] = n[2];
    };
    std::map<std::uint32_t, std::vector<std::size_t>> byGroup;
    for (std::size_t f = 0; f < nverts.size(); ++f) {
        auto face = verts.subspan(start[f], static_cast<std::size_t>(nverts[f]));
        if (groups[f] == 0) {
            auto n = faceNormal(P, face);
            for (std::size_t c = 0; c < face.size(); ++c) setCorner(start[f] + c, n);
        } else {
            byGroup[groups[f]].push_back(f);
        }
    }
    for (const auto& [group, faces] : byGroup) {
        (void)group;
        Mesh mesh;
        std::unordered_map<std::int32_t, Mesh::VertexHandle> handles;
        std::vector<Mesh::FaceHandle> fh(faces.size());
        for (std::size_t k = 0; k < faces.size(); ++k) {
            std::size_t f = faces[k];
            auto face = verts.subspan(start[f], static_cast<std::size_t>(nverts[f]));
            // A face that names one vertex twice (f 2 2 5) is never given to OpenMesh: its
            // add_face does not refuse it but fails an assertion (an abort in Debian's
            // build) relinking the loop edge. Its corners keep the face normal below.
            if (repeatsAVertex(face)) continue;
            std::vector<Mesh::VertexHandle> vh;
            for (auto v : face) {
                auto it = handles.find(v);
                if (it == handles.end()) {
                    const float* p = &P[static_cast<std::size_t>(v) * 3];
                    it = handles.emplace(v, mesh.add_vertex(Mesh::Point(p[0], p[1], p[2]))).first;
                }
                vh.push_back(it->second);
            }
            // add_face refuses faces that would make the mesh non-manifold; those corners
            // keep the face normal below.
            fh[k] = mesh.add_face(vh);
        }
        mesh.update_face_normals();
        mesh.update_vertex_normals();
        for (std::size_t k = 0; k < faces.size(); ++k) {
            std::size_t f = faces[k];
            auto face = verts.subspan(start[f], static_cast<std::size_t>(nverts[f]));
            if (!fh[k].is_valid()) {
                auto n = faceNormal(P, face);
                for (std::size_t c = 0; c < face.size(); ++c) setCorner(start[f] + c, n);
                continue;
            }
            for (std::size_t c = 0; c < face.size(); ++c) {
                auto n = mesh.normal(handles[face[c]]);
                float l = n.norm();
                setCorner(start[f] + c, l > 0 ? OpenMesh::Vec3f(n / l) : faceNormal(P, face));
            }
        }
    }
}

}  // namespace rib::import::detail
