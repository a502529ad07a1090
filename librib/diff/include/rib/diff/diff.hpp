// SPDX-License-Identifier: Apache-2.0
// What changed between two RIB inputs, by meaning (ribdiff; docs/ribdiff.md).
//
// Entry points: compare() reads both inputs through the parser (each on its own thread),
// normalises every request to the values a renderer sees, aligns the two request streams
// block by block and reports each Change to a ChangeSink; formatChange() spells a change
// for people; StatCollector sums changes per block for `--stat`.
//
// What is normalised away: encoding (ASCII, binary, gzip), spelling, whitespace, `#`
// comments, Declare versus inline declarations (a parameter is keyed by its name and its
// resolved type), parameter order, the `version` request, and (with followArchives) whether
// an archive is inlined or referenced. Floats are compared as RtFloat bit patterns unless a
// Tolerance says otherwise; `##` structure comments are compared unless ignoreComments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rib/diagnostics.hpp"
#include "rib/parser.hpp"
#include "rib/request.hpp"
#include "rib/source.hpp"

namespace rib::diff {

/// When two floats count as equal. Exact (bit patterns) unless a bound is set; with several
/// bounds, satisfying any one is enough.
struct Tolerance {
    std::uint32_t ulps = 0;   ///< at most this many representable floats apart
    double abs = 0;           ///< |a - b| <= abs
    double rel = 0;           ///< |a - b| <= rel * max(|a|, |b|)
    bool exact() const { return ulps == 0 && abs == 0 && rel == 0; }
    bool equal(float a, float b) const;
};

/// How many representable floats lie between `a` and `b` (0 when their bits are equal; -0
/// and +0 are 1 apart; NaNs by their bit patterns).
std::uint64_t ulpDistance(float a, float b);

/// A request left out of the comparison: every call of `id`, or only those whose first
/// argument is the string `firstArgument` (`Option "statistics"`).
struct IgnoreRule {
    RequestId id{};
    std::string firstArgument;
};
/// Parses `Display`, `Option "statistics"` or `Option:statistics`; nullopt and `why` set for
/// an unknown request name.
std::optional<IgnoreRule> parseIgnoreRule(std::string_view text, std::string* why = nullptr);

struct Options {
    Tolerance tolerance;
    std::vector<IgnoreRule> ignore;
    bool ignoreComments = false;   ///< leave `##` structure comments out
    /// The alignment of one window stops looking for a minimal script past this many edits
    /// (time O(window * maxEdits)); the rest of the window is reported as replaced.
    std::size_t maxEdits = 2000;
    /// Requests of each side held for one alignment once the inputs differ: the memory bound
    /// of a comparison (besides the largest single request); docs/ribdiff.md.
    std::size_t windowRequests = std::size_t{1} << 16;
    std::size_t windowBytes = std::size_t{16} << 20;
};

/// One input of a comparison. The SourceManager and engine are used only by the thread that
/// reads this input, until compare() returns.
struct Input {
    SourceManager* sources = nullptr;
    FileId file = kNoFile;
    DiagnosticEngine* diags = nullptr;
    ParseOptions parse;
};

enum class ChangeKind : std::uint8_t {
    RequestRemoved,       ///< a request of A has no counterpart in B
    RequestAdded,
    BlockRemoved,         ///< a whole Begin/End block of A is not in B
    BlockAdded,
    BlockMoved,           ///< the same block (by identifier or content) elsewhere in B
    ArgumentChanged,      ///< a positional argument's value
    ParameterChanged,     ///< a parameter's value (same name and type)
    ParameterRemoved,
    ParameterAdded,
    DeclarationChanged,   ///< a parameter's resolved type (`uniform float` -> `varying float`)
    CommentRemoved,       ///< `##` structure comments
    CommentAdded,
};
inline constexpr std::size_t kChangeKinds = 12;
/// Kebab-case name for output: "request-removed", "parameter-changed" ...
std::string_view toString(ChangeKind);

/// A position in one input, resolved while the input was being read.
struct Position {
    std::string file;            ///< the input's name, escaped for display
    std::uint32_t line = 0;      ///< 0: binary RIB, where only `offset` is meaningful
    std::uint32_t column = 0;
    std::uint64_t offset = 0;
    bool valid = false;
};
/// `file:line:col`, or `file:@offset` for binary positions (as diagnostics print them).
std::string toString(const Position&);

struct Change {
    ChangeKind kind{};
    Position a, b;                 ///< where in A and in B (the side a change lacks is its neighbour)
    std::string path;              ///< `Frame 3 / World / Attribute "chair"`: the enclosing blocks
    std::string request;           ///< the request name (`PointsPolygons`); for blocks the Begin request
    std::string what;              ///< `argument 2`, `parameter "P"`: which part changed; empty for whole requests
    std::string oldValue, newValue;   ///< spelled with rib/spelling.hpp, escaped; or the two types
    std::uint64_t elements = 0;    ///< values compared (for a value change); 0 when the sizes differ
    std::uint64_t differing = 0;   ///< of those, how many differ
    std::uint64_t firstIndex = 0;  ///< the first differing element
    std::optional<std::uint64_t> ulps;   ///< the largest float difference in ULPs
    std::uint64_t requests = 0;    ///< requests inside a block (block changes)
};

class ChangeSink {
public:
    virtual ~ChangeSink() = default;
    virtual void change(const Change&) = 0;
};

struct Summary {
    std::uint64_t changes = 0;
    std::uint64_t byKind[kChangeKinds] = {};
    std::uint64_t requestsA = 0, requestsB = 0;   ///< normalised requests and comments compared
    std::uint64_t alignedWindows = 0;             ///< alignments run (0 for identical inputs)
    std::uint64_t limitedWindows = 0;             ///< of those, reported as replaced past maxEdits
    bool inputsRead = true;                       ///< false: a reader thread failed (out of memory)
    bool same() const { return changes == 0; }
};

/// Reads both inputs and reports every change to `sink`, in the order of A (additions where
/// they fall).
/// Reading errors go to each input's engine; a window aligned past Options::maxEdits is
/// reported to `diags` (diff-alignment-limit, positioned in A). Never throws on bad input.
Summary compare(Input& a, Input& b, const Options& options, ChangeSink& sink, DiagnosticEngine& diags);

/// One line for people: `A:12:3 B:12:3: Frame 1 / World / Sphere: argument 1: 1 -> 1.0000001 (1 ULP)`.
std::string formatChange(const Change&);

/// Changes summed per enclosing block, for `--stat`; at most `maxBlocks` blocks are kept
/// (the rest are counted together), so two unrelated inputs cannot flood memory.
class StatCollector final : public ChangeSink {
public:
    explicit StatCollector(std::size_t maxBlocks = 10000) : m_maxBlocks(maxBlocks) {}
    void change(const Change&) override;
    struct Counts {
        std::uint64_t removed = 0, added = 0, changed = 0, moved = 0;
        std::uint64_t total() const { return removed + added + changed + moved; }
    };
    const std::map<std::string, Counts>& blocks() const { return m_blocks; }
    const Counts& others() const { return m_others; }   ///< changes in blocks past maxBlocks
    /// ` Frame 1 / World | 3 changed, 1 added` lines and a total line.
    std::string format() const;

private:
    std::map<std::string, Counts> m_blocks;
    Counts m_others;
    std::size_t m_maxBlocks;
};

/// Forwards to several sinks (the tool's printer and a StatCollector).
class TeeSink final : public ChangeSink {
public:
    TeeSink(ChangeSink& first, ChangeSink& second) : m_first(first), m_second(second) {}
    void change(const Change& c) override {
        m_first.change(c);
        m_second.change(c);
    }

private:
    ChangeSink& m_first;
    ChangeSink& m_second;
};

}  // namespace rib::diff
