// SPDX-License-Identifier: Apache-2.0
// KHR_draco_mesh_compression: a Draco-coded bufferView decoded into the data of the
// primitive's accessors. Private to librib::import; no Draco type leaves draco.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rib::import::detail {

struct DracoMesh {
    struct Attribute {
        int components = 0;
        std::vector<float> values;   ///< `components` per point, normalized integers already scaled
    };
    std::size_t points = 0;
    std::vector<std::uint32_t> indices;      ///< three per triangle, each below `points`
    std::map<int, Attribute> attributes;     ///< by the Draco unique id the glTF extension names
};

/// Decodes one Draco mesh and the attributes `ids` (the values of the extension's
/// "attributes" object). nullopt, with `error` set, when the bytes are not a Draco
/// triangle mesh, or an id names no attribute of it.
std::optional<DracoMesh> decodeDracoMesh(std::span<const unsigned char> bytes, std::span<const int> ids,
                                         std::string& error);

}  // namespace rib::import::detail
