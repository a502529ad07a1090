// SPDX-License-Identifier: Apache-2.0
// A line diff printing unified diffs, for ribfmt --diff (alignment: rib/align.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rib {

struct DiffOptions {
    std::size_t context = 3;        ///< unchanged lines around each change
    /// Above this many edits the diff stops looking for a minimal script and reports the
    /// remaining middle part as replaced (still a correct diff, just not minimal).
    std::size_t maxEdits = 2000;
};

/// A unified diff (`--- from`, `+++ to`, `@@ -l,n +l,n @@` hunks) turning `a` into `b`;
/// empty when they are equal. A last line without a newline is marked
/// `\ No newline at end of file`, as diff(1) does.
std::string unifiedDiff(std::string_view a, std::string_view b, std::string_view fromName,
                        std::string_view toName, const DiffOptions& options = {});

}  // namespace rib
