// SPDX-License-Identifier: Apache-2.0
// The time budget's deadline, shared by the scene builder and the renderer (private).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>

namespace rib::render::detail {

/// A point in wall-clock time `seconds` from construction. Non-positive or NaN budgets have
/// already passed; budgets past a century are clamped so the clock's 64-bit ticks cannot
/// overflow.
class Deadline {
public:
    using Clock = std::chrono::steady_clock;
    explicit Deadline(double seconds) : m_at(Clock::now()) {
        if (!(seconds > 0)) return;
        m_at += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(seconds, 3.2e9)));
    }
    bool passed() const { return Clock::now() >= m_at; }

private:
    Clock::time_point m_at;
};

}  // namespace rib::render::detail
