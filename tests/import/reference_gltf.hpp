// SPDX-License-Identifier: Apache-2.0
// An independent reading of glTF files for the tests (tinygltf + glm directly, none of the
// importer's code): what a converted file must contain, and the source's own projection.
#pragma once

#include <tiny_gltf.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rib::test {

inline bool noImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

inline bool loadReference(const std::filesystem::path& p, tinygltf::Model& m, std::string* err = nullptr) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&noImage, nullptr);
    std::string e, w;
    bool glb = p.extension() == ".glb";
    bool ok = glb ? loader.LoadBinaryFromFile(&m, &e, &w, p.string()) : loader.LoadASCIIFromFile(&m, &e, &w, p.string());
    if (err) *err = e;
    return ok;
}

/// The reference reader for `p`: a Khronos sample's glTF-Draco/<Name>_Draco.glb is checked
/// against its glTF-Binary/<Name>.glb (the same asset uncompressed), as tinygltf has no Draco
/// decoder; every other file against itself.
inline std::filesystem::path uncompressedTwin(const std::filesystem::path& p) {
    const std::string stem = p.stem().string();
    const std::string suffix = "_Draco";
    if (p.parent_path().filename() != "glTF-Draco" || stem.size() <= suffix.size() ||
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) != 0)
        return p;
    return p.parent_path().parent_path() / "glTF-Binary" / (stem.substr(0, stem.size() - suffix.size()) + ".glb");
}

inline glm::dmat4 localMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (n.translation.size() == 3) t = glm::translate(glm::dmat4(1.0), glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) r = glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    if (n.scale.size() == 3) s = glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return t * r * s;
}

struct NodeUse {
    int node;
    glm::dmat4 world;
};

/// Every node reachable from `roots`, depth first in file order, with its world matrix.
inline std::vector<NodeUse> nodesFrom(const tinygltf::Model& m, const std::vector<int>& roots) {
    std::vector<NodeUse> out;
    std::vector<std::pair<int, glm::dmat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0)});
    while (!stack.empty()) {
        auto [n, parent] = stack.back();
        stack.pop_back();
        glm::dmat4 w = parent * localMatrix(m.nodes[static_cast<std::size_t>(n)]);
        out.push_back({n, w});
        const auto& ch = m.nodes[static_cast<std::size_t>(n)].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, w});
    }
    return out;
}

/// Every node reachable from the scenes (all scenes), with its world matrix.
inline std::vector<NodeUse> sceneNodes(const tinygltf::Model& m) {
    std::vector<int> roots;
    for (const auto& s : m.scenes) roots.insert(roots.end(), s.nodes.begin(), s.nodes.end());
    return nodesFrom(m, roots);
}

/// Integer elements of an accessor (tightly packed or strided, no sparse).
inline std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int acc) {
    const auto& a = m.accessors[static_cast<std::size_t>(acc)];
    const auto& bv = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const unsigned char* p = m.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    std::size_t size = a.componentType == 5121 ? 1 : a.componentType == 5123 ? 2 : 4;
    std::size_t stride = bv.byteStride ? bv.byteStride : size;
    std::vector<std::uint32_t> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i) {
        std::uint32_t v = 0;
        std::memcpy(&v, p + i * stride, size);
        out[i] = v;
    }
    return out;
}

/// Float VEC3 positions (no quantization, no sparse: the render tests use such files).
inline std::vector<glm::dvec3> readPositions(const tinygltf::Model& m, int acc) {
    const auto& a = m.accessors[static_cast<std::size_t>(acc)];
    const auto& bv = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const unsigned char* p = m.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    std::size_t stride = bv.byteStride ? bv.byteStride : 12;
    std::vector<glm::dvec3> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i) {
        float f[3];
        std::memcpy(f, p + i * stride, 12);
        out[i] = {f[0], f[1], f[2]};
    }
    return out;
}

/// Triangles of a primitive as index triples, per glTF's mode rules (§3.7.2.1).
inline std::vector<std::array<std::uint32_t, 3>> triangles(const tinygltf::Model& m, const tinygltf::Primitive& p) {
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) idx = readIndices(m, p.indices);
    else {
        idx.resize(m.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))].count);
        for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    std::vector<std::array<std::uint32_t, 3>> t;
    int mode = p.mode < 0 ? 4 : p.mode;
    if (mode == 4)
        for (std::size_t i = 0; i + 2 < idx.size(); i += 3) t.push_back({idx[i], idx[i + 1], idx[i + 2]});
    if (mode == 5)
        for (std::size_t i = 0; i + 2 < idx.size(); ++i)
            t.push_back(i % 2 ? std::array<std::uint32_t, 3>{idx[i + 1], idx[i], idx[i + 2]}
                              : std::array<std::uint32_t, 3>{idx[i], idx[i + 1], idx[i + 2]});
    if (mode == 6)
        for (std::size_t i = 1; i + 1 < idx.size(); ++i) t.push_back({idx[0], idx[i], idx[i + 1]});
    return t;
}

}  // namespace rib::test
