// SPDX-License-Identifier: Apache-2.0
// Collects one request's tokens as raw values and binds them to the request's signature.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "rib/declare.hpp"
#include "rib/handler.hpp"
#include "rib/lexer.hpp"

namespace rib::detail {

enum class RawKind : std::uint8_t { Int, Real, String, IntArray, FloatArray, StringArray, EmptyArray };

/// One argument or parameter value as lexed: a scalar or a bracketed array. Numbers live
/// in the float arena (every number) and the int arena (integers of all-integer values).
struct Raw {
    RawKind kind = RawKind::EmptyArray;
    bool overflow = false;     ///< an integer literal does not fit 32 bits
    bool binaryReal = false;   ///< an element came from a binary fixed-point/float token
    bool floatArrayToken = false;   ///< one binary float array (0310-0313): every float exact
    std::uint32_t numFirst = 0;
    std::uint32_t intFirst = 0;
    std::uint32_t strFirst = 0;
    std::uint32_t count = 0;
    SourceRange range;

    bool scalar() const { return kind == RawKind::Int || kind == RawKind::Real || kind == RawKind::String; }
    bool numeric() const {
        return kind == RawKind::Int || kind == RawKind::Real || kind == RawKind::IntArray ||
               kind == RawKind::FloatArray;
    }
};

/// Where a string value lives (resolved to a view when the request is bound).
struct StrRef {
    StringStore store;
    std::uint32_t size;
    std::uint64_t begin;
};

using ReportFn = std::function<void(DiagCode, const SourceRange&, std::string)>;

class Binder {
public:
    Binder(DeclarationTable& decls, ReportFn report) : m_decls(decls), m_report(std::move(report)) {}

    /// Keep each number's spelling for the float values (ParseOptions::keepNumberSpellings).
    void keepSpellings(bool on) {
        m_keepSpellings = on;
        if (on) m_spellings.reserve(m_floats.capacity());
    }

    /// Room for the numbers of an input of `inputBytes` bytes (nullopt: unknown, a stream):
    /// a large mesh's from the start (address space only until used), since growing by
    /// doubling through the first big requests copied megabytes; but never more than the
    /// input can hold (a number takes at least two bytes), so that a small parse reserves
    /// no arena. Call before each input is read.
    void reserveFor(std::optional<std::uint64_t> inputBytes) {
        constexpr std::size_t kLargeMesh = std::size_t{1} << 20;
        const auto fits = [&](std::size_t n) {
            return inputBytes ? static_cast<std::size_t>(std::min<std::uint64_t>(n, *inputBytes / 2 + 1)) : n;
        };
        m_floats.reserve(fits(kLargeMesh));
        m_ints.reserve(fits(kLargeMesh / 4));
        if (m_keepSpellings) m_spellings.reserve(m_floats.capacity());
    }

    void reset();
    void start(const Token& name, FileId file);
    void startUnknown();   ///< an unknown request: swallow its tokens
    bool open() const { return m_open; }
    bool errored() const { return m_errored; }
    void setErrored() { m_errored = true; }
    bool inArray() const { return m_inArray; }
    SourceRange arrayRange(FileId) const { return m_cur.range; }
    RequestId request() const { return m_request; }
    const SourceRange& nameRange() const { return m_nameRange; }

    /// Adds a value token (number, string, bracket, float array) to the request.
    void add(const Token& t, const Lexer& lexer, FileId file);
    /// Inside an array: takes the numbers that follow in one lexer call (Lexer::numberRun).
    void bulk(Lexer& lexer);
    /// Binds the collected values; nullptr after reporting if they do not fit. The Call is
    /// valid until the next reset().
    const Call* bind(const Lexer& lexer, const SourceManager& sources);

    std::uint32_t colorSamples() const { return m_colorSamples; }
    const DeclarationTable& declarations() const { return m_decls; }

private:
    void error(DiagCode code, const SourceRange& r, std::string msg);
    bool bindArg(const RequestInfo& info, const ArgSpec& spec, std::size_t& r);
    bool tailStarts(const ArgSpec& spec, const Raw& x) const;
    bool bindParam(std::size_t r);
    Value scalarValue(const Raw& x, ValueType type) const;
    /// The spelling of a number token, for m_spellings.
    static NumberSpelling tokenSpelling(const Token& t);
    void pushFloat(const Token& t) {
        m_floats.push_back(t.f);
        if (m_keepSpellings) m_spellings.push_back(tokenSpelling(t));
    }
    std::span<const NumberSpelling> spellingsOf(const Raw& x, std::uint32_t count) const {
        // A binary float array needs no spellings: writers see that from its bytes at once.
        if (!m_keepSpellings || x.floatArrayToken) return {};
        return {m_spellings.data() + x.numFirst, count};
    }
    /// Converts an all-integral real value to integers (with a warning); false if not integral.
    bool integralInts(const Raw& x, Value& out);
    std::string expectation(const RequestInfo& info) const;

    DeclarationTable& m_decls;
    ReportFn m_report;
    bool m_open = false;
    bool m_errored = false;
    bool m_inArray = false;
    RequestId m_request{};
    FileId m_file = kNoFile;
    SourceRange m_nameRange;
    Raw m_cur;
    std::vector<Raw> m_raws;
    FloatBuffer m_floats;
    SpellingBuffer m_spellings;   // in step with m_floats when m_keepSpellings
    bool m_keepSpellings = false;
    IntBuffer m_ints;
    std::vector<StrRef> m_strs;
    std::vector<std::string_view> m_views;
    std::vector<std::int32_t> m_conv;   // integral reals converted for integer slots (reserved: never reallocates during bind)
    std::vector<Value> m_values;
    std::vector<Param> m_params;
    Call m_call;
    std::uint32_t m_colorSamples = 3;

    // Parameter-token resolution cache (tokens repeat on every mesh); invalidated by Declare.
    struct Cached {
        TypeSpec spec;
        DeclSource source;
        std::uint32_t nameOffset;
        std::uint32_t nameSize;
        std::uint64_t generation;
    };
    struct Hash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
    };
    std::unordered_map<std::string, Cached, Hash, std::equal_to<>> m_cache;
    std::uint64_t m_generation = 0;
};

}  // namespace rib::detail
