// SPDX-License-Identifier: Apache-2.0
// Sequence alignment: the shortest edit script between two sequences (Myers' greedy O(ND)
// algorithm), over any element equality. ribfmt --diff aligns lines with it, ribdiff
// normalised requests.
//
// Entry point: alignSequences(). Cost is bounded by `maxEdits`: time O((n + m) * D) and
// memory O(D^2) for D <= maxEdits edits; past it the caller gets the trivial script
// (everything deleted, then everything inserted) and `false`, so two unrelated inputs cannot
// take quadratic time.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rib {

enum class EditOp : std::uint8_t { Equal, Delete, Insert };

/// Appends to `ops` an edit script turning a[0, n) into b[0, m): Equal consumes one element
/// of each, Delete one of a, Insert one of b. `equal(i, j)` says whether a[i] equals b[j].
/// A common prefix and suffix are matched first (linear; no search when the inputs are
/// equal). Returns false when more than `maxEdits` edits would be needed; the middle part is
/// then reported as deleted and inserted (still a correct script, not a minimal one).
template <class Equal>
bool alignSequences(std::size_t n, std::size_t m, Equal&& equal, std::size_t maxEdits, std::vector<EditOp>& ops) {
    std::size_t pre = 0;
    while (pre < n && pre < m && equal(pre, pre)) ++pre;
    std::size_t suf = 0;
    while (suf < n - pre && suf < m - pre && equal(n - 1 - suf, m - 1 - suf)) ++suf;
    ops.insert(ops.end(), pre, EditOp::Equal);
    const std::size_t ab = pre, bb = pre;
    const auto an = static_cast<std::ptrdiff_t>(n - suf - pre), bm = static_cast<std::ptrdiff_t>(m - suf - pre);
    bool minimal = true;

    const std::ptrdiff_t maxD = std::min<std::ptrdiff_t>(an + bm, static_cast<std::ptrdiff_t>(maxEdits));
    const std::ptrdiff_t off = maxD + 1;
    auto at = [off](std::ptrdiff_t k) { return static_cast<std::size_t>(off + k); };
    std::vector<std::ptrdiff_t> v(static_cast<std::size_t>(2 * off + 1), 0);
    std::vector<std::vector<std::int64_t>> trace;   // v[-d-1 .. d+1] before each round d
    // With one side empty the only script is all deletions or all insertions: minimal.
    bool found = an == 0 || bm == 0;
    std::ptrdiff_t dEnd = 0;
    for (std::ptrdiff_t d = 0; d <= maxD && !found; ++d) {
        auto& row = trace.emplace_back();
        row.reserve(static_cast<std::size_t>(2 * d + 3));
        for (std::ptrdiff_t k = -d - 1; k <= d + 1; ++k) row.push_back(v[at(k)]);
        for (std::ptrdiff_t k = -d; k <= d; k += 2) {
            std::ptrdiff_t x = k == -d || (k != d && v[at(k - 1)] < v[at(k + 1)]) ? v[at(k + 1)] : v[at(k - 1)] + 1;
            std::ptrdiff_t y = x - k;
            while (x < an && y < bm && equal(ab + static_cast<std::size_t>(x), bb + static_cast<std::size_t>(y))) {
                ++x;
                ++y;
            }
            v[at(k)] = x;
            if (x >= an && y >= bm) {
                found = true;
                dEnd = d;
                break;
            }
        }
    }
    if (!found || an == 0 || bm == 0) {
        minimal = found;
        ops.insert(ops.end(), static_cast<std::size_t>(an), EditOp::Delete);
        ops.insert(ops.end(), static_cast<std::size_t>(bm), EditOp::Insert);
    } else {
        // Backtrack from (an, bm) through the rows kept before each round.
        std::vector<EditOp> rev;
        std::ptrdiff_t x = an, y = bm;
        for (std::ptrdiff_t d = dEnd; d > 0; --d) {
            const auto& row = trace[static_cast<std::size_t>(d)];
            auto prevAt = [&](std::ptrdiff_t k) { return row[static_cast<std::size_t>(k + d + 1)]; };
            const std::ptrdiff_t k = x - y;
            const std::ptrdiff_t prevK = k == -d || (k != d && prevAt(k - 1) < prevAt(k + 1)) ? k + 1 : k - 1;
            const std::ptrdiff_t prevX = prevAt(prevK), prevY = prevX - prevK;
            while (x > prevX && y > prevY) {
                rev.push_back(EditOp::Equal);
                --x;
                --y;
            }
            rev.push_back(x == prevX ? EditOp::Insert : EditOp::Delete);
            x = prevX;
            y = prevY;
        }
        rev.insert(rev.end(), static_cast<std::size_t>(x), EditOp::Equal);   // the d = 0 snake
        ops.insert(ops.end(), rev.rbegin(), rev.rend());
    }
    ops.insert(ops.end(), suf, EditOp::Equal);
    return minimal;
}

}  // namespace rib
