// SPDX-License-Identifier: Apache-2.0
// Unified-diff printing of a line alignment (rib/align.hpp).
#include "rib/write/diff.hpp"

#include <algorithm>
#include <vector>

#include "rib/align.hpp"

namespace rib {

namespace {

std::vector<std::string_view> splitLines(std::string_view s) {
    std::vector<std::string_view> lines;
    std::size_t b = 0;
    while (b < s.size()) {
        std::size_t e = s.find('\n', b);
        if (e == std::string_view::npos) {
            lines.push_back(s.substr(b));
            break;
        }
        lines.push_back(s.substr(b, e + 1 - b));
        b = e + 1;
    }
    return lines;
}

void appendLine(std::string& out, char mark, std::string_view line) {
    out.push_back(mark);
    out.append(line);
    if (line.empty() || line.back() != '\n') out.append("\n\\ No newline at end of file\n");
}

void appendRange(std::string& out, std::size_t start, std::size_t count) {
    // diff(1): a range of zero lines names the line before it.
    out.append(std::to_string(count == 0 ? start : start + 1));
    if (count != 1) {
        out.push_back(',');
        out.append(std::to_string(count));
    }
}

}  // namespace

std::string unifiedDiff(std::string_view aText, std::string_view bText, std::string_view fromName,
                        std::string_view toName, const DiffOptions& options) {
    if (aText == bText) return {};
    const std::vector<std::string_view> a = splitLines(aText), b = splitLines(bText);
    std::vector<EditOp> ops;
    alignSequences(a.size(), b.size(), [&](std::size_t i, std::size_t j) { return a[i] == b[j]; }, options.maxEdits,
                   ops);

    std::string out;
    out.append("--- ").append(fromName).append("\n+++ ").append(toName).append("\n");
    const std::size_t ctx = options.context;
    std::size_t i = 0;
    // Positions (in a and b) of each op index.
    std::vector<std::size_t> ai, bi;
    ai.reserve(ops.size() + 1);
    bi.reserve(ops.size() + 1);
    std::size_t x = 0, y = 0;
    for (EditOp op : ops) {
        ai.push_back(x);
        bi.push_back(y);
        if (op != EditOp::Insert) ++x;
        if (op != EditOp::Delete) ++y;
    }
    ai.push_back(x);
    bi.push_back(y);
    while (i < ops.size()) {
        while (i < ops.size() && ops[i] == EditOp::Equal) ++i;
        if (i == ops.size()) break;
        std::size_t start = i >= ctx ? i - ctx : 0;
        // Extend the hunk while the next change is within 2*ctx equal lines.
        std::size_t end = i;
        for (;;) {
            while (end < ops.size() && ops[end] != EditOp::Equal) ++end;
            std::size_t eq = end;
            while (eq < ops.size() && ops[eq] == EditOp::Equal) ++eq;
            if (eq < ops.size() && eq - end <= 2 * ctx) {
                end = eq;
                continue;
            }
            end = std::min(ops.size(), end + ctx);
            break;
        }
        std::size_t aCount = ai[end] - ai[start], bCount = bi[end] - bi[start];
        out.append("@@ -");
        appendRange(out, ai[start], aCount);
        out.append(" +");
        appendRange(out, bi[start], bCount);
        out.append(" @@\n");
        for (std::size_t k = start; k < end; ++k) {
            switch (ops[k]) {
            case EditOp::Equal: appendLine(out, ' ', a[ai[k]]); break;
            case EditOp::Delete: appendLine(out, '-', a[ai[k]]); break;
            case EditOp::Insert: appendLine(out, '+', b[bi[k]]); break;
            }
        }
        i = end;
    }
    return out;
}

}  // namespace rib
