// SPDX-License-Identifier: Apache-2.0
// The source scene as the render verification sees it, read independently of the importer
// (tinygltf / tinyobjloader + glm directly), projected and rasterised in the test.
//
// What is independent and what is not:
//  - geometry, hierarchy, morph targets, skins, materials' base colour, vertex colours and
//    sidedness come from the source file through these readers, with the glTF 2.0 / OBJ
//    rules written out here (glTF §3.6.2 accessors incl. sparse and normalized integers,
//    §3.7.2.1 primitive modes, §3.7.3.3 skinning with the joints' current transforms);
//  - the camera is the source's camera when the file has one (glm perspective / ortho on
//    glTF's right-handed, -Z-looking camera). A file without a camera (every OBJ, most glTF)
//    is projected through the camera the converter WROTE (Projection, ScreenWindow, Scale,
//    ConcatTransform), interpreted here with RenderMan's rules (left-handed camera space,
//    x/z and y/z over tan(fov/2), ScreenWindow to raster); that camera is separately checked
//    against the documented framing rule (45 degrees, axis-aligned, every source vertex in
//    the image).
#pragma once

#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "corpus.hpp"
#include "reference_gltf.hpp"
#include "rib/handler.hpp"

namespace rib::test::ref {

struct Corner {
    glm::dvec3 p;
    glm::dvec3 color{1, 1, 1};
};

/// One face (a triangle for glTF, any polygon for OBJ) with what the renderer must show.
struct Face {
    std::vector<Corner> corners;
    double alpha = 1;
    bool twoSided = true;
    bool mirrored = false;   ///< the placing transform has a negative determinant
    int region = 0;          ///< primitive instance id: colours are compared inside a region
};

struct Scene {
    std::vector<Face> faces;
    std::vector<std::array<glm::dvec3, 2>> segments;   ///< lines (rendered sub-pixel thin)
    std::vector<glm::dvec3> points;
    /// Vertices not used by any element (OBJ frames the bound of every `v`).
    std::vector<glm::dvec3> unused;
    bool empty() const { return faces.empty() && segments.empty() && points.empty(); }
};

// ---- glTF ---------------------------------------------------------------------------

/// Elements of any accessor as doubles (glTF 2.0 §3.6.2: strided views, normalized integer
/// formulas of §3.11, missing bufferView = zeros, sparse substitution).
inline std::vector<double> readAccessor(const tinygltf::Model& m, int index, int& comps) {
    const auto& a = m.accessors.at(static_cast<std::size_t>(index));
    comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    int csize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    auto component = [&](const unsigned char* p, int ctype, bool normalized) -> double {
        switch (ctype) {
        case 5120: { std::int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
        case 5121: { std::uint8_t v; std::memcpy(&v, p, 1); return normalized ? v / 255.0 : v; }
        case 5122: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
        case 5123: { std::uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
        case 5125: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
        case 5126: { float v; std::memcpy(&v, p, 4); return v; }
        default: return 0;
        }
    };
    std::size_t n = static_cast<std::size_t>(comps);
    std::vector<double> out(a.count * n, 0.0);
    if (a.bufferView >= 0) {
        const auto& bv = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
        const unsigned char* base = m.buffers.at(static_cast<std::size_t>(bv.buffer)).data.data() + bv.byteOffset + a.byteOffset;
        std::size_t stride = bv.byteStride ? bv.byteStride : static_cast<std::size_t>(csize) * n;
        for (std::size_t i = 0; i < a.count; ++i)
            for (std::size_t c = 0; c < n; ++c)
                out[i * n + c] = component(base + i * stride + c * static_cast<std::size_t>(csize), a.componentType, a.normalized);
    }
    if (a.sparse.isSparse) {
        const auto& ibv = m.bufferViews.at(static_cast<std::size_t>(a.sparse.indices.bufferView));
        const auto& vbv = m.bufferViews.at(static_cast<std::size_t>(a.sparse.values.bufferView));
        const unsigned char* ib = m.buffers.at(static_cast<std::size_t>(ibv.buffer)).data.data() + ibv.byteOffset + a.sparse.indices.byteOffset;
        const unsigned char* vb = m.buffers.at(static_cast<std::size_t>(vbv.buffer)).data.data() + vbv.byteOffset + a.sparse.values.byteOffset;
        int isize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.sparse.indices.componentType));
        for (int k = 0; k < a.sparse.count; ++k) {
            auto target = static_cast<std::size_t>(component(ib + k * isize, a.sparse.indices.componentType, false));
            for (std::size_t c = 0; c < n; ++c)
                out[target * n + c] = component(vb + (static_cast<std::size_t>(k) * n + c) * static_cast<std::size_t>(csize),
                                                a.componentType, a.normalized);
        }
    }
    return out;
}

/// The scene the importer converts first: the first scene, or the roots of the node forest
/// when the file has no scene.
inline std::vector<NodeUse> firstSceneNodes(const tinygltf::Model& m) {
    std::vector<int> roots;
    if (!m.scenes.empty()) {
        roots = m.scenes.front().nodes;
    } else {
        std::vector<char> child(m.nodes.size(), 0);
        for (const auto& n : m.nodes)
            for (int c : n.children) child[static_cast<std::size_t>(c)] = 1;
        for (std::size_t i = 0; i < m.nodes.size(); ++i)
            if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    return nodesFrom(m, roots);
}

/// World matrices of every node (for skin joints, which may sit outside the scene's tree).
inline std::vector<glm::dmat4> allWorldMatrices(const tinygltf::Model& m) {
    std::vector<int> parent(m.nodes.size(), -1);
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
        for (int c : m.nodes[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    std::vector<glm::dmat4> world(m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
        glm::dmat4 w = localMatrix(m.nodes[i]);
        for (int p = parent[i]; p >= 0; p = parent[static_cast<std::size_t>(p)])
            w = localMatrix(m.nodes[static_cast<std::size_t>(p)]) * w;
        world[i] = w;
    }
    return world;
}

inline Scene fromGltf(const tinygltf::Model& m) {
    Scene s;
    auto worlds = allWorldMatrices(m);
    int region = 0;
    for (const auto& u : firstSceneNodes(m)) {
        const auto& n = m.nodes[static_cast<std::size_t>(u.node)];
        if (n.mesh < 0) continue;
        const auto& mesh = m.meshes[static_cast<std::size_t>(n.mesh)];
        const std::vector<double>& weights = n.weights.empty() ? mesh.weights : n.weights;
        for (const auto& p : mesh.primitives) {
            ++region;
            int comps = 0;
            auto pos = readAccessor(m, p.attributes.at("POSITION"), comps);
            std::size_t nv = pos.size() / 3;
            for (std::size_t t = 0; t < p.targets.size() && t < weights.size(); ++t) {
                auto it = p.targets[t].find("POSITION");
                if (it == p.targets[t].end() || weights[t] == 0) continue;
                int dc = 0;
                auto d = readAccessor(m, it->second, dc);
                for (std::size_t i = 0; i < pos.size(); ++i) pos[i] += weights[t] * d[i];
            }
            std::vector<glm::dvec3> world(nv);
            bool mirrored = glm::determinant(glm::dmat3(u.world)) < 0;
            if (n.skin >= 0) {
                // glTF §3.7.3.3: the node's own transform is ignored; each vertex is moved by
                // the weighted joint matrices jointWorld * inverseBindMatrix.
                const auto& skin = m.skins[static_cast<std::size_t>(n.skin)];
                std::vector<glm::dmat4> jm(skin.joints.size(), glm::dmat4(1.0));
                std::vector<double> ibm;
                int ic = 0;
                if (skin.inverseBindMatrices >= 0) ibm = readAccessor(m, skin.inverseBindMatrices, ic);
                for (std::size_t j = 0; j < skin.joints.size(); ++j) {
                    glm::dmat4 inv(1.0);
                    if (!ibm.empty()) inv = glm::make_mat4(&ibm[j * 16]);
                    jm[j] = worlds[static_cast<std::size_t>(skin.joints[j])] * inv;
                }
                int jc = 0, wc = 0;
                auto joints = readAccessor(m, p.attributes.at("JOINTS_0"), jc);
                auto wts = readAccessor(m, p.attributes.at("WEIGHTS_0"), wc);
                for (std::size_t i = 0; i < nv; ++i) {
                    glm::dmat4 sk(0.0);
                    for (int k = 0; k < 4; ++k)
                        sk += wts[i * 4 + static_cast<std::size_t>(k)] * jm[static_cast<std::size_t>(joints[i * 4 + static_cast<std::size_t>(k)])];
                    world[i] = glm::dvec3(sk * glm::dvec4(pos[i * 3], pos[i * 3 + 1], pos[i * 3 + 2], 1.0));
                    if (i == 0) mirrored = glm::determinant(glm::dmat3(sk)) < 0;
                }
            } else {
                for (std::size_t i = 0; i < nv; ++i)
                    world[i] = glm::dvec3(u.world * glm::dvec4(pos[i * 3], pos[i * 3 + 1], pos[i * 3 + 2], 1.0));
            }
            glm::dvec3 base(1, 1, 1);
            double alpha = 1;
            bool twoSided = false;
            if (p.material >= 0) {
                const auto& mat = m.materials[static_cast<std::size_t>(p.material)];
                const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
                base = {f[0], f[1], f[2]};
                if (mat.alphaMode == "BLEND") alpha = f[3];
                twoSided = mat.doubleSided;
            }
            std::vector<glm::dvec3> colors(nv, base);
            if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
                int cc = 0;
                auto c = readAccessor(m, it->second, cc);
                for (std::size_t i = 0; i < nv; ++i)
                    colors[i] = base * glm::dvec3(c[i * static_cast<std::size_t>(cc)], c[i * static_cast<std::size_t>(cc) + 1],
                                                  c[i * static_cast<std::size_t>(cc) + 2]);
            }
            int mode = p.mode < 0 ? 4 : p.mode;
            std::vector<std::uint32_t> idx;
            if (p.indices >= 0) {
                int icomp = 0;
                for (double v : readAccessor(m, p.indices, icomp)) idx.push_back(static_cast<std::uint32_t>(v));
            } else {
                for (std::size_t i = 0; i < nv; ++i) idx.push_back(static_cast<std::uint32_t>(i));
            }
            if (mode >= 4) {
                for (const auto& t : triangles(m, p)) {
                    Face f;
                    for (auto k : t) f.corners.push_back({world[k], colors[k]});
                    f.alpha = alpha;
                    f.twoSided = twoSided;
                    f.mirrored = mirrored;
                    f.region = region;
                    s.faces.push_back(std::move(f));
                }
            } else if (mode == 0) {
                for (auto i : idx) s.points.push_back(world[i]);
            } else if (mode == 1) {
                for (std::size_t i = 0; i + 1 < idx.size(); i += 2) s.segments.push_back({world[idx[i]], world[idx[i + 1]]});
            } else {
                for (std::size_t i = 0; i + 1 < idx.size(); ++i) s.segments.push_back({world[idx[i]], world[idx[i + 1]]});
                if (mode == 2 && idx.size() > 2) s.segments.push_back({world[idx.back()], world[idx.front()]});
            }
        }
    }
    return s;
}

// ---- OBJ ----------------------------------------------------------------------------

/// The file as UTF-8 (UTF-16 files with a byte-order mark decoded; tinyobjloader reads
/// only 8-bit text).
inline std::string objText(const std::filesystem::path& p) {
    std::string bytes = readFile(p);
    if (bytes.size() >= 2 && (static_cast<unsigned char>(bytes[0]) == 0xFE || static_cast<unsigned char>(bytes[0]) == 0xFF) &&
        static_cast<unsigned char>(bytes[1]) == (static_cast<unsigned char>(bytes[0]) ^ 0x01)) {
        bool be = static_cast<unsigned char>(bytes[0]) == 0xFE;
        std::string out;
        for (std::size_t i = 2; i + 1 < bytes.size(); i += 2) {
            unsigned hi = static_cast<unsigned char>(bytes[be ? i : i + 1]);
            unsigned lo = static_cast<unsigned char>(bytes[be ? i + 1 : i]);
            unsigned c = hi << 8 | lo;
            out.push_back(c < 0x80 ? static_cast<char>(c) : '?');
        }
        return out;
    }
    return bytes;
}

/// The OBJ's faces, lines and points through tinyobjloader (no triangulation: polygons are
/// filled as the outlines they are). Vertex colours win over Kd when the file has any
/// (vertices without one are white), as documented; the default material is 0.8 grey.
inline Scene fromObj(const std::filesystem::path& p) {
    Scene s;
    std::string text = objText(p);
    bool anyColor = false, anyElement = false;
    {
        std::istringstream lines(text);
        std::string line;
        while (std::getline(lines, line)) {
            std::istringstream ls(line);
            std::string kw;
            ls >> kw;
            anyElement |= kw == "f" || kw == "l" || kw == "p";
            if (kw != "v") continue;
            int n = 0;
            double d;
            while (ls >> d) ++n;
            anyColor |= n >= 6;
        }
    }
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream in(text);
    tinyobj::MaterialFileReader mtl(p.parent_path().string() + "/");
    tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &mtl, false, true);
    // tinyobjloader 2.0rc10 keeps only the first word of `usemtl` (assimp's
    // space_in_material_name.obj): a file with one material name containing spaces has its
    // faces given the material of that full name.
    {
        std::set<std::string> used;
        std::istringstream lines(text);
        std::string line;
        while (std::getline(lines, line)) {
            std::istringstream ls(line);
            std::string kw;
            ls >> kw;
            if (kw != "usemtl") continue;
            std::string rest;
            std::getline(ls, rest);
            rest.erase(0, rest.find_first_not_of(" \t"));
            rest.erase(rest.find_last_not_of(" \t\r") + 1);
            used.insert(rest);
        }
        if (used.size() == 1 && used.begin()->find(' ') != std::string::npos)
            for (std::size_t mi = 0; mi < materials.size(); ++mi)
                if (materials[mi].name == *used.begin())
                    for (auto& sh : shapes)
                        for (auto& id : sh.mesh.material_ids) id = static_cast<int>(mi);
    }
    auto vertex = [&](int i) { return glm::dvec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]); };
    auto vcolor = [&](int i) {
        if (static_cast<std::size_t>(3 * i + 2) >= attrib.colors.size()) return glm::dvec3(1, 1, 1);
        return glm::dvec3(attrib.colors[3 * i], attrib.colors[3 * i + 1], attrib.colors[3 * i + 2]);
    };
    int region = 0;
    for (const auto& sh : shapes) {
        ++region;
        std::size_t off = 0;
        for (std::size_t f = 0; f < sh.mesh.num_face_vertices.size(); ++f) {
            std::size_t nv = sh.mesh.num_face_vertices[f];
            if (nv >= 3) {
                Face face;
                int mid = f < sh.mesh.material_ids.size() ? sh.mesh.material_ids[f] : -1;
                glm::dvec3 kd(0.8, 0.8, 0.8);
                if (mid >= 0 && static_cast<std::size_t>(mid) < materials.size()) {
                    const auto& mt = materials[static_cast<std::size_t>(mid)];
                    kd = {mt.diffuse[0], mt.diffuse[1], mt.diffuse[2]};
                    face.alpha = mt.dissolve;
                }
                for (std::size_t k = 0; k < nv; ++k) {
                    int vi = sh.mesh.indices[off + k].vertex_index;
                    face.corners.push_back({vertex(vi), anyColor ? vcolor(vi) : kd});
                }
                face.region = region * 4096 + mid + 2;
                s.faces.push_back(std::move(face));
            }
            off += nv;
        }
        off = 0;
        for (int nv : sh.lines.num_line_vertices) {
            for (int k = 0; k + 1 < nv; ++k)
                s.segments.push_back({vertex(sh.lines.indices[off + static_cast<std::size_t>(k)].vertex_index),
                                      vertex(sh.lines.indices[off + static_cast<std::size_t>(k) + 1].vertex_index)});
            off += static_cast<std::size_t>(nv);
        }
        for (const auto& i : sh.points.indices) s.points.push_back(vertex(i.vertex_index));
    }
    // Only `v` statements (no f, l or p at all): a point cloud of every vertex.
    for (std::size_t i = 0; i < attrib.vertices.size() / 3; ++i)
        (anyElement ? s.unused : s.points).push_back(vertex(static_cast<int>(i)));
    return s;
}

/// Faces of an OBJ read from its `v` and `f` lines only (for the file tinyobjloader
/// 2.0rc10 misreads: a face line longer than its buffer). Material colours are not read.
inline Scene fromObjFacesOnly(const std::filesystem::path& p) {
    Scene s;
    std::vector<glm::dvec3> v;
    std::istringstream lines(objText(p));
    std::string line;
    int region = 0;
    while (std::getline(lines, line)) {
        std::istringstream ls(line);
        std::string kw;
        ls >> kw;
        if (kw == "v") {
            glm::dvec3 x;
            ls >> x.x >> x.y >> x.z;
            v.push_back(x);
        } else if (kw == "f") {
            Face f;
            std::string c;
            while (ls >> c) {
                long i = std::stol(c);
                f.corners.push_back({v[static_cast<std::size_t>(i < 0 ? static_cast<long>(v.size()) + i : i - 1)], {0.8, 0.8, 0.8}});
            }
            f.region = ++region;
            s.faces.push_back(std::move(f));
        }
    }
    return s;
}

// ---- cameras --------------------------------------------------------------------------

/// World -> clip (x, y in [-w, w] map to the image, w > 0 in front) and a view depth.
struct Projector {
    glm::dmat4 worldToClip{1.0};
    glm::dmat4 worldToView{1.0};   ///< depth = depthSign * (worldToView * p).z
    double depthSign = 1;
    int width = 0, height = 0;

    glm::dvec4 clip(const glm::dvec3& p) const { return worldToClip * glm::dvec4(p, 1.0); }
    double depth(const glm::dvec3& p) const { return depthSign * (worldToView * glm::dvec4(p, 1.0)).z; }
    /// Raster position (y down) of a clip point.
    glm::dvec2 raster(const glm::dvec4& c) const {
        return {(c.x / c.w + 1) / 2 * width, (1 - c.y / c.w) / 2 * height};
    }
};

/// The source's own camera (glTF §3.10, with the image's aspect ratio as the converter's
/// Format has it).
inline Projector gltfCamera(const tinygltf::Model& m, int camera, int w, int h) {
    glm::dmat4 camWorld(1.0);
    for (const auto& u : firstSceneNodes(m)) {
        int c = m.nodes[static_cast<std::size_t>(u.node)].camera;
        if (c >= 0 && (camera < 0 || c == camera)) {
            camWorld = u.world;
            camera = c;
            break;
        }
    }
    const auto& cam = m.cameras.at(static_cast<std::size_t>(camera));
    glm::dmat4 proj;
    if (cam.type == "orthographic")
        proj = glm::ortho(-cam.orthographic.xmag, cam.orthographic.xmag, -cam.orthographic.ymag, cam.orthographic.ymag,
                          cam.orthographic.znear, cam.orthographic.zfar);
    else
        proj = glm::perspective(cam.perspective.yfov, static_cast<double>(w) / h, cam.perspective.znear,
                                cam.perspective.zfar > 0 ? cam.perspective.zfar : 1e9);
    Projector p;
    p.worldToView = glm::inverse(camWorld);
    p.worldToClip = proj * p.worldToView;
    p.depthSign = -1;   // glTF cameras look down -Z
    p.width = w;
    p.height = h;
    return p;
}

/// Records the camera requests before WorldBegin and passes every call on.
class CameraCapture final : public Filter {
public:
    using Filter::Filter;
    void request(const Call& c) override {
        if (c.id == RequestId::WorldBegin) inWorld = true;
        if (!inWorld) {
            auto nums = [&](std::size_t i) { return c.args[i].floats; };
            switch (c.id) {
            case RequestId::Format:
                width = c.args[0].asInt();
                height = c.args[1].asInt();
                break;
            case RequestId::Projection:
                perspective = c.args[0].asString() == "perspective";
                if (const Param* f = c.param("fov")) fov = f->value.floats[0];
                break;
            case RequestId::ScreenWindow: {
                auto v = nums(0);
                window = {v[0], v[1], v[2], v[3]};
                break;
            }
            case RequestId::Identity: ctm = glm::dmat4(1.0); break;
            case RequestId::Scale:
                ctm = ctm * glm::scale(glm::dmat4(1.0), glm::dvec3(c.args[0].asFloat(), c.args[1].asFloat(), c.args[2].asFloat()));
                break;
            case RequestId::Translate:
                ctm = ctm * glm::translate(glm::dmat4(1.0), glm::dvec3(c.args[0].asFloat(), c.args[1].asFloat(), c.args[2].asFloat()));
                break;
            case RequestId::ConcatTransform: {
                // RIB's row-major row-vector numbers are glm's column-major column-vector
                // matrix; a later transform applies to points first.
                glm::dmat4 m(1.0);
                for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = nums(0)[static_cast<std::size_t>(i)];
                ctm = ctm * m;
                break;
            }
            case RequestId::Transform: {
                glm::dmat4 m(1.0);
                for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = nums(0)[static_cast<std::size_t>(i)];
                ctm = m;
                break;
            }
            default: break;
            }
        }
        Filter::request(c);
    }

    /// RenderMan's camera: camera space is left-handed and looks down +Z; perspective
    /// divides x and y by z and by tan(fov/2); ScreenWindow maps to the raster.
    Projector projector() const {
        double l = window[0], r = window[1], b = window[2], t = window[3];
        glm::dmat4 q(0.0);
        double k = perspective ? std::tan(fov * 3.14159265358979323846 / 360.0) : 1.0;
        // clip.x = (2 / (k (r - l))) x - (r + l) / (r - l) * (z or 1), clip.w = z or 1
        q[0][0] = 2 / (k * (r - l));
        q[1][1] = 2 / (k * (t - b));
        if (perspective) {
            q[2][0] = -(r + l) / (r - l);
            q[2][1] = -(t + b) / (t - b);
            q[2][3] = 1;
        } else {
            q[3][0] = -(r + l) / (r - l);
            q[3][1] = -(t + b) / (t - b);
            q[3][3] = 1;
        }
        Projector p;
        p.worldToView = ctm;
        p.worldToClip = q * ctm;
        p.depthSign = 1;
        p.width = width;
        p.height = height;
        return p;
    }

    bool inWorld = false;
    int width = 640, height = 480;
    bool perspective = false;
    double fov = 90;
    std::array<double, 4> window{-1, 1, -1, 1};
    glm::dmat4 ctm{1.0};
};

// ---- rasterisation ----------------------------------------------------------------------

/// The source scene sampled on a grid `ss` times finer than the image (sample (sx, sy) at
/// raster ((sx + 0.5) / ss, (sy + 0.5) / ss)): covered by any front (or two-sided) face;
/// the nearest face's region, colour and alpha; whether that face is a non-convex polygon
/// with corners of different colours (its colour is not interpolated, so not compared). Per image pixel: whether a line or point
/// passes within reach (`band`: compared as lines, not as faces), within half a pixel of
/// the centre (`core`: must be drawn), and whether a sliver passes nearby (`edge`: thinner
/// than the sample grid can be sure of).
struct Raster {
    int w = 0, h = 0, ss = 4;
    std::vector<char> covered, flatOnly;   // per sample
    std::vector<int> region;
    std::vector<double> depth, alpha;
    std::vector<glm::dvec3> color;
    std::vector<char> band, core, edge;    // per pixel
    std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x); }
    std::size_t sample(int sx, int sy) const {
        return static_cast<std::size_t>(sy) * static_cast<std::size_t>(w * ss) + static_cast<std::size_t>(sx);
    }
};

inline double distToSegment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    glm::dvec2 ab = b - a;
    double l2 = glm::dot(ab, ab);
    double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

/// `lineRadius`: the on-screen half width (pixels) the lines and points are drawn with.
inline Raster rasterize(const Scene& s, const Projector& pr, double lineRadius) {
    Raster r;
    r.w = pr.width;
    r.h = pr.height;
    const int ss = r.ss, sw = r.w * ss, sh = r.h * ss;
    std::size_t n = static_cast<std::size_t>(r.w) * static_cast<std::size_t>(r.h);
    std::size_t ns = n * static_cast<std::size_t>(ss * ss);
    r.band.assign(n, 0);
    r.core.assign(n, 0);
    r.edge.assign(n, 0);
    r.covered.assign(ns, 0);
    r.flatOnly.assign(ns, 0);
    r.region.assign(ns, 0);
    r.depth.assign(ns, std::numeric_limits<double>::infinity());
    r.alpha.assign(ns, 0);
    r.color.assign(ns, glm::dvec3(0));
    for (const auto& f : s.faces) {
        std::size_t nc = f.corners.size();
        std::vector<glm::dvec4> c(nc);
        std::vector<glm::dvec2> q(nc);
        std::vector<double> d(nc);
        bool behind = false;
        for (std::size_t k = 0; k < nc; ++k) {
            c[k] = pr.clip(f.corners[k].p);
            d[k] = pr.depth(f.corners[k].p);
            if (c[k].w <= 0 || d[k] <= 0) behind = true;
            q[k] = pr.raster(c[k]);
        }
        if (behind) continue;
        // Signed area (raster y runs down, so counter-clockwise on screen is negative).
        double area = 0;
        for (std::size_t k = 0; k < nc; ++k) {
            const auto& a = q[k];
            const auto& b = q[(k + 1) % nc];
            area += a.x * b.y - b.x * a.y;
        }
        bool front = (area < 0) != f.mirrored;
        if (!front && !f.twoSided) continue;
        // Convex outline: fan triangles with perspective-correct colour; otherwise the
        // nonzero winding rule and one flat depth.
        bool convex = true;
        double sign = 0;
        for (std::size_t k = 0; k < nc && convex; ++k) {
            glm::dvec2 e1 = q[(k + 1) % nc] - q[k], e2 = q[(k + 2) % nc] - q[(k + 1) % nc];
            double z = e1.x * e2.y - e1.y * e2.x;
            if (std::abs(z) < 1e-12) continue;
            if (sign == 0) sign = z;
            else if ((z > 0) != (sign > 0)) convex = false;
        }
        // A non-convex face is compared for colour only when it is one flat colour.
        bool flat = true;
        for (const auto& k : f.corners) flat &= k.color == f.corners[0].color;
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto& p : q) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        int ix0 = std::max(0, static_cast<int>(std::floor(x0))), ix1 = std::min(r.w - 1, static_cast<int>(std::ceil(x1)));
        int iy0 = std::max(0, static_cast<int>(std::floor(y0))), iy1 = std::min(r.h - 1, static_cast<int>(std::ceil(y1)));
        int sx0 = std::max(0, static_cast<int>(std::floor(x0 * ss))), sx1 = std::min(sw - 1, static_cast<int>(std::ceil(x1 * ss)));
        int sy0 = std::max(0, static_cast<int>(std::floor(y0 * ss))), sy1 = std::min(sh - 1, static_cast<int>(std::ceil(y1 * ss)));
        // A sliver (thinner than half a pixel on screen) is all edge: the renderer's
        // samples may cover it where the reference's do not, so pixels within the
        // filter's reach (1.25 px) of its outline are not compared.
        double longest = 0;
        for (std::size_t k = 0; k < nc; ++k) longest = std::max(longest, glm::length(q[(k + 1) % nc] - q[k]));
        if (longest > 0 && std::abs(area) / longest < 0.5) {
            for (int y = std::max(0, iy0 - 2); y <= std::min(r.h - 1, iy1 + 2); ++y)
                for (int x = std::max(0, ix0 - 2); x <= std::min(r.w - 1, ix1 + 2); ++x)
                    for (std::size_t k = 0; k < nc; ++k)
                        if (distToSegment({x + 0.5, y + 0.5}, q[k], q[(k + 1) % nc]) <= 1.25) r.edge[r.index(x, y)] = 1;
        }
        for (int y = sy0; y <= sy1; ++y)
            for (int x = sx0; x <= sx1; ++x) {
                glm::dvec2 pc((x + 0.5) / ss, (y + 0.5) / ss);
                bool inside = false;
                double depth = 0;
                glm::dvec3 col(0);
                if (convex) {
                    for (std::size_t k = 1; k + 1 < nc && !inside; ++k) {
                        const glm::dvec2 &a = q[0], &b = q[k], &cc = q[k + 1];
                        double den = (b.y - cc.y) * (a.x - cc.x) + (cc.x - b.x) * (a.y - cc.y);
                        if (std::abs(den) < 1e-15) continue;
                        double l0 = ((b.y - cc.y) * (pc.x - cc.x) + (cc.x - b.x) * (pc.y - cc.y)) / den;
                        double l1 = ((cc.y - a.y) * (pc.x - cc.x) + (a.x - cc.x) * (pc.y - cc.y)) / den;
                        double l2 = 1 - l0 - l1;
                        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
                        inside = true;
                        // Perspective-correct: weights over clip w.
                        double w0 = l0 / c[0].w, w1 = l1 / c[k].w, w2 = l2 / c[k + 1].w, ws = w0 + w1 + w2;
                        depth = (w0 * d[0] + w1 * d[k] + w2 * d[k + 1]) / ws;
                        col = (w0 * f.corners[0].color + w1 * f.corners[k].color + w2 * f.corners[k + 1].color) / ws;
                    }
                } else {
                    int winding = 0;
                    for (std::size_t k = 0; k < nc; ++k) {
                        const auto& a = q[k];
                        const auto& b = q[(k + 1) % nc];
                        double side = (b.x - a.x) * (pc.y - a.y) - (pc.x - a.x) * (b.y - a.y);
                        if (a.y <= pc.y) {
                            if (b.y > pc.y && side > 0) ++winding;
                        } else if (b.y <= pc.y && side < 0) {
                            --winding;
                        }
                    }
                    inside = winding != 0;
                    for (std::size_t k = 0; k < nc; ++k) depth += d[k] / static_cast<double>(nc);
                    col = f.corners[0].color;
                }
                if (!inside) continue;
                std::size_t i = r.sample(x, y);
                r.covered[i] = 1;
                if (depth < r.depth[i]) {
                    r.depth[i] = depth;
                    r.region[i] = f.region;
                    r.alpha[i] = f.alpha;
                    r.color[i] = col;
                    r.flatOnly[i] = !convex && !flat;
                }
            }
    }
    // Lines and points: `band` = within lineRadius + 1.25 px (not compared as faces),
    // `core` = the pixel centre within half a pixel of a line or 0.71 of a point (must be
    // drawn).
    double reach = lineRadius + 1.25;
    auto markBand = [&](glm::dvec2 a, glm::dvec2 b) {
        double coreRadius = a == b ? 0.71 : 0.5;
        int ix0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - reach - 1)));
        int ix1 = std::min(r.w - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + reach + 1)));
        int iy0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - reach - 1)));
        int iy1 = std::min(r.h - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + reach + 1)));
        for (int y = iy0; y <= iy1; ++y)
            for (int x = ix0; x <= ix1; ++x) {
                double dist = distToSegment({x + 0.5, y + 0.5}, a, b);
                if (dist <= reach) r.band[r.index(x, y)] = 1;
                if (dist <= coreRadius) r.core[r.index(x, y)] = 1;
            }
    };
    for (const auto& sg : s.segments) {
        auto a = pr.clip(sg[0]), b = pr.clip(sg[1]);
        if (a.w > 0 && b.w > 0) markBand(pr.raster(a), pr.raster(b));
    }
    for (const auto& p : s.points) {
        auto a = pr.clip(p);
        if (a.w > 0) markBand(pr.raster(a), pr.raster(a));
    }
    return r;
}

}  // namespace rib::test::ref
