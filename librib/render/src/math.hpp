// SPDX-License-Identifier: Apache-2.0
// The renderer's numbers: the toolkit's vector and matrix type (rib/model/matrix.hpp,
// double throughout) and the per-pixel random numbers.
#pragma once

#include <cstdint>

#include "rib/model/matrix.hpp"

namespace rib::render::detail {

/// splitmix64: the per-pixel seed hash.
inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
/// A small PCG32 generator; one per pixel, so samples do not depend on thread or tile.
struct Pcg32 {
    std::uint64_t state = 0, inc = 1;
    explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 1) {
        inc = (stream << 1u) | 1u;
        next();
        state += seed;
        next();
    }
    std::uint32_t next() {
        const std::uint64_t old = state;
        state = old * 6364136223846793005ull + inc;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    /// Uniform in [0, 1).
    double uniform() { return next() * (1.0 / 4294967296.0); }
};

}  // namespace rib::render::detail
