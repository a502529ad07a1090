// SPDX-License-Identifier: Apache-2.0
// Pixel comparison of two rendered images (ribdiff --render): how visible a change is.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace rib::diff {

/// The largest and the root-mean-square absolute difference over every channel of two
/// images of one size, and a difference image (per channel |a - b|, alpha 1).
struct ImageDifference {
    double maxDifference = 0;
    double rmsDifference = 0;
    std::size_t differingPixels = 0;   ///< pixels where any channel differs
    std::vector<float> image;          ///< `channels` floats per pixel, like the inputs
};

/// Compares `a` and `b`, each `pixels * channels` floats (channel `channels - 1` is alpha
/// when `channels` is 4). Empty result when the sizes differ.
ImageDifference compareImages(std::span<const float> a, std::span<const float> b, std::size_t channels);

}  // namespace rib::diff
