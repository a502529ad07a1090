// SPDX-License-Identifier: Apache-2.0
// The only translation unit that includes Draco (Debian's libdraco-dev).
#include "draco.hpp"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

namespace rib::import::detail {

std::optional<DracoMesh> decodeDracoMesh(std::span<const unsigned char> bytes, std::span<const int> ids,
                                         std::string& error) {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
    if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
        error = type.ok() ? "the Draco data is a point cloud, not a triangle mesh"
                          : "the Draco data cannot be decoded: " + type.status().error_msg_string();
        return std::nullopt;
    }
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) {
        error = "the Draco data cannot be decoded: " + decoded.status().error_msg_string();
        return std::nullopt;
    }
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    DracoMesh out;
    out.points = mesh->num_points();
    out.indices.reserve(static_cast<std::size_t>(mesh->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
        for (const draco::PointIndex& p : mesh->face(f)) out.indices.push_back(p.value());
    for (const int id : ids) {
        const draco::PointAttribute* a = id < 0 ? nullptr : mesh->GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
        if (!a || a->num_components() == 0) {
            error = "the Draco data has no attribute with id " + std::to_string(id);
            return std::nullopt;
        }
        DracoMesh::Attribute& dst = out.attributes[id];
        dst.components = a->num_components();
        dst.values.resize(out.points * static_cast<std::size_t>(dst.components));
        for (draco::PointIndex p(0); p < mesh->num_points(); ++p)
            if (!a->ConvertValue<float>(a->mapped_index(p), a->num_components(),
                                        dst.values.data() + p.value() * static_cast<std::size_t>(dst.components))) {
                error = "Draco attribute " + std::to_string(id) + " cannot be read as floats";
                return std::nullopt;
            }
    }
    return out;
}

}  // namespace rib::import::detail
