// SPDX-License-Identifier: Apache-2.0
// The comparison: both event streams in lockstep while they agree, then windows aligned
// with rib/align.hpp and the edit script turned into changes block by block.
//
// Structure of an aligned window: maximal runs of non-equal edits (hunks). In each hunk the
// removed and added events group into units: a whole Begin ... End block, or one request.
// Units pair up in this order: blocks of one kind with the same `Attribute "identifier"`
// name anywhere in the window (moved when in different hunks); blocks with the same
// content in different hunks (moved); blocks of one kind in the same hunk, in order (matched
// by position; their insides are aligned again); requests of one kind in the same hunk, in
// order (their arguments and parameters are compared). What is left was removed or added.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <memory>
#include <string>
#include <unordered_map>

#include "normal.hpp"
#include "rib/align.hpp"
#include "rib/diff/diff.hpp"
#include "rib/spelling.hpp"
#include "stream.hpp"

namespace rib::diff {

using namespace detail;

namespace {

/// A structure comment for display, at most about 200 bytes of it.
std::string commentText(std::string_view text) {
    if (text.size() <= 200) return displayText(text);
    std::size_t cut = 200;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    return displayText(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

struct Side {
    Side(Input& input, const Options& options) : stream(input, options) {}
    EventStream stream;
    std::vector<Event> buf;
    std::size_t bufBytes = 0;
    std::deque<Event> history;
    std::vector<std::shared_ptr<PathNode>> stack;
    bool eof = false;
    std::uint64_t count = 0;

    std::optional<Event> pull() {
        if (eof) return std::nullopt;
        std::optional<Event> e = stream.next();
        if (!e) {
            eof = true;
            return e;
        }
        ++count;
        std::shared_ptr<PathNode> top = stack.empty() ? nullptr : stack.back();
        if (e->role == BlockRole::Begin) {
            e->node = std::make_shared<PathNode>(PathNode{top, std::move(e->label)});
            stack.push_back(e->node);
        } else if (e->role == BlockRole::End) {
            e->node = top;
            if (!stack.empty()) stack.pop_back();
        } else {
            e->node = top;
            if (e->identifier && top && top->label.rfind("Attribute", 0) == 0) top->label = "Attribute " + e->label;
        }
        return e;
    }

    Position position(const SourceRange& r) {
        Position p;
        if (!r.valid()) return p;
        p.valid = true;
        p.file = stream.fileName(r.file);
        p.line = r.line;
        p.column = r.column;
        p.offset = r.begin;
        return p;
    }
};

/// A unit of a hunk: events [first, last] of one side's buffer.
struct Unit {
    std::size_t first = 0, last = 0;
    std::size_t hunk = 0;
    bool block = false;
    std::uint64_t hash = 0;
    std::string identifier;   ///< of a block, from its `Attribute "identifier"` request
    long partner = -1;        ///< index of the paired unit of the other side
    bool moved = false;
};

struct Hunk {
    std::size_t aFirst = 0, aCount = 0, bFirst = 0, bCount = 0;
    std::vector<std::size_t> aUnits, bUnits;   ///< indices into the unit lists
};

class Comparer {
public:
    Comparer(Input& a, Input& b, const Options& options, ChangeSink& sink, DiagnosticEngine& diags)
        : m_a(a, options), m_b(b, options), m_options(options), m_sink(sink), m_diags(diags) {}

    Summary run();

private:
    bool exact() const { return m_options.tolerance.exact(); }
    void hash(Event& e) {
        if (!e.hashed) {
            e.hash = hashKey(e.key, e.comment, exact());
            e.hashed = true;
        }
    }
    bool same(const Event& x, const Event& y) const {
        if (exact()) return x.comment == y.comment && x.key == y.key;
        return keysEqual(x, y, m_options.tolerance);
    }
    bool equal(const Event& x, const Event& y) const { return x.hash == y.hash && same(x, y); }
    void buffer(Side& s, Event&& e) {
        hash(e);
        s.bufBytes += e.key.size();
        s.buf.push_back(std::move(e));
    }
    /// How far a run may slide to become a whole block (the work is this times its length).
    static constexpr std::size_t kMaxSlide = 64;
    /// Matches in a row that are taken as a sure alignment at a window's edge.
    static constexpr std::size_t kSureRun = 16;
    /// The last kContext requests both inputs agreed on, if small: a large one (a mesh)
    /// starts the history afresh, so it holds at most kContext * kContextBytes.
    static constexpr std::size_t kContext = 16, kContextBytes = 64 * 1024;
    static void keep(Side& s, Event&& e) {
        if (e.key.size() > kContextBytes) {
            s.history.clear();
            return;
        }
        if (s.history.size() == kContext) s.history.pop_front();
        s.history.push_back(std::move(e));
    }
    void fill(Side& s) {
        while (s.buf.size() < m_options.windowRequests && s.bufBytes < m_options.windowBytes) {
            std::optional<Event> e = s.pull();
            if (!e) break;
            buffer(s, std::move(*e));
        }
    }
    void alignWindow();
    /// When Myers gives up: anchors on requests that occur once in each window (patience
    /// diff), their longest increasing chain, then Myers between consecutive anchors. Returns
    /// whether every gap was aligned within maxEdits.
    bool alignAnchored(std::vector<EditOp>& ops) const;
    /// Moves each run of only removals (or only additions) along its equal neighbours to where
    /// it is a whole block, if such a place exists (Myers may cut `End Begin ...` instead).
    void slideToBlocks(std::vector<EditOp>& ops, std::size_t aFirst, std::size_t bFirst) const;
    /// Reports the edit script `ops` of buffer ranges [aFirst, +aCount) and [bFirst, +bCount).
    void reportScript(std::size_t aFirst, std::size_t bFirst, const std::vector<EditOp>& ops);
    void units(const std::vector<Event>& buf, std::size_t first, std::size_t count, std::size_t hunk,
               std::vector<Unit>& out, std::vector<std::size_t>& ids);
    void compareBlocks(const Unit& x, const Unit& y);
    void compareRequests(const Event& x, const Event& y);
    void valueChange(ChangeKind kind, const Event& x, const Event& y, std::string what, const ValueView& vx,
                     const ValueView& vy);
    Change base(ChangeKind kind, const Event* x, const Event* y, std::size_t aAt, std::size_t bAt);
    void requestChange(ChangeKind kind, const Event& e, bool inA, std::size_t neighbour);
    void blockChange(ChangeKind kind, const Unit& u, bool inA, std::size_t neighbour, const Unit* other = nullptr);
    void emit(Change&& c) {
        ++m_summary.changes;
        ++m_summary.byKind[static_cast<std::size_t>(c.kind)];
        m_sink.change(c);
    }
    bool unitsEqual(const Unit& x, const Unit& y) const {
        if (x.last - x.first != y.last - y.first || x.hash != y.hash) return false;
        for (std::size_t i = 0; i <= x.last - x.first; ++i)
            if (!equal(m_a.buf[x.first + i], m_b.buf[y.first + i])) return false;
        return true;
    }

    Side m_a, m_b;
    const Options& m_options;
    ChangeSink& m_sink;
    DiagnosticEngine& m_diags;
    Summary m_summary;
    bool m_limitReported = false;
};

Summary Comparer::run() {
    for (;;) {
        if (m_a.buf.empty() && m_b.buf.empty()) {
            // Lockstep while the inputs agree: no buffering, no alignment.
            std::optional<Event> x = m_a.pull(), y = m_b.pull();
            if (!x && !y) break;
            if (x && y && same(*x, *y)) {
                keep(m_a, std::move(*x));
                keep(m_b, std::move(*y));
                continue;
            }
            // The agreeing requests just before go into the window too, so that a change
            // can be shown as the whole block it is (slideToBlocks).
            for (Side* s : {&m_a, &m_b}) {
                for (Event& e : s->history) buffer(*s, std::move(e));
                s->history.clear();
            }
            if (x) buffer(m_a, std::move(*x));
            if (y) buffer(m_b, std::move(*y));
        }
        fill(m_a);
        fill(m_b);
        alignWindow();
    }
    m_summary.requestsA = m_a.count;
    m_summary.requestsB = m_b.count;
    m_summary.inputsRead = !m_a.stream.failed() && !m_b.stream.failed();
    return m_summary;
}

void Comparer::alignWindow() {
    ++m_summary.alignedWindows;
    std::vector<EditOp> ops;
    bool minimal = alignSequences(
        m_a.buf.size(), m_b.buf.size(), [&](std::size_t i, std::size_t j) { return equal(m_a.buf[i], m_b.buf[j]); },
        m_options.maxEdits, ops);
    if (!minimal) {
        ops.clear();
        minimal = alignAnchored(ops);
    }
    if (!minimal) {
        ++m_summary.limitedWindows;
        if (!std::exchange(m_limitReported, true)) {
            const Position p = m_a.position(m_a.buf.front().range), q = m_b.position(m_b.buf.front().range);
            m_diags.report(DiagCode::DiffAlignmentLimit, SourceRange{},
                           "the inputs differ in more than " + std::to_string(m_options.maxEdits) +
                               " requests within one window (from " + toString(p) + " and " + toString(q) +
                               "); such windows are reported as replaced, not aligned");
        }
    }
    // Unless both inputs are fully buffered, the end of the script is unsure: a few requests
    // may match across the window's edge only because what would match them is not read yet.
    // So commit through the last run of kSureRun matches after the first change (or else the
    // last run of any length); what follows waits for the next window. A window without a
    // match after its first change is committed whole.
    std::size_t commit = ops.size();
    if (!(m_a.eof && m_b.eof) && minimal) {
        std::size_t k = 0;
        while (k < ops.size() && ops[k] == EditOp::Equal) ++k;
        std::size_t sure = ops.size(), any = ops.size();
        while (k < ops.size()) {
            if (ops[k] != EditOp::Equal) {
                ++k;
                continue;
            }
            std::size_t end = k;
            while (end < ops.size() && ops[end] == EditOp::Equal) ++end;
            any = end;
            if (end - k >= kSureRun) sure = end;
            k = end;
        }
        commit = sure != ops.size() ? sure : any;
    }
    ops.resize(commit);
    std::size_t na = 0, nb = 0;
    for (EditOp op : ops) {
        if (op != EditOp::Insert) ++na;
        if (op != EditOp::Delete) ++nb;
    }
    slideToBlocks(ops, 0, 0);
    reportScript(0, 0, ops);
    auto drop = [](Side& s, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) s.bufBytes -= s.buf[i].key.size();
        s.buf.erase(s.buf.begin(), s.buf.begin() + static_cast<std::ptrdiff_t>(n));
    };
    drop(m_a, na);
    drop(m_b, nb);
}

bool Comparer::alignAnchored(std::vector<EditOp>& ops) const {
    const std::vector<Event>&a = m_a.buf, &b = m_b.buf;
    constexpr long kNone = -1, kMany = -2;
    std::unordered_map<std::uint64_t, std::pair<long, long>> where;   // hash -> index in a, in b
    for (std::size_t i = 0; i < a.size(); ++i) {
        auto [it, fresh] = where.try_emplace(a[i].hash, static_cast<long>(i), kNone);
        if (!fresh) it->second.first = kMany;
    }
    for (std::size_t j = 0; j < b.size(); ++j) {
        auto it = where.find(b[j].hash);
        if (it != where.end()) it->second.second = it->second.second == kNone ? static_cast<long>(j) : kMany;
    }
    std::vector<std::pair<std::size_t, std::size_t>> anchors;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const auto [ia, jb] = where.find(a[i].hash)->second;
        if (ia == static_cast<long>(i) && jb >= 0 && equal(a[i], b[static_cast<std::size_t>(jb)]))
            anchors.emplace_back(i, static_cast<std::size_t>(jb));
    }
    // Longest chain increasing in b (patience sorting, O(n log n)).
    std::vector<std::size_t> tails, previous(anchors.size(), SIZE_MAX);
    for (std::size_t n = 0; n < anchors.size(); ++n) {
        auto pos = std::lower_bound(tails.begin(), tails.end(), anchors[n].second,
                                    [&](std::size_t t, std::size_t value) { return anchors[t].second < value; });
        if (pos != tails.begin()) previous[n] = *(pos - 1);
        if (pos == tails.end()) tails.push_back(n);
        else *pos = n;
    }
    std::vector<std::pair<std::size_t, std::size_t>> chain;
    for (std::size_t n = tails.empty() ? SIZE_MAX : tails.back(); n != SIZE_MAX; n = previous[n])
        chain.push_back(anchors[n]);
    std::reverse(chain.begin(), chain.end());
    chain.emplace_back(a.size(), b.size());   // the end closes the last gap
    bool minimal = true;
    std::size_t i = 0, j = 0;
    for (const auto& [ai, bj] : chain) {
        minimal = alignSequences(
                      ai - i, bj - j, [&](std::size_t x, std::size_t y) { return equal(a[i + x], b[j + y]); },
                      m_options.maxEdits, ops) &&
                  minimal;
        if (ai < a.size()) ops.push_back(EditOp::Equal);
        i = ai + 1;
        j = bj + 1;
    }
    return minimal;
}

void Comparer::slideToBlocks(std::vector<EditOp>& ops, std::size_t aFirst, std::size_t bFirst) const {
    auto balanced = [](const std::vector<Event>& buf, std::size_t from, std::size_t count) {
        long depth = 0;
        for (std::size_t i = from; i < from + count; ++i) {
            if (buf[i].role == BlockRole::Begin) ++depth;
            else if (buf[i].role == BlockRole::End && --depth < 0) return false;
        }
        return depth == 0;
    };
    std::size_t i = aFirst, j = bFirst, k = 0;
    while (k < ops.size()) {
        if (ops[k] == EditOp::Equal) {
            ++i, ++j, ++k;
            continue;
        }
        std::size_t end = k;
        while (end < ops.size() && ops[end] == ops[k]) ++end;
        const bool removal = ops[k] == EditOp::Delete;
        const std::size_t length = end - k;
        if (end < ops.size() && ops[end] != EditOp::Equal) {   // a mixed hunk: left as aligned
            for (std::size_t n = k; n < end; ++n) removal ? ++i : ++j;
            k = end;
            continue;
        }
        const std::vector<Event>& buf = removal ? m_a.buf : m_b.buf;
        const std::size_t start = removal ? i : j;
        if (!balanced(buf, start, length)) {
            // Equal neighbours the run may slide over: up (before it) and down (after it).
            std::size_t up = 0, down = 0;
            while (up < kMaxSlide && up < k && ops[k - 1 - up] == EditOp::Equal && start > up &&
                   equal(buf[start - 1 - up], buf[start + length - 1 - up]))
                ++up;
            while (down < kMaxSlide && end + down < ops.size() && ops[end + down] == EditOp::Equal &&
                   start + length + down < buf.size() && equal(buf[start + down], buf[start + length + down]))
                ++down;
            for (std::size_t shift = 0; shift <= up + down; ++shift) {
                const std::size_t at = start - up + shift;
                if (shift == up || !balanced(buf, at, length)) continue;
                // Rewrite [k - up, end + down): `shift` equals, the run, then the other equals.
                std::fill(ops.begin() + static_cast<std::ptrdiff_t>(k - up),
                          ops.begin() + static_cast<std::ptrdiff_t>(end + down), EditOp::Equal);
                std::fill(ops.begin() + static_cast<std::ptrdiff_t>(k - up + shift),
                          ops.begin() + static_cast<std::ptrdiff_t>(k - up + shift + length), removal ? EditOp::Delete : EditOp::Insert);
                break;
            }
            // Walk back over the `up` equals, then across the rewritten region.
            k -= up;
            i -= up;
            j -= up;
            // Walk the region again without sliding it twice.
            const std::size_t stop = end + down;
            while (k < stop) {
                if (ops[k] != EditOp::Insert) ++i;
                if (ops[k] != EditOp::Delete) ++j;
                ++k;
            }
            continue;
        }
        for (std::size_t n = k; n < end; ++n) removal ? ++i : ++j;
        k = end;
    }
}

void Comparer::units(const std::vector<Event>& buf, std::size_t first, std::size_t count, std::size_t hunk,
                     std::vector<Unit>& out, std::vector<std::size_t>& ids) {
    std::size_t i = first;
    const std::size_t end = first + count;
    while (i < end) {
        Unit u;
        u.first = u.last = i;
        u.hunk = hunk;
        u.hash = buf[i].hash;
        if (buf[i].role == BlockRole::Begin) {
            std::size_t depth = 0, j = i;
            for (; j < end; ++j) {
                if (buf[j].role == BlockRole::Begin) ++depth;
                else if (buf[j].role == BlockRole::End && --depth == 0) break;
            }
            if (j < end) {
                u.block = true;
                u.last = j;
                std::uint64_t h = 0xBB67AE8584CAA73Bull;
                for (std::size_t k = i; k <= j; ++k) h = (h ^ buf[k].hash) * 0x9E3779B97F4A7C15ull;
                u.hash = h;
                // The identifier, from a direct child `Attribute "identifier"`.
                depth = 0;
                for (std::size_t k = i + 1; k < j; ++k) {
                    if (buf[k].role == BlockRole::Begin) ++depth;
                    else if (buf[k].role == BlockRole::End) --depth;
                    else if (depth == 0 && buf[k].identifier) {
                        u.identifier = buf[k].label;
                        break;
                    }
                }
            }
        }
        i = u.last + 1;
        ids.push_back(out.size());
        out.push_back(std::move(u));
    }
}

void Comparer::reportScript(std::size_t aFirst, std::size_t bFirst, const std::vector<EditOp>& ops) {
    std::vector<Hunk> hunks;
    std::size_t i = aFirst, j = bFirst, k = 0;
    while (k < ops.size()) {
        if (ops[k] == EditOp::Equal) {
            ++i, ++j, ++k;
            continue;
        }
        Hunk h;
        h.aFirst = i;
        h.bFirst = j;
        for (; k < ops.size() && ops[k] != EditOp::Equal; ++k) {
            if (ops[k] == EditOp::Delete) ++i, ++h.aCount;
            else ++j, ++h.bCount;
        }
        hunks.push_back(std::move(h));
    }
    if (hunks.empty()) return;
    std::vector<Unit> au, bu;
    for (std::size_t h = 0; h < hunks.size(); ++h) {
        units(m_a.buf, hunks[h].aFirst, hunks[h].aCount, h, au, hunks[h].aUnits);
        units(m_b.buf, hunks[h].bFirst, hunks[h].bCount, h, bu, hunks[h].bUnits);
    }
    auto pair = [&](std::size_t x, std::size_t y, bool moved) {
        au[x].partner = static_cast<long>(y);
        bu[y].partner = static_cast<long>(x);
        au[x].moved = bu[y].moved = moved;
    };
    // Candidates are looked up by key, in order, so pairing stays linear in the units.
    using Queues = std::unordered_map<std::string, std::deque<std::size_t>>;
    auto kindKey = [](const Event& e, bool block) {
        return std::string(1, block ? 'b' : e.comment ? 'c' : 'r') + std::to_string(static_cast<unsigned>(e.id));
    };
    // Blocks by identifier, anywhere in the window.
    Queues byName;
    for (std::size_t y = 0; y < bu.size(); ++y)
        if (bu[y].block && !bu[y].identifier.empty())
            byName[kindKey(m_b.buf[bu[y].first], true) + bu[y].identifier].push_back(y);
    for (std::size_t x = 0; x < au.size(); ++x) {
        if (!au[x].block || au[x].identifier.empty()) continue;
        auto it = byName.find(kindKey(m_a.buf[au[x].first], true) + au[x].identifier);
        if (it == byName.end() || it->second.empty()) continue;
        const std::size_t y = it->second.front();
        it->second.pop_front();
        pair(x, y, au[x].hunk != bu[y].hunk);
    }
    // Blocks with the same content in another hunk: moved.
    std::unordered_map<std::uint64_t, std::deque<std::size_t>> byContent;
    for (std::size_t y = 0; y < bu.size(); ++y)
        if (bu[y].block && bu[y].partner < 0) byContent[bu[y].hash].push_back(y);
    for (std::size_t x = 0; x < au.size(); ++x) {
        if (!au[x].block || au[x].partner >= 0) continue;
        auto it = byContent.find(au[x].hash);
        if (it == byContent.end()) continue;
        auto& q = it->second;
        while (!q.empty() && bu[q.front()].partner >= 0) q.pop_front();
        // Equal hashes are checked; a collision (or a tolerance's float-blind hash) is skipped.
        for (auto y = q.begin(); y != q.end(); ++y)
            if (bu[*y].partner < 0 && unitsEqual(au[x], bu[*y])) {
                pair(x, *y, true);
                q.erase(y);
                break;
            }
    }
    // In each hunk: blocks of one kind in order, then requests of one kind in order. Blocks
    // that both have identifiers were matched by name above: another name is another block.
    for (const Hunk& h : hunks) {
        Queues byKind;
        for (std::size_t y : h.bUnits)
            if (bu[y].partner < 0) byKind[kindKey(m_b.buf[bu[y].first], bu[y].block)].push_back(y);
        for (std::size_t x : h.aUnits) {
            if (au[x].partner >= 0) continue;
            auto it = byKind.find(kindKey(m_a.buf[au[x].first], au[x].block));
            if (it == byKind.end()) continue;
            auto& q = it->second;
            while (!q.empty() && (bu[q.front()].partner >= 0 ||
                                  (au[x].block && !au[x].identifier.empty() && !bu[q.front()].identifier.empty())))
                q.pop_front();
            if (q.empty()) continue;
            pair(x, q.front(), false);
            q.pop_front();
        }
    }
    // Report hunk by hunk: A's units (removed, changed, moved), then B's unpaired ones.
    for (const Hunk& h : hunks) {
        const std::size_t bNeighbour = h.bFirst;
        for (std::size_t x : h.aUnits) {
            const Unit& u = au[x];
            if (u.partner < 0) {
                if (u.block) blockChange(ChangeKind::BlockRemoved, u, true, bNeighbour);
                else requestChange(m_a.buf[u.first].comment ? ChangeKind::CommentRemoved : ChangeKind::RequestRemoved,
                                   m_a.buf[u.first], true, bNeighbour);
                continue;
            }
            const Unit& v = bu[static_cast<std::size_t>(u.partner)];
            if (u.block) {
                if (u.moved) blockChange(ChangeKind::BlockMoved, u, true, v.first, &v);
                compareBlocks(u, v);
            } else {
                compareRequests(m_a.buf[u.first], m_b.buf[v.first]);
            }
        }
        for (std::size_t y : h.bUnits) {
            const Unit& v = bu[y];
            if (v.partner >= 0) continue;
            if (v.block) blockChange(ChangeKind::BlockAdded, v, false, h.aFirst);
            else requestChange(m_b.buf[v.first].comment ? ChangeKind::CommentAdded : ChangeKind::RequestAdded,
                               m_b.buf[v.first], false, h.aFirst);
        }
    }
}

void Comparer::compareBlocks(const Unit& x, const Unit& y) {
    if (!equal(m_a.buf[x.first], m_b.buf[y.first])) compareRequests(m_a.buf[x.first], m_b.buf[y.first]);
    const std::size_t aFirst = x.first + 1, aCount = x.last - x.first - 1;
    const std::size_t bFirst = y.first + 1, bCount = y.last - y.first - 1;
    std::vector<EditOp> ops;
    alignSequences(
        aCount, bCount, [&](std::size_t i, std::size_t j) { return equal(m_a.buf[aFirst + i], m_b.buf[bFirst + j]); },
        m_options.maxEdits, ops);
    slideToBlocks(ops, aFirst, bFirst);
    reportScript(aFirst, bFirst, ops);
}

Change Comparer::base(ChangeKind kind, const Event* x, const Event* y, std::size_t aAt, std::size_t bAt) {
    Change c;
    c.kind = kind;
    const Event* ax = x ? x : aAt < m_a.buf.size() ? &m_a.buf[aAt] : nullptr;
    const Event* by = y ? y : bAt < m_b.buf.size() ? &m_b.buf[bAt] : nullptr;
    if (ax) c.a = m_a.position(ax->range);
    if (by) c.b = m_b.position(by->range);
    return c;
}

void Comparer::requestChange(ChangeKind kind, const Event& e, bool inA, std::size_t neighbour) {
    Change c = inA ? base(kind, &e, nullptr, 0, neighbour) : base(kind, nullptr, &e, neighbour, 0);
    c.path = pathText(e.node.get());
    if (e.comment) {
        c.request = "##";
        (inA ? c.oldValue : c.newValue) = commentText(e.key);
    } else {
        c.request = std::string(requestName(e.id));
        if (e.role == BlockRole::End && e.node) c.path = pathText(e.node->parent.get());
    }
    emit(std::move(c));
}

void Comparer::blockChange(ChangeKind kind, const Unit& u, bool inA, std::size_t neighbour, const Unit* other) {
    const std::vector<Event>& buf = inA ? m_a.buf : m_b.buf;
    const Event& e = buf[u.first];
    Change c = inA ? base(kind, &e, other ? &m_b.buf[other->first] : nullptr, 0, neighbour)
                   : base(kind, nullptr, &e, neighbour, 0);
    c.path = e.node ? pathText(e.node->parent.get()) : std::string();
    c.request = std::string(requestName(e.id));
    c.what = e.node ? e.node->label : c.request;
    c.requests = u.last - u.first + 1;
    emit(std::move(c));
}

void Comparer::valueChange(ChangeKind kind, const Event& x, const Event& y, std::string what, const ValueView& vx,
                           const ValueView& vy) {
    Change c = base(kind, &x, &y, 0, 0);
    c.path = pathText(x.node.get());
    c.request = std::string(requestName(x.id));
    c.what = std::move(what);
    c.elements = std::max(vx.count, vy.count);
    if (vx.kind != vy.kind || vx.count != vy.count) {
        c.differing = c.elements;
        c.elements = 0;   // sizes differ: the whole values are shown
        c.oldValue = spellValue(vx);
        c.newValue = spellValue(vy);
        emit(std::move(c));
        return;
    }
    bool first = true;
    std::uint64_t maxUlps = 0;
    auto differs = [&](std::size_t i, bool d) {
        if (!d) return;
        ++c.differing;
        if (first) c.firstIndex = i;
        first = false;
    };
    if (vx.kind == 's') {
        const auto sx = vx.strings(), sy = vy.strings();
        for (std::size_t i = 0; i < sx.size(); ++i) differs(i, sx[i] != sy[i]);
    } else if (vx.kind == 'f') {
        for (std::size_t i = 0; i < vx.count; ++i) {
            const float fx = vx.floatAt(i), fy = vy.floatAt(i);
            const bool d = !m_options.tolerance.equal(fx, fy);
            differs(i, d);
            if (d) maxUlps = std::max(maxUlps, ulpDistance(fx, fy));
        }
        if (c.differing) c.ulps = maxUlps;
    } else {
        for (std::size_t i = 0; i < vx.count; ++i) differs(i, vx.intAt(i) != vy.intAt(i));
    }
    if (c.differing == 0) return;   // within the tolerance
    if (vx.count <= 8) {
        c.oldValue = spellValue(vx);
        c.newValue = spellValue(vy);
    } else {
        c.oldValue = spellElement(vx, c.firstIndex);
        c.newValue = spellElement(vy, c.firstIndex);
    }
    emit(std::move(c));
}

void Comparer::compareRequests(const Event& x, const Event& y) {
    if (x.comment) {
        Change c = base(ChangeKind::CommentRemoved, &x, &y, 0, 0);
        c.path = pathText(x.node.get());
        c.request = "##";
        c.oldValue = commentText(x.key);
        emit(std::move(c));
        c = base(ChangeKind::CommentAdded, &x, &y, 0, 0);
        c.path = pathText(y.node.get());
        c.request = "##";
        c.newValue = commentText(y.key);
        emit(std::move(c));
        return;
    }
    const CallView cx = decodeKey(x.key), cy = decodeKey(y.key);
    const ValueView none{'e', 0, nullptr, 0};
    const std::size_t nargs = std::max(cx.args.size(), cy.args.size());
    for (std::size_t i = 0; i < nargs; ++i) {
        const ValueView& vx = i < cx.args.size() ? cx.args[i] : none;
        const ValueView& vy = i < cy.args.size() ? cy.args[i] : none;
        if (i >= cx.args.size() || i >= cy.args.size() || !valuesEqual(vx, vy, m_options.tolerance))
            valueChange(ChangeKind::ArgumentChanged, x, y, "argument " + std::to_string(i + 1), vx, vy);
    }
    auto paramName = [](std::string_view name) {
        return "parameter " + shortText(name);
    };
    auto whole = [&](ChangeKind kind, const ParamView& p, bool inA) {
        Change c = base(kind, &x, &y, 0, 0);
        c.path = pathText(x.node.get());
        c.request = std::string(requestName(x.id));
        c.what = paramName(p.name);
        (inA ? c.oldValue : c.newValue) = spellValue(p.value);
        emit(std::move(c));
    };
    std::size_t i = 0, j = 0;
    while (i < cx.params.size() || j < cy.params.size()) {
        if (j == cy.params.size() || (i < cx.params.size() && cx.params[i].name < cy.params[j].name)) {
            whole(ChangeKind::ParameterRemoved, cx.params[i++], true);
        } else if (i == cx.params.size() || cy.params[j].name < cx.params[i].name) {
            whole(ChangeKind::ParameterAdded, cy.params[j++], false);
        } else {
            const ParamView &p = cx.params[i++], &q = cy.params[j++];
            if (p.type != q.type) {
                Change c = base(ChangeKind::DeclarationChanged, &x, &y, 0, 0);
                c.path = pathText(x.node.get());
                c.request = std::string(requestName(x.id));
                c.what = paramName(p.name);
                appendDisplayText(c.oldValue, p.type);
                appendDisplayText(c.newValue, q.type);
                emit(std::move(c));
            }
            if (!valuesEqual(p.value, q.value, m_options.tolerance))
                valueChange(ChangeKind::ParameterChanged, x, y, paramName(p.name), p.value, q.value);
        }
    }
}

}  // namespace

Summary compare(Input& a, Input& b, const Options& options, ChangeSink& sink, DiagnosticEngine& diags) {
    Comparer comparer(a, b, options, sink, diags);
    return comparer.run();
}

}  // namespace rib::diff
