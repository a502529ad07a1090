// SPDX-License-Identifier: Apache-2.0
// Lossless document mode: every token and comment with its source text and range, grouped
// into requests, for the formatter: streamed item by item (DocumentReader) or whole
// (parseDocument). Values are not bound and archives are not followed.
#include "rib/document.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "budget.hpp"
#include "rib/buffer_memory.hpp"
#include "rib/lexer.hpp"
#include "rib/spelling.hpp"

namespace rib {

std::string_view toString(SyntaxKind k) {
    switch (k) {
        case SyntaxKind::RequestName: return "request name";
        case SyntaxKind::Integer: return "integer";
        case SyntaxKind::Real: return "real";
        case SyntaxKind::String: return "string";
        case SyntaxKind::ArrayBegin: return "'['";
        case SyntaxKind::ArrayEnd: return "']'";
        case SyntaxKind::FloatArray: return "float array";
        case SyntaxKind::Comment: return "comment";
        case SyntaxKind::StructureComment: return "structure comment";
        case SyntaxKind::Invalid: return "invalid";
    }
    return "?";
}

namespace {

/// Reserves room for `n` elements without throwing (a smaller estimate, then none, if the
/// address space is short) and asks for transparent huge pages on the buffer: a document
/// of a 50 MB scene is ~400 MB of tokens, and 4 KiB page faults cost more than the lexing
/// (THP is usually in `madvise` mode, so nothing happens without asking).
template <class T>
void reserveLarge(std::vector<T>& v, std::size_t n) {
    try {
        v.reserve(n);
    } catch (const std::bad_alloc&) {
        try {
            v.reserve(n / 4);
        } catch (const std::bad_alloc&) {
            return;
        }
    }
    adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

/// The whole decoded input as one window.
class ViewStream final : public SourceStream {
public:
    explicit ViewStream(std::string_view d) : m_data(d) {}
    std::string_view data() const override { return m_data; }
    std::uint64_t base() const override { return 0; }
    bool fill(std::uint64_t) override { return false; }
    const std::string& error() const override { return m_error; }

private:
    std::string_view m_data;
    std::string m_error;
};

SyntaxKind syntaxKind(TokenKind k) {
    switch (k) {
        case TokenKind::Name: return SyntaxKind::RequestName;
        case TokenKind::Integer: return SyntaxKind::Integer;
        case TokenKind::Real: return SyntaxKind::Real;
        case TokenKind::String: return SyntaxKind::String;
        case TokenKind::ArrayBegin: return SyntaxKind::ArrayBegin;
        case TokenKind::ArrayEnd: return SyntaxKind::ArrayEnd;
        case TokenKind::FloatArray: return SyntaxKind::FloatArray;
        case TokenKind::Comment: return SyntaxKind::Comment;
        case TokenKind::StructureComment: return SyntaxKind::StructureComment;
        default: return SyntaxKind::Invalid;
    }
}

/// One positional or parameter value: a scalar token, or `[` ... `]`, or a float array.
struct Group {
    std::uint32_t token;   // index of its first token
    bool array;
    bool numeric;          // numbers (or an empty array)
    bool string;           // a string scalar or string array
    std::uint32_t count;
};

bool tailStarts(const ArgSpec& spec, const Group& g) {
    switch (spec.kind) {
        case ArgKind::StringArray: return g.array && (g.string || g.count == 0);
        case ArgKind::IntArray:
        case ArgKind::FloatArray: return g.array && (g.numeric || g.count == 0);
        case ArgKind::String: return false;
        default: return g.numeric;
    }
}

/// How many groups are positional arguments of `info` (the rest is the parameter list).
std::size_t positionalGroups(const RequestInfo& info, const std::vector<Group>& gs, std::uint32_t colorSamples) {
    std::size_t r = 0;
    for (std::size_t a = 0; a < info.args.size() && r < gs.size(); ++a) {
        const ArgSpec& spec = info.args[a];
        const bool tailHead = spec.optional && (a == 0 || !info.args[a - 1].optional);
        if (tailHead && !tailStarts(spec, gs[r])) break;
        const Group& g = gs[r];
        const bool stringSlot = spec.kind == ArgKind::String || spec.kind == ArgKind::Handle ||
                                spec.kind == ArgKind::StringArray || spec.kind == ArgKind::Basis;
        if (!g.array && g.string && !stringSlot && info.params != ParamListKind::No) break;
        std::uint32_t n = 1;
        switch (spec.kind) {
            case ArgKind::Floats: n = spec.count; break;
            case ArgKind::Color: n = colorSamples; break;
            case ArgKind::Matrix: n = 16; break;
            case ArgKind::Bound: n = 6; break;
            case ArgKind::Basis: n = g.string ? 1 : 16; break;
            default: break;
        }
        if (g.array || n <= 1) {
            ++r;
            continue;
        }
        std::size_t k = r;
        while (k < gs.size() && k - r < n && !gs[k].array && gs[k].numeric) ++k;
        r = k;
    }
    return r;
}


/// Groups lexer tokens into requests and reports the syntax errors, for both the whole
/// Document and the streaming reader. Indices are the caller's token indices.
class Grouper {
public:
    enum class Role : std::uint8_t {
        Comment,   ///< a comment: inside the open request if a value follows, else between
        Request,   ///< a request name: the previous request, if any, was closed (closed())
        Value,     ///< part of the open request
        Lone,      ///< a token outside any request
    };
    struct Closed {
        std::optional<RequestId> id;
        std::uint32_t firstToken = 0, endToken = 0, paramsBegin = 0;
    };
    using Report = void (*)(void* ctx, DiagCode, const SourceRange&, std::string);

    Grouper(FileId file, Report sink, void* ctx) : m_file(file), m_report(sink), m_ctx(ctx) {}

    /// A binary real, or an element of a binary float array (`floats`), that is NaN has no
    /// ASCII spelling: RIB has no NaN literal, so the document cannot be written as text.
    void checkBinaryNaN(const Token& t, std::span<const float> floats = {}) {
        const bool nan = t.kind == TokenKind::FloatArray
                             ? std::any_of(floats.begin(), floats.end(), [](float f) { return !hasRibSpelling(f); })
                             : t.kind == TokenKind::Real && !hasRibSpelling(t.f);
        if (nan)
            report(DiagCode::NanInAscii, t.range(m_file),
                   "a binary NaN has no ASCII spelling (RIB has no NaN literal), so the file cannot be written as text");
    }

    /// Classifies one token occupying the caller's indices [first, last] (a binary float
    /// array may occupy several).
    Role feed(const Token& t, const Lexer& lexer, std::uint32_t first, std::uint32_t last) {
        // The common case first: a number or string inside the open request's array.
        if (m_open && m_inArray && (t.kind == TokenKind::Integer || t.kind == TokenKind::Real)) {
            m_lastValue = last;
            if (m_arrayString) report(DiagCode::MixedArray, t.range(m_file), "array mixes strings and numbers");
            m_arrayNumeric = true;   // the group's flags already say what it holds
            ++m_groups.back().count;
            return Role::Value;
        }
        return feedSlow(t, lexer, first, last);
    }

private:
    Role feedSlow(const Token& t, const Lexer& lexer, std::uint32_t first, std::uint32_t last) {
        const SourceRange range = t.range(m_file);
        switch (t.kind) {
            case TokenKind::Comment:
            case TokenKind::StructureComment: return Role::Comment;
            case TokenKind::Name: {
                m_closed = close();
                m_id = t.knownRequest ? std::optional<RequestId>(t.request) : std::nullopt;
                m_first = first;
                m_lastValue = last;
                m_open = true;
                m_strayReported = false;
                if (!t.knownRequest) {
                    std::string name(lexer.nameText(t));
                    std::string msg = "unknown request '" + name + "'";
                    if (const RequestInfo* s = suggestRequest(name)) msg += "; did you mean '" + std::string(s->name) + "'?";
                    report(DiagCode::UnknownRequest, range, std::move(msg));
                }
                return Role::Request;
            }
            case TokenKind::Invalid:
                report(t.error, range, lexer.errorMessage(t));
                if (!m_open) return Role::Lone;
                m_lastValue = last;
                return Role::Value;
            default: break;
        }
        if (!m_open) {
            if (!m_strayReported) {
                report(DiagCode::UnexpectedToken, range, "expected a request name, found " + std::string(toString(t.kind)));
                m_strayReported = true;
            }
            return Role::Lone;
        }
        m_lastValue = last;
        switch (t.kind) {
            case TokenKind::ArrayBegin:
                if (m_inArray) {
                    report(DiagCode::NestedArray, range, "arrays cannot be nested");
                    return Role::Value;
                }
                m_inArray = true;
                m_arrayString = m_arrayNumeric = false;
                m_arrayRange = range;
                m_groups.push_back({first, true, true, false, 0});
                return Role::Value;
            case TokenKind::ArrayEnd:
                if (!m_inArray) {
                    report(DiagCode::UnbalancedBracket, range, "']' without a matching '['");
                    return Role::Value;
                }
                m_inArray = false;
                return Role::Value;
            case TokenKind::FloatArray:
                if (m_inArray) {
                    report(DiagCode::NestedArray, range, "a binary float array inside '[' ']' nests arrays");
                    return Role::Value;
                }
                m_groups.push_back({first, true, true, false, t.valueSize});
                return Role::Value;
            default: break;
        }
        const bool isString = t.kind == TokenKind::String;
        if (m_inArray) {
            Group& g = m_groups.back();
            if ((isString && m_arrayNumeric) || (!isString && m_arrayString))
                report(DiagCode::MixedArray, range, "array mixes strings and numbers");
            m_arrayString |= isString;
            m_arrayNumeric |= !isString;
            g.string = m_arrayString;
            g.numeric = !m_arrayString;
            ++g.count;
        } else {
            m_groups.push_back({first, false, !isString, isString, 1});
        }
        return Role::Value;
    }

public:
    /// Ends the open request (at a request name or the end of input).
    std::optional<Closed> close() {
        if (!m_open) return std::nullopt;
        if (m_inArray) {
            report(DiagCode::UnbalancedBracket, m_arrayRange, "array is not closed");
            m_inArray = false;
        }
        Closed c;
        c.id = m_id;
        c.firstToken = m_first;
        c.endToken = m_lastValue + 1;
        c.paramsBegin = c.endToken;
        if (m_id) {
            const RequestInfo& info = requestInfo(*m_id);
            std::size_t pos = positionalGroups(info, m_groups, m_colorSamples);
            if (pos < m_groups.size()) c.paramsBegin = m_groups[pos].token;
            if (*m_id == RequestId::ColorSamples && !m_groups.empty() && m_groups[0].array && m_groups[0].count > 0 &&
                m_groups[0].count % 3 == 0)
                m_colorSamples = m_groups[0].count / 3;
        }
        m_open = false;
        m_groups.clear();
        return c;
    }

    /// Inside the open request's array of numbers (where a run of numbers may be fed at once).
    bool inNumericArray() const { return m_open && m_inArray && !m_arrayString; }
    /// `count` more numbers of the numeric array, the last at index `last`.
    void feedNumbers(std::uint32_t count, std::uint32_t last) {
        m_lastValue = last;
        m_arrayNumeric = true;
        m_groups.back().count += count;
    }

    /// The request closed by the last Role::Request, if one was open.
    const std::optional<Closed>& closed() const { return m_closed; }
    bool open() const { return m_open; }
    std::uint32_t lastValue() const { return m_lastValue; }
    /// The caller moved its tokens down by `delta` indices (only the open request's name
    /// and later tokens remain).
    void rebase(std::uint32_t delta) {
        m_first -= delta;
        m_lastValue -= delta;
        for (Group& g : m_groups) g.token -= delta;
    }

private:
    void report(DiagCode code, const SourceRange& r, std::string msg) { m_report(m_ctx, code, r, std::move(msg)); }

    FileId m_file;
    Report m_report;
    void* m_ctx;
    bool m_open = false;
    std::optional<RequestId> m_id;
    std::uint32_t m_first = 0;
    std::uint32_t m_lastValue = 0;
    std::vector<Group> m_groups;
    bool m_inArray = false;
    bool m_arrayString = false, m_arrayNumeric = false;
    SourceRange m_arrayRange;
    std::uint32_t m_colorSamples = 3;
    bool m_strayReported = false;
    std::optional<Closed> m_closed;
};

/// A binary token's ASCII spelling (the Document's and the streaming reader's).
std::string binarySpelling(const Token& t, const Lexer& lexer) {
    switch (t.kind) {
        case TokenKind::Name: return std::string(lexer.nameText(t));
        case TokenKind::Integer: return intText(t.i);
        case TokenKind::Real: return realText(t.f);   // ±1e39 for an infinity; a NaN is reported
        case TokenKind::String: return quoted(lexer.stringValue(t));
        default: return {};
    }
}

}  // namespace

Document parseDocument(SourceManager& sources, FileId file, DiagnosticEngine& diags) {
    Document doc;
    doc.file = file;
    std::string err;
    std::optional<std::string_view> all = sources.contents(file, &err);
    if (!all) {
        diags.report(sources.compression(file) == Compression::Gzip ? DiagCode::GzipError : DiagCode::ReadError,
                     SourceRange{file, 1, 1, 0, 0}, err);
        doc.hasErrors = true;
        return doc;
    }
    // Reserve once from the input size instead of doubling (each regrowth copies the array
    // and touches fresh pages): mesh data runs ~7 bytes a token, so a byte count / 5
    // rarely regrows, and capacity never touched costs address space, not memory.
    reserveLarge(doc.tokens, all->size() / 5 + 64);
    reserveLarge(doc.requests, all->size() / 256 + 16);
    ViewStream stream(*all);
    Lexer lexer(stream, file);
    struct Ctx {
        DiagnosticEngine& diags;
        Document& doc;
    } ctx{diags, doc};
    Grouper grouper(file, [](void* c, DiagCode code, const SourceRange& r, std::string msg) {
        auto& x = *static_cast<Ctx*>(c);
        x.diags.report(code, r, std::move(msg));
        if (diagInfo(code).severity >= Severity::Error) x.doc.hasErrors = true;
    }, &ctx);
    auto closeRequest = [&](const std::optional<Grouper::Closed>& c) {
        if (!c) return;
        SyntaxRequest& req = doc.requests.back();
        req.endToken = c->endToken;
        req.paramsBegin = c->paramsBegin;
        req.range.end = doc.tokens[req.endToken - 1].range.end;
    };

    for (;;) {
        const Token& t = lexer.next();
        if (t.kind == TokenKind::End) {
            doc.trailingNewlines = t.newlinesBefore;
            break;
        }
        SyntaxToken st;
        st.kind = syntaxKind(t.kind);
        st.binary = t.binary;
        st.newlinesBefore = t.newlinesBefore;
        st.range = t.range(file);
        if (!t.binary || t.kind == TokenKind::Invalid) {
            st.text = lexer.bytes(t.begin, t.end);
        } else if (t.kind == TokenKind::FloatArray) {
            std::vector<float> v(t.valueSize);
            lexer.floatArray(t, v.data());
            grouper.checkBinaryNaN(t, v);
            std::string s = "[";
            for (std::size_t k = 0; k < v.size(); ++k) {
                if (k) s += ' ';
                s += realText(v[k]);   // `[4.0 -0.0]`: elements must re-lex as reals
            }
            s += ']';
            st.text = doc.ownedText.emplace_back(std::move(s));
        } else {
            grouper.checkBinaryNaN(t);
            st.text = doc.ownedText.emplace_back(binarySpelling(t, lexer));
        }
        const auto index = static_cast<std::uint32_t>(doc.tokens.size());
        doc.tokens.push_back(st);
        lexer.clearScratch();
        if (grouper.feed(t, lexer, index, index) == Grouper::Role::Request) {
            closeRequest(grouper.closed());
            SyntaxRequest req;
            if (t.knownRequest) req.id = t.request;
            req.firstToken = index;
            req.range = st.range;
            doc.requests.push_back(req);
        }
    }
    closeRequest(grouper.close());
    if (!lexer.streamError().empty()) {   // a mapped or memory input has none; kept for safety
        diags.report(sources.compression(file) == Compression::Gzip ? DiagCode::GzipError : DiagCode::ReadError,
                     SourceRange{file, lexer.line(), 1, lexer.offset(), lexer.offset()}, lexer.streamError());
        doc.hasErrors = true;
    }
    return doc;
}

// ---------------------------------------------------------------------------------------
// Streaming reader

namespace {

/// The reader's token storage: a vector whose growth neither zero-fills nor checks capacity
/// per token on the number-run path (room is made for a block of tokens at once). Big
/// requests make it megabytes: buffer memory (huge pages where available).
class TokenBuffer {
public:
    std::size_t size() const { return m_size; }
    std::size_t capacity() const { return m_storage.capacity(); }
    bool empty() const { return m_size == 0; }
    ItemToken* data() { return m_storage.data(); }
    const ItemToken* data() const { return m_storage.data(); }
    ItemToken& operator[](std::size_t k) { return data()[k]; }
    ItemToken& back() { return data()[m_size - 1]; }
    void clear() { m_size = 0; }
    /// Room for `n` more tokens; returns where the next one goes.
    ItemToken* reserveMore(std::size_t n) {
        if (capacity() - m_size < n) m_storage.grow(std::max({m_size + n, capacity() * 2, std::size_t{1024}}), m_size);
        return data() + m_size;
    }
    /// Keeps the tokens written through reserveMore() up to `end`.
    void commit(const ItemToken* end) { m_size = static_cast<std::size_t>(end - data()); }
    void push_back(const ItemToken& t) { *reserveMore(1) = t, ++m_size; }
    ItemToken& emplace_back() {
        ItemToken* t = reserveMore(1);
        *t = ItemToken{};
        ++m_size;
        return *t;
    }
    void resize(std::size_t n) { m_size = std::min(m_size, n); }   // shrinking only
    void assign(const ItemToken& t) {
        m_size = 0;
        push_back(t);
    }
    void eraseFront(std::size_t n) {
        std::memmove(data(), data() + n, (m_size - n) * sizeof(ItemToken));
        m_size -= n;
    }

private:
    RawBuffer<ItemToken> m_storage;
    std::size_t m_size = 0;
};

}  // namespace

struct DocumentReader::Impl {
    /// Where a token sits in the source: kept for the tokens that may start or end an item.
    struct Pos {
        std::uint64_t begin = 0, end = 0;
        std::uint32_t line = 0;
        std::uint32_t newlines = 0;
    };

    Impl(SourceManager& src, FileId id, DiagnosticEngine& engine, LexOptions options)
        : sources(src),
          file(id),
          diags(engine),
          stream(src.stream(id)),
          lexer(*stream, id, options),
          grouper(id, [](void* c, DiagCode code, const SourceRange& r, std::string msg) {
              auto& x = *static_cast<Impl*>(c);
              x.diags.report(code, r, std::move(msg));
              if (diagInfo(code).severity >= Severity::Error) x.hasErrors = true;
          }, this) {}

    void push(SyntaxKind kind, const Token& t, std::uint64_t offset, std::uint32_t size, bool owned,
              std::uint32_t newlines) {
        ItemToken it;
        it.offset = offset;
        it.size = size;
        it.kind = kind;
        it.flags = static_cast<std::uint8_t>((t.binary ? ItemToken::Binary : 0) | (owned ? ItemToken::Owned : 0));
        it.newlinesBefore = static_cast<std::uint16_t>(std::min<std::uint32_t>(newlines, 0xFFFF));
        tokens.push_back(it);
    }
    void pushOwned(SyntaxKind kind, const Token& t, std::string_view text, std::uint32_t newlines) {
        const std::size_t at = spellings.size();
        spellings.append(text);
        push(kind, t, at, static_cast<std::uint32_t>(text.size()), true, newlines);
    }

    /// Appends the token's ItemTokens; returns the index of the last one.
    std::uint32_t store(const Token& t) {
        const SyntaxKind kind = syntaxKind(t.kind);
        if (!t.binary) {
            ItemToken& it = tokens.emplace_back();
            it.offset = t.begin;
            it.size = static_cast<std::uint32_t>(t.end - t.begin);
            it.kind = kind;
            it.newlinesBefore = static_cast<std::uint16_t>(std::min<std::uint32_t>(t.newlinesBefore, 0xFFFF));
            if (t.store == StringStore::Scratch) lexer.clearScratch();
            return static_cast<std::uint32_t>(tokens.size() - 1);
        }
        if (t.kind == TokenKind::Invalid) {
            push(kind, t, t.begin, static_cast<std::uint32_t>(t.end - t.begin), false, t.newlinesBefore);
        } else if (t.kind == TokenKind::FloatArray) {
            floats.resize(t.valueSize);
            lexer.floatArray(t, floats.data());
            grouper.checkBinaryNaN(t, floats);
            pushOwned(SyntaxKind::ArrayBegin, t, "[", t.newlinesBefore);
            for (float f : floats) pushOwned(SyntaxKind::Real, t, realText(f), 0);   // `4.0`, `-0.0`
            pushOwned(SyntaxKind::ArrayEnd, t, "]", 0);
        } else {
            grouper.checkBinaryNaN(t);
            pushOwned(kind, t, binarySpelling(t, lexer), t.newlinesBefore);
        }
        if (t.binary) binary = true;
        lexer.clearScratch();
        return static_cast<std::uint32_t>(tokens.size() - 1);
    }

    DocumentItem makeItem(std::uint32_t first, std::uint32_t end, const Pos& a, const Pos& b) const {
        DocumentItem item;
        item.tokens = std::span<const ItemToken>(tokens.data() + first, end - first);
        item.paramsBegin = end - first;
        item.begin = a.begin;
        item.end = b.end;
        item.firstLine = a.line;
        item.lastLine = b.line;
        item.newlinesBefore = a.newlines;
        return item;
    }

    /// Queues the closed request and the tokens after it (which are lone items).
    void queueClosed(const Grouper::Closed& c, std::uint32_t tailEnd) {
        DocumentItem item = makeItem(c.firstToken, c.endToken, namePos, Pos{0, lastValueEnd, lastValueLine, 0});
        item.id = c.id;
        item.request = true;
        item.paramsBegin = c.paramsBegin - c.firstToken;
        ready.push_back(item);
        for (std::uint32_t k = c.endToken; k < tailEnd; ++k) {
            const Pos& p = tail[k - c.endToken];
            ready.push_back(makeItem(k, k + 1, p, p));
        }
    }

    void finishBatch() {
        // Every ready item was handed out: drop their tokens, keeping the open request's.
        ready.clear();
        readyPos = 0;
        if (keepFirst > 0) {
            if (keepFirst < tokens.size()) {
                // Only the new request's name (one token) remains; keep its spelling.
                ItemToken name = tokens[keepFirst];
                if (name.flags & ItemToken::Owned) {
                    std::string s = spellings.substr(static_cast<std::size_t>(name.offset), name.size);
                    spellings.assign(s);
                    name.offset = 0;
                } else {
                    spellings.clear();
                }
                tokens.assign(name);
                grouper.rebase(keepFirst);
            } else {
                tokens.clear();
                spellings.clear();
            }
            keepFirst = 0;
        } else if (!grouper.open()) {
            tokens.clear();
            spellings.clear();
        }
        tail.clear();
        updateKeep();
    }

    void updateKeep() {
        std::uint64_t k = grouper.open() ? namePos.begin : lexer.offset();
        if (!ready.empty()) k = std::min(k, ready[readyPos > 0 ? readyPos - 1 : 0].begin);   // handed out
        lexer.setKeepFrom(std::min(k, pinned));
    }

    void fillWindow(DocumentItem& item) const {
        std::uint64_t lo = std::min(item.begin, pinned);
        std::uint64_t hi = lexer.offset();
        item.window = lexer.bytes(lo, hi);
        item.windowBase = lo;
        item.spellings = spellings;
    }

    /// Inside an array of numbers: takes the plain ASCII numbers that follow with the
    /// lexer's numberRun (several times cheaper than one next() each), which also says where
    /// each one is. Returns false if it took nothing.
    bool numberRun() {
        runFloats.clear();
        const Lexer::NumberRun r = lexer.numberRun(runFloats, runInts, false, runSpans);
        if (r.count == 0) return false;
        ItemToken* out = tokens.reserveMore(r.count);
        for (std::uint32_t k = 0; k < r.count; ++k) {
            const Lexer::NumberSpan& n = runSpans[k];
            *out++ = ItemToken{n.begin, n.size, n.real ? SyntaxKind::Real : SyntaxKind::Integer, 0,
                               static_cast<std::uint16_t>(std::min<std::uint32_t>(n.newlinesBefore, 0xFFFF))};
        }
        tokens.commit(out);
        grouper.feedNumbers(r.count, static_cast<std::uint32_t>(tokens.size() - 1));
        const Lexer::NumberSpan& last = runSpans[r.count - 1];
        lastValueEnd = last.begin + last.size;
        lastValueLine = last.line;
        if (!tail.empty()) tail.clear();
        return true;
    }

    /// Lexes until at least one item is ready (or the input ends).
    void advance() {
        while (ready.empty() && !ended) {
            const Token& t = lexer.next();
            if (t.kind == TokenKind::End) {
                endOffset = t.begin;
                trailingNewlines = t.newlinesBefore;
                ended = true;
                if (auto c = grouper.close()) queueClosed(*c, static_cast<std::uint32_t>(tokens.size()));
                if (!lexer.streamError().empty()) {
                    SourceRange r{file, lexer.line(), 1, lexer.offset(), lexer.offset()};
                    diags.report(sources.compression(file) == Compression::Gzip ? DiagCode::GzipError
                                                                                : DiagCode::ReadError,
                                 r, lexer.streamError());
                    hasErrors = true;
                }
                break;
            }
            const auto first = static_cast<std::uint32_t>(tokens.size());
            // Read as scalars, not as one 16-byte load: the lexer has just stored them one by
            // one, and a wider load would miss store forwarding (a stall on every token).
            auto pos = [&t]() { return Pos{t.begin, t.end, t.line, t.newlinesBefore}; };
            const std::uint32_t last = store(t);
            switch (grouper.feed(t, lexer, first, last)) {
                case Grouper::Role::Comment:
                    if (grouper.open()) {
                        tail.push_back(pos());
                    } else {
                        ready.push_back(makeItem(first, last + 1, pos(), pos()));
                    }
                    break;
                case Grouper::Role::Value:
                    lastValueEnd = t.end;
                    lastValueLine = t.line;
                    if (!tail.empty()) tail.clear();   // the comments before it are inside the request
                    if (!t.binary && grouper.inNumericArray()) numberRun();
                    break;
                case Grouper::Role::Lone: ready.push_back(makeItem(first, last + 1, pos(), pos())); break;
                case Grouper::Role::Request:
                    if (const auto& c = grouper.closed()) queueClosed(*c, first);
                    namePos = pos();
                    lastValueEnd = namePos.end;
                    lastValueLine = namePos.line;
                    tail.clear();
                    keepFirst = ready.empty() ? 0 : first;
                    if (ready.empty()) {
                        // Nothing before the name (start of input): it starts the buffer.
                        if (first > 0) {
                            tokens.eraseFront(first);
                            grouper.rebase(first);
                        }
                        updateKeep();
                    }
                    break;
            }
        }
    }

    SourceManager& sources;
    FileId file;
    DiagnosticEngine& diags;
    std::unique_ptr<SourceStream> stream;
    Lexer lexer;
    Grouper grouper;
    TokenBuffer tokens;
    std::string spellings;
    std::vector<float> floats;
    FloatBuffer runFloats;            // numberRun's values (unused)
    IntBuffer runInts;
    std::vector<Lexer::NumberSpan> runSpans;   // where numberRun's numbers are (count: its result)
    std::vector<Pos> tail;            // tokens after the open request's last value
    Pos namePos;                      // the open request's name
    std::uint64_t lastValueEnd = 0;   // and its last value
    std::uint32_t lastValueLine = 0;
    std::vector<DocumentItem> ready;
    std::size_t readyPos = 0;
    std::uint32_t keepFirst = 0;      // index of the open request's name when a batch is out
    std::uint64_t pinned = kNoPin;
    bool hasErrors = false;
    bool binary = false;
    bool ended = false;
    bool done = false;
    std::uint64_t endOffset = 0;
    std::uint32_t trailingNewlines = 0;
    DocumentItem current;
    std::uint32_t maxBlockDepth = kDefaultMaxBlockDepth;
    std::uint32_t blockDepth = 0;

    /// Counts the item's block role; false (after the report) when a Begin passes the budget.
    bool withinBlockBudget(const DocumentItem& item) {
        const BlockRole role = item.request && item.id ? requestInfo(*item.id).role : BlockRole::None;
        if (role == BlockRole::End && blockDepth > 0) --blockDepth;
        if (role != BlockRole::Begin) return true;
        if (blockDepth < maxBlockDepth) {
            ++blockDepth;
            return true;
        }
        SourceRange at{file, item.firstLine, 0, item.begin, item.begin + item.tokens.front().size};
        if (item.firstLine != 0 && item.begin >= item.windowBase && item.begin - item.windowBase <= item.window.size()) {
            const std::string_view before = item.window.substr(0, static_cast<std::size_t>(item.begin - item.windowBase));
            const std::size_t nl = before.rfind('\n');
            at.column = static_cast<std::uint32_t>(before.size() - (nl == std::string_view::npos ? 0 : nl + 1) + 1);
        }
        diags.report(DiagCode::NestingTooDeep, at, detail::nestingBudgetMessage(requestName(*item.id), maxBlockDepth));
        hasErrors = true;
        return false;
    }
};

DocumentReader::DocumentReader(SourceManager& sources, FileId file, DiagnosticEngine& diags, LexOptions options,
                               std::uint32_t maxBlockDepth)
    : m_impl(std::make_unique<Impl>(sources, file, diags, options)) {
    m_impl->maxBlockDepth = maxBlockDepth;
}

DocumentReader::~DocumentReader() = default;

const DocumentItem* DocumentReader::next() {
    Impl& m = *m_impl;
    if (m.done) return nullptr;
    if (m.readyPos >= m.ready.size()) {
        if (!m.ready.empty()) m.finishBatch();
        m.advance();
        if (m.ready.empty()) {
            m.done = true;
            m.tokens.clear();
            m.spellings.clear();
            return nullptr;
        }
    }
    m.current = m.ready[m.readyPos++];
    m.fillWindow(m.current);
    if (!m.withinBlockBudget(m.current)) {
        m.done = true;
        return nullptr;
    }
    return &m.current;
}

void DocumentReader::pin(std::uint64_t offset) {
    m_impl->pinned = offset;
    if (!m_impl->ended) m_impl->updateKeep();
}

std::string_view DocumentReader::bytes(std::uint64_t begin, std::uint64_t end) const {
    return m_impl->lexer.bytes(begin, end);
}

std::uint64_t DocumentReader::residentEnd() const { return m_impl->lexer.offset(); }
bool DocumentReader::hasErrors() const { return m_impl->hasErrors; }
bool DocumentReader::sawBinary() const { return m_impl->binary; }
bool DocumentReader::atEnd() const { return m_impl->done; }
std::uint64_t DocumentReader::endOffset() const { return m_impl->endOffset; }
std::uint32_t DocumentReader::trailingNewlines() const { return m_impl->trailingNewlines; }

}  // namespace rib
