// SPDX-License-Identifier: Apache-2.0
// Structured diagnostics: stable codes, severities, source ranges and notes.
//
// The library never prints, exits or throws on bad input: it reports a Diagnostic to a
// DiagnosticSink through a DiagnosticEngine and keeps going. Tools choose the sink
// (TextSink for humans; JSON/SARIF/GitHub sinks live with the tools that need them).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rib/source.hpp"

namespace rib {

enum class Severity : std::uint8_t { Note, Warning, Error, Fatal };
std::string_view toString(Severity);

/// The RenderMan Interface error categories (RIE_* values of ri.h), so each diagnostic can
/// say which class of RenderMan error it corresponds to.
enum class RiCategory : std::uint8_t {
    None = 0, NoMem = 1, System = 2, NoFile = 3, BadFile = 4, Version = 5,
    Incapable = 11, Unimplement = 12, Limit = 13, Bug = 14,
    NotStarted = 23, Nesting = 24, NotOptions = 25, NotAttribs = 26, NotPrims = 27,
    IllState = 28, BadMotion = 29, BadSolid = 30,
    BadToken = 41, Range = 42, Consistency = 43, BadHandle = 44, NoShader = 45,
    MissingData = 46, Syntax = 47, Math = 61,
};
/// "RIE_NESTING" etc.
std::string_view toString(RiCategory);

/// Every diagnostic the library and tools can emit. Each module owns one .def file with its
/// own numeric range; ids never change once released (they are in users' suppressions).
enum class DiagCode : std::uint16_t {
#define RIB_DIAG(id, Name, kebab, severity, category, summary) Name = id,
#include "rib/diag/all.def"
#undef RIB_DIAG
};

/// Static facts about a code: its stable kebab-case id (used in output and suppressions),
/// default severity, RenderMan category and one-line summary.
struct DiagInfo {
    DiagCode code;
    std::string_view id;
    Severity severity;
    RiCategory category;
    std::string_view summary;
};
const DiagInfo& diagInfo(DiagCode);
/// Lookup by kebab-case id ("unbalanced-block"); nullptr if unknown.
const DiagInfo* findDiag(std::string_view id);
std::span<const DiagInfo> allDiags();

struct DiagnosticNote {
    SourceRange range;   ///< may be invalid (a note without a position)
    std::string message;
};

/// A source line made ready to show under a diagnostic: at most kSnippetWindow source bytes
/// of it around the range (a longer line is cut to a window, `…` on each cut side, as clang
/// and rustc do), escaped with appendDisplayText. `caret` and `width` are byte offsets into
/// `text`: where the marked range starts and how many of its bytes are shown.
struct Snippet {
    std::string text;
    std::uint32_t caret = 0;
    std::uint32_t width = 0;
    bool empty() const { return text.empty(); }
};
/// Lines up to this many bytes are shown whole; longer ones as a window of this many bytes.
inline constexpr std::size_t kSnippetWindow = 200;
/// The snippet of `range` (nullopt for binary positions and bytes no longer resident).
/// Bounded work: reads at most 2 * kSnippetWindow bytes of the line.
std::optional<Snippet> snippetOf(const SourceManager& sources, const SourceRange& range);

struct Diagnostic {
    DiagCode code{};
    Severity severity = Severity::Error;
    SourceRange range;
    std::string message;
    std::vector<DiagnosticNote> notes;
    /// Of `range`, captured at report time if the bytes were resident (streamed inputs
    /// release their bytes later). Empty for binary positions.
    Snippet snippet;
};
std::ostream& operator<<(std::ostream&, const Diagnostic&);

class DiagnosticSink {
public:
    virtual ~DiagnosticSink() = default;
    virtual void report(const Diagnostic&) = 0;
};

/// What library code talks to: fills in default severities and snippets, applies the
/// severity overrides and counts, and keeps the output readable on any input: messages are
/// escaped (appendDisplayText) and cut at kMaxMessageBytes, and after kRepeatsShown reports
/// of one code in one request (while a parse marks requests, RequestMarks; otherwise on one
/// source line) the rest are counted but not passed to the sink (one report says so).
/// Not thread-safe; use one per thread.
class DiagnosticEngine {
public:
    DiagnosticEngine(DiagnosticSink& sink, const SourceManager& sources);

    /// The one entry point. Severity comes from the code's default unless overridden; a
    /// code whose effective severity is disabled is dropped.
    void report(Diagnostic d);
    void report(DiagCode code, const SourceRange& range, std::string message,
                std::vector<DiagnosticNote> notes = {});

    /// Longest message passed to the sink (longer ones end in `…`).
    static constexpr std::size_t kMaxMessageBytes = 1024;
    /// Reports of one code in one request (or line) shown before the rest are held back.
    static constexpr std::uint32_t kRepeatsShown = 8;

    std::size_t errorCount() const { return m_errors; }
    std::size_t warningCount() const { return m_warnings; }
    std::size_t count(DiagCode) const;

    /// Per-code control: disable, or change the severity (e.g. --werror, --profile).
    void setSeverity(DiagCode, std::optional<Severity> severity);  // nullopt = disabled
    void setWarningsAsErrors(bool on) { m_werror = on; }
    const SourceManager& sources() const { return m_sources; }
    DiagnosticSink& sink() { return m_sink; }

private:
    DiagnosticSink& m_sink;
    const SourceManager& m_sources;
    std::vector<std::uint8_t> m_override;   // per code: 0 = default, 1 + Severity, 255 = off
    std::vector<std::uint32_t> m_perCode;
    // Reports per code in the group of the last report, for kRepeatsShown: its file and
    // its request (RequestMarks) or line, folded into m_line.
    std::vector<std::uint32_t> m_onLine;
    std::vector<DiagCode> m_onLineCodes;   // the codes m_onLine counts, to reset them
    FileId m_lineFile = kNoFile;
    std::uint32_t m_line = 0;
    std::size_t m_errors = 0;
    std::size_t m_warnings = 0;
    bool m_werror = false;
};

/// Request boundaries for the engines of this thread, so that repeats are grouped per
/// request even when one request spans many lines (a mesh with one vertex per line). The
/// parser holds a RequestMarks for the duration of a parse and calls next() where each
/// request starts (its file and byte offset). A finding inside the current request is
/// grouped with the request's others; one elsewhere (an unused Declare reported at the end,
/// importers feeding the validator) is grouped by its source line.
class RequestMarks {
public:
    RequestMarks();
    ~RequestMarks();
    RequestMarks(const RequestMarks&) = delete;
    RequestMarks& operator=(const RequestMarks&) = delete;
    static void next(FileId file, std::uint64_t begin);

private:
    FileId m_outerFile;   // the request of an enclosing parse, restored at the end
    std::uint64_t m_outerBegin;
};

/// Keeps every diagnostic (tests, and tools that sort or serialise them later).
class CollectingSink final : public DiagnosticSink {
public:
    void report(const Diagnostic& d) override { diagnostics.push_back(d); }
    std::vector<Diagnostic> diagnostics;
};

struct TextSinkOptions {
    bool color = false;         ///< ANSI colours (tools enable it on a terminal)
    bool snippets = true;       ///< print the source line and a caret
};

/// Prints `file:line:col: severity: message [id]`, then the source line with a caret under
/// the range, then each note the same way. Binary positions print `file:@offset:`.
class TextSink final : public DiagnosticSink {
public:
    TextSink(std::ostream& out, const SourceManager& sources, TextSinkOptions options = {});
    void report(const Diagnostic& d) override;

private:
    std::ostream& m_out;
    const SourceManager& m_sources;
    TextSinkOptions m_options;
};

/// `file:line:col` (or `file:@offset` for binary positions), as every format prints it.
std::string formatLocation(const SourceManager& sources, const SourceRange& range);

}  // namespace rib
