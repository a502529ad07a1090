// SPDX-License-Identifier: Apache-2.0
// Sequence alignment (rib/align.hpp): minimal edit scripts, the edit bound, any equality.
#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <vector>

#include "rib/align.hpp"

using namespace rib;

namespace {

std::vector<EditOp> align(const std::string& a, const std::string& b, std::size_t maxEdits = 1000,
                          bool* minimal = nullptr) {
    std::vector<EditOp> ops;
    const bool m = alignSequences(a.size(), b.size(), [&](std::size_t i, std::size_t j) { return a[i] == b[j]; },
                                  maxEdits, ops);
    if (minimal) *minimal = m;
    return ops;
}

// Applies the script: the deleted, inserted and kept elements must rebuild both inputs.
void checkScript(const std::string& a, const std::string& b, const std::vector<EditOp>& ops) {
    std::string fromA, fromB;
    std::size_t i = 0, j = 0;
    for (EditOp op : ops) {
        if (op == EditOp::Equal) {
            REQUIRE(i < a.size());
            REQUIRE(j < b.size());
            CHECK(a[i] == b[j]);
        }
        if (op != EditOp::Insert) fromA += a[i++];
        if (op != EditOp::Delete) fromB += b[j++];
    }
    CHECK(fromA == a);
    CHECK(fromB == b);
}

std::size_t edits(const std::vector<EditOp>& ops) {
    std::size_t n = 0;
    for (EditOp op : ops) n += op != EditOp::Equal;
    return n;
}

}  // namespace

TEST_CASE("alignSequences finds Myers' classic minimal script", "[align]") {
    // The paper's example: ABCABBA -> CBABAC needs 5 edits (LCS 4).
    const auto ops = align("ABCABBA", "CBABAC");
    checkScript("ABCABBA", "CBABAC", ops);
    CHECK(edits(ops) == 5);
}

TEST_CASE("alignSequences handles empty and equal inputs", "[align]") {
    CHECK(align("", "").empty());
    CHECK(align("abc", "abc") == std::vector<EditOp>(3, EditOp::Equal));
    CHECK(align("", "ab") == std::vector<EditOp>(2, EditOp::Insert));
    CHECK(align("ab", "") == std::vector<EditOp>(2, EditOp::Delete));
    const auto ops = align("xabcx", "xabx");
    CHECK(ops == std::vector<EditOp>{EditOp::Equal, EditOp::Equal, EditOp::Equal, EditOp::Delete, EditOp::Equal});
}

TEST_CASE("alignSequences is minimal on random sequences (checked against an LCS table)", "[align]") {
    std::mt19937 rng(17);
    for (int round = 0; round < 200; ++round) {
        std::string a, b;
        const int n = static_cast<int>(rng() % 30), m = static_cast<int>(rng() % 30);
        for (int i = 0; i < n; ++i) a += static_cast<char>('a' + rng() % 3);
        for (int i = 0; i < m; ++i) b += static_cast<char>('a' + rng() % 3);
        std::vector<std::vector<int>> lcs(a.size() + 1, std::vector<int>(b.size() + 1, 0));
        for (std::size_t i = a.size(); i-- > 0;)
            for (std::size_t j = b.size(); j-- > 0;)
                lcs[i][j] = a[i] == b[j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
        const auto ops = align(a, b);
        checkScript(a, b, ops);
        CHECK(edits(ops) == a.size() + b.size() - 2 * static_cast<std::size_t>(lcs[0][0]));
    }
}

TEST_CASE("alignSequences past maxEdits reports the middle as replaced and says so", "[align]") {
    bool minimal = true;
    const auto ops = align("pabcdefq", "pghijklq", 3, &minimal);
    CHECK_FALSE(minimal);
    checkScript("pabcdefq", "pghijklq", ops);
    // The common prefix and suffix are still matched; the six in between are replaced.
    CHECK(ops.front() == EditOp::Equal);
    CHECK(ops.back() == EditOp::Equal);
    CHECK(edits(ops) == 12);
    bool within = false;
    align("pabcdefq", "pabXdefq", 3, &within);
    CHECK(within);
    // Only insertions (or only deletions) are minimal however many.
    bool inserted = false;
    CHECK(edits(align("ab", "a0123456789b", 3, &inserted)) == 10);
    CHECK(inserted);
}
