// SPDX-License-Identifier: Apache-2.0
// Pixel comparison of two rendered images.
#include "rib/diff/image.hpp"

#include <algorithm>
#include <cmath>

namespace rib::diff {

ImageDifference compareImages(std::span<const float> a, std::span<const float> b, std::size_t channels) {
    ImageDifference d;
    if (a.size() != b.size() || channels == 0 || a.size() % channels != 0) return d;
    d.image.resize(a.size());
    double sum = 0;
    for (std::size_t p = 0; p < a.size(); p += channels) {
        bool differs = false;
        for (std::size_t c = 0; c < channels; ++c) {
            const double diff = std::fabs(static_cast<double>(a[p + c]) - static_cast<double>(b[p + c]));
            d.maxDifference = std::max(d.maxDifference, diff);
            sum += diff * diff;
            differs = differs || diff != 0;
            d.image[p + c] = static_cast<float>(diff);
        }
        if (channels == 4) d.image[p + 3] = 1;   // the difference image is opaque
        if (differs) ++d.differingPixels;
    }
    if (!a.empty()) d.rmsDifference = std::sqrt(sum / static_cast<double>(a.size()));
    return d;
}

}  // namespace rib::diff
