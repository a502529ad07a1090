// SPDX-License-Identifier: Apache-2.0
// Primitive-variable value counts (facts §5.2, §6): the one set of rules the validator and
// the scene builder both ask. All arithmetic is 64-bit and overflow-checked (rib/checked.hpp):
// every size here comes from input.
#pragma once

#include <cstdint>
#include <optional>

#include "rib/value.hpp"

namespace rib {

/// Elements per storage class of one primitive (facts §6.2); constant is always 1.
struct ClassCounts {
    std::uint64_t uniform = 1, varying = 1, vertex = 1, faceVarying = 1, faceVertex = 1;
    /// The element count of `storage`.
    std::uint64_t of(StorageClass storage) const;
};

/// The class a parameter's values are counted in: its declared (inline, Declare or
/// predefined) class. nullopt for an undeclared or malformed parameter: its class and type
/// are unknown, so its values are neither counted nor used (the validator reports it as
/// undeclared-parameter or malformed-declaration; the scene builder ignores it).
std::optional<StorageClass> countedClass(const Param& p);

/// How many values a parameter needs on a primitive.
struct ExpectedValues {
    std::uint64_t elements = 0;     ///< elements of its class on the primitive
    std::uint64_t perElement = 0;   ///< values per element: type × array size (colours: ColorSamples)
    /// elements × perElement; nullopt when the product does not fit 64 bits (a lying size).
    std::optional<std::uint64_t> total;
};

/// The values `p` needs given the primitive's `counts`; nullopt when no count applies: an
/// undeclared or malformed parameter (countedClass), or a `type[]` of any length.
std::optional<ExpectedValues> expectedValues(const Param& p, const ClassCounts& counts,
                                             std::uint32_t colorSamples);

/// Patches (curve segments) along one direction of a PatchMesh or a curve with `n`
/// vertices (facts §6.3): bilinear/linear n - 1 (periodic n), n >= 2; bicubic/cubic
/// (n - 4) / step + 1 with n >= 4 and n - 4 a multiple of step (periodic n / step, n >= 0 a
/// multiple of step). nullopt when n does not fit the basis step or step < 1.
std::optional<std::uint64_t> segmentsAlong(std::int64_t n, bool cubic, bool periodic, std::int64_t step);

/// Varying values along that direction: one per segment boundary, segments + 1 unless
/// periodic (facts §6.2: PatchMesh varying, Curves varying per curve).
std::optional<std::uint64_t> varyingAlong(std::int64_t n, bool cubic, bool periodic, std::int64_t step);

}  // namespace rib
