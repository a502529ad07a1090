// SPDX-License-Identifier: Apache-2.0
// Value counts per storage class and the patch-mesh / curve segment rule (facts §6).
#include "rib/model/counts.hpp"

#include "rib/checked.hpp"

namespace rib {

std::uint64_t ClassCounts::of(StorageClass storage) const {
    switch (storage) {
    case StorageClass::Constant: return 1;
    case StorageClass::Uniform: return uniform;
    case StorageClass::Varying: return varying;
    case StorageClass::Vertex: return vertex;
    case StorageClass::FaceVarying: return faceVarying;
    case StorageClass::FaceVertex: return faceVertex;
    }
    return 1;
}

std::optional<StorageClass> countedClass(const Param& p) {
    if (p.source == DeclSource::Unknown || p.source == DeclSource::Malformed) return std::nullopt;
    return p.spec.storage;
}

std::optional<ExpectedValues> expectedValues(const Param& p, const ClassCounts& counts, std::uint32_t colorSamples) {
    const std::optional<StorageClass> storage = countedClass(p);
    if (!storage) return std::nullopt;
    if (p.spec.isArray && p.spec.arraySize == 0) return std::nullopt;   // float[]: any length
    ExpectedValues e;
    e.elements = counts.of(*storage);
    e.perElement = p.spec.componentsPerElement(colorSamples);
    e.total = checkedMul(e.elements, e.perElement);
    return e;
}

std::optional<std::uint64_t> segmentsAlong(std::int64_t n, bool cubic, bool periodic, std::int64_t step) {
    if (!cubic) {
        if (n < 2) return std::nullopt;
        return static_cast<std::uint64_t>(periodic ? n : n - 1);
    }
    if (step < 1) return std::nullopt;
    if (periodic) {
        if (n < 0 || n % step != 0) return std::nullopt;
        return static_cast<std::uint64_t>(n / step);
    }
    if (n < 4 || (n - 4) % step != 0) return std::nullopt;
    return static_cast<std::uint64_t>((n - 4) / step + 1);
}

std::optional<std::uint64_t> varyingAlong(std::int64_t n, bool cubic, bool periodic, std::int64_t step) {
    const std::optional<std::uint64_t> s = segmentsAlong(n, cubic, periodic, step);
    if (!s) return std::nullopt;
    return periodic ? *s : *s + 1;
}

}  // namespace rib
