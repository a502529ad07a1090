// SPDX-License-Identifier: Apache-2.0
// What the fuzz targets share: the input as a string, and a property check that aborts
// (libFuzzer and the replay test both report an abort as a failure, with the input).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace rib::fuzz {

inline std::string bytesOf(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// Aborts with both sides printed when a property of the target does not hold.
inline void require(bool holds, const char* property, std::string_view expected = {},
                    std::string_view actual = {}) {
    if (holds) return;
    std::fprintf(stderr, "fuzz property failed: %s\n--- expected:\n", property);
    if (!expected.empty()) std::fwrite(expected.data(), 1, expected.size(), stderr);
    std::fputs("\n--- actual:\n", stderr);
    if (!actual.empty()) std::fwrite(actual.data(), 1, actual.size(), stderr);
    std::fputs("\n", stderr);
    std::abort();
}

}  // namespace rib::fuzz
