// SPDX-License-Identifier: Apache-2.0
// The nesting budget's diagnostic, shared by parse() and DocumentReader (private).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace rib::detail {

/// The nesting-too-deep message: which request passed the budget, the budget, how to raise it.
inline std::string nestingBudgetMessage(std::string_view request, std::uint32_t budget) {
    return std::string(request) + " opens block level " + std::to_string(std::uint64_t{budget} + 1) +
           ", past the nesting budget of " + std::to_string(budget) +
           " (raise it with --max-depth, or maxBlockDepth in the library's options); the rest of the input is not read";
}

}  // namespace rib::detail
