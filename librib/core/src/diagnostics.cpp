// SPDX-License-Identifier: Apache-2.0
// The diagnostic catalogue, the engine that routes reports, and the human-readable sink.
#include <algorithm>
#include <ostream>
#include <string>
#include <unordered_map>

#include "rib/diagnostics.hpp"
#include "rib/spelling.hpp"

namespace rib {
namespace {

constexpr DiagInfo kDiags[] = {
#define RIB_DIAG(id, Name, kebab, severity, category, summary) \
    {DiagCode::Name, kebab, Severity::severity, RiCategory::category, summary},
#include "rib/diag/all.def"
#undef RIB_DIAG
};

constexpr std::size_t kMaxCode = [] {
    std::size_t m = 0;
    for (const DiagInfo& d : kDiags) m = std::max(m, static_cast<std::size_t>(d.code));
    return m;
}();

struct Index {
    std::vector<std::int16_t> byCode;   // code -> index into kDiags, -1 if unused
    std::unordered_map<std::string_view, std::size_t> byId;
    Index() : byCode(kMaxCode + 1, -1) {
        for (std::size_t i = 0; i < std::size(kDiags); ++i) {
            byCode[static_cast<std::size_t>(kDiags[i].code)] = static_cast<std::int16_t>(i);
            byId.emplace(kDiags[i].id, i);
        }
    }
};

const Index& index() {
    static const Index idx;
    return idx;
}

}  // namespace

std::string_view toString(Severity s) {
    switch (s) {
        case Severity::Note: return "note";
        case Severity::Warning: return "warning";
        case Severity::Error: return "error";
        case Severity::Fatal: return "fatal";
    }
    return "?";
}

std::string_view toString(RiCategory c) {
    switch (c) {
        case RiCategory::None: return "RIE_NOERROR";
        case RiCategory::NoMem: return "RIE_NOMEM";
        case RiCategory::System: return "RIE_SYSTEM";
        case RiCategory::NoFile: return "RIE_NOFILE";
        case RiCategory::BadFile: return "RIE_BADFILE";
        case RiCategory::Version: return "RIE_VERSION";
        case RiCategory::Incapable: return "RIE_INCAPABLE";
        case RiCategory::Unimplement: return "RIE_UNIMPLEMENT";
        case RiCategory::Limit: return "RIE_LIMIT";
        case RiCategory::Bug: return "RIE_BUG";
        case RiCategory::NotStarted: return "RIE_NOTSTARTED";
        case RiCategory::Nesting: return "RIE_NESTING";
        case RiCategory::NotOptions: return "RIE_NOTOPTIONS";
        case RiCategory::NotAttribs: return "RIE_NOTATTRIBS";
        case RiCategory::NotPrims: return "RIE_NOTPRIMS";
        case RiCategory::IllState: return "RIE_ILLSTATE";
        case RiCategory::BadMotion: return "RIE_BADMOTION";
        case RiCategory::BadSolid: return "RIE_BADSOLID";
        case RiCategory::BadToken: return "RIE_BADTOKEN";
        case RiCategory::Range: return "RIE_RANGE";
        case RiCategory::Consistency: return "RIE_CONSISTENCY";
        case RiCategory::BadHandle: return "RIE_BADHANDLE";
        case RiCategory::NoShader: return "RIE_NOSHADER";
        case RiCategory::MissingData: return "RIE_MISSINGDATA";
        case RiCategory::Syntax: return "RIE_SYNTAX";
        case RiCategory::Math: return "RIE_MATH";
    }
    return "?";
}

const DiagInfo& diagInfo(DiagCode code) {
    const auto c = static_cast<std::size_t>(code);
    const Index& idx = index();
    if (c < idx.byCode.size() && idx.byCode[c] >= 0) return kDiags[static_cast<std::size_t>(idx.byCode[c])];
    static const DiagInfo unknown{code, "unknown", Severity::Error, RiCategory::None, "unknown code"};
    return unknown;
}

const DiagInfo* findDiag(std::string_view id) {
    const Index& idx = index();
    auto it = idx.byId.find(id);
    return it == idx.byId.end() ? nullptr : &kDiags[it->second];
}

std::span<const DiagInfo> allDiags() { return kDiags; }

namespace {

/// This thread's request marks (RequestMarks): parses under way, and the current request.
struct Marks {
    int depth = 0;
    std::uint64_t request = 0;
    FileId file = kNoFile;      // where the current request starts
    std::uint64_t begin = 0;
};
thread_local Marks t_marks;

constexpr std::string_view kEllipsis = "\u2026";

bool isContinuationByte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

/// Whether appendDisplayText would change `s` (the common case, plain ASCII, is a scan).
bool needsDisplayEscape(std::string_view s) {
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c >= 0x7F) return true;
    }
    return false;
}

/// A message as sinks get it: escaped, and cut at kMaxMessageBytes of input text.
std::string displayMessage(std::string& message) {
    std::string_view m = message;
    const bool cut = m.size() > DiagnosticEngine::kMaxMessageBytes;
    if (cut) {
        std::size_t n = DiagnosticEngine::kMaxMessageBytes;
        while (n > 0 && isContinuationByte(m[n])) --n;   // at a code point's start
        m = m.substr(0, n);
    }
    if (!cut && !needsDisplayEscape(m)) return std::move(message);
    std::string out;
    out.reserve(m.size() + 8);
    appendDisplayText(out, m);
    if (cut) out += kEllipsis;
    return out;
}

}  // namespace

RequestMarks::RequestMarks() : m_outerFile(t_marks.file), m_outerBegin(t_marks.begin) {
    ++t_marks.depth;
    ++t_marks.request;
}
RequestMarks::~RequestMarks() {
    // What follows is no part of the parse's last request: the enclosing one, if any.
    --t_marks.depth;
    ++t_marks.request;
    t_marks.file = m_outerFile;
    t_marks.begin = m_outerBegin;
}
void RequestMarks::next(FileId file, std::uint64_t begin) {
    ++t_marks.request;
    t_marks.file = file;
    t_marks.begin = begin;
}

std::optional<Snippet> snippetOf(const SourceManager& sources, const SourceRange& range) {
    if (!range.valid() || range.isBinary()) return std::nullopt;
    const auto x = sources.lineExcerpt(range, kSnippetWindow);
    if (!x || x->text.empty()) return std::nullopt;
    const std::string_view line = x->text;
    const std::size_t at = static_cast<std::size_t>(std::min<std::uint64_t>(range.begin - x->offset, line.size()));
    std::size_t b = 0, e = line.size();
    if (!x->startsLine || !x->endsLine || line.size() > kSnippetWindow) {
        // A window with some context before the caret and the rest after it.
        constexpr std::size_t kBefore = kSnippetWindow / 3;
        b = at > kBefore ? at - kBefore : 0;
        e = std::min(line.size(), b + kSnippetWindow);
        if (e - b < kSnippetWindow) b = e > kSnippetWindow ? e - kSnippetWindow : 0;
        for (int k = 0; k < 3 && b < at && isContinuationByte(line[b]); ++k) ++b;
        for (int k = 0; k < 3 && e > at && e < line.size() && isContinuationByte(line[e]); ++k) --e;
    }
    const std::size_t markEnd =
        std::min(e, at + static_cast<std::size_t>(std::min<std::uint64_t>(range.end - range.begin, line.size())));
    Snippet s;
    if (b > 0 || !x->startsLine) s.text += kEllipsis;
    appendDisplayText(s.text, line.substr(b, at - b));
    s.caret = static_cast<std::uint32_t>(s.text.size());
    appendDisplayText(s.text, line.substr(at, markEnd > at ? markEnd - at : 0));
    s.width = static_cast<std::uint32_t>(s.text.size() - s.caret);
    appendDisplayText(s.text, line.substr(std::max(at, markEnd), e - std::max(at, markEnd)));
    if (e < line.size() || !x->endsLine) s.text += kEllipsis;
    return s;
}

DiagnosticEngine::DiagnosticEngine(DiagnosticSink& sink, const SourceManager& sources)
    : m_sink(sink), m_sources(sources), m_override(kMaxCode + 1, 0), m_perCode(kMaxCode + 1, 0),
      m_onLine(kMaxCode + 1, 0) {}

void DiagnosticEngine::setSeverity(DiagCode code, std::optional<Severity> severity) {
    const auto c = static_cast<std::size_t>(code);
    if (c >= m_override.size()) return;
    m_override[c] = severity ? static_cast<std::uint8_t>(1 + static_cast<int>(*severity)) : 255;
}

std::size_t DiagnosticEngine::count(DiagCode code) const {
    const auto c = static_cast<std::size_t>(code);
    return c < m_perCode.size() ? m_perCode[c] : 0;
}

void DiagnosticEngine::report(DiagCode code, const SourceRange& range, std::string message,
                              std::vector<DiagnosticNote> notes) {
    Diagnostic d;
    d.code = code;
    d.severity = diagInfo(code).severity;
    d.range = range;
    d.message = std::move(message);
    d.notes = std::move(notes);
    report(std::move(d));
}

void DiagnosticEngine::report(Diagnostic d) {
    const auto c = static_cast<std::size_t>(d.code);
    if (c < m_override.size()) {
        const std::uint8_t o = m_override[c];
        if (o == 255) return;
        if (o != 0) d.severity = static_cast<Severity>(o - 1);
        ++m_perCode[c];
    }
    if (m_werror && d.severity == Severity::Warning) d.severity = Severity::Error;
    if (d.severity >= Severity::Error) ++m_errors;
    else if (d.severity == Severity::Warning) ++m_warnings;
    const bool inRequest = t_marks.depth > 0 && d.range.file == t_marks.file && d.range.begin >= t_marks.begin;
    if (c < m_onLine.size() && d.range.valid() && (inRequest || !d.range.isBinary())) {
        // One bad value repeated along a mesh would otherwise print once per value.
        const std::uint64_t key = inRequest ? (t_marks.request << 1 | 1) : std::uint64_t{d.range.line} << 1;
        const auto group = static_cast<std::uint32_t>(key ^ (key >> 32));
        if (d.range.file != m_lineFile || group != m_line) {
            for (DiagCode k : m_onLineCodes) m_onLine[static_cast<std::size_t>(k)] = 0;
            m_onLineCodes.clear();
            m_lineFile = d.range.file;
            m_line = group;
        }
        const std::uint32_t seen = m_onLine[c]++;
        if (seen == 0) m_onLineCodes.push_back(d.code);
        if (seen > kRepeatsShown) return;
        if (seen == kRepeatsShown) {
            d.message = "more [" + std::string(diagInfo(d.code).id) + "] findings " +
                        (inRequest ? "in this request" : "on this line") + " are counted but not shown";
            d.notes.clear();
        }
    }
    d.message = displayMessage(d.message);
    for (DiagnosticNote& n : d.notes) n.message = displayMessage(n.message);
    // Streamed inputs drop their bytes after each request, so capture the line now.
    if (d.snippet.empty() && d.range.valid() && !d.range.isBinary()) {
        if (auto snippet = snippetOf(m_sources, d.range)) d.snippet = std::move(*snippet);
    }
    m_sink.report(d);
}

std::string formatLocation(const SourceManager& sources, const SourceRange& range) {
    std::string out;
    if (!range.valid()) return out;
    appendDisplayText(out, sources.name(range.file));
    if (range.isBinary()) {
        out += ":@";
        out += std::to_string(range.begin);
    } else {
        out += ':';
        out += std::to_string(range.line);
        out += ':';
        out += std::to_string(range.column);
    }
    return out;
}

TextSink::TextSink(std::ostream& out, const SourceManager& sources, TextSinkOptions options)
    : m_out(out), m_sources(sources), m_options(options) {}

namespace {

const char* colorOf(Severity s) {
    switch (s) {
        case Severity::Note: return "\x1b[1;36m";
        case Severity::Warning: return "\x1b[1;35m";
        case Severity::Error:
        case Severity::Fatal: return "\x1b[1;31m";
    }
    return "";
}

// Prints the snippet and a caret line under its marked bytes. The caret line has a space
// for each code point before the mark (the snippet is escaped, so each is one column) and
// keeps tabs, so it stays aligned in terminals and editors.
void printSnippet(std::ostream& out, const Snippet& s, bool color) {
    if (s.empty()) return;
    out << "  " << s.text << '\n' << "  ";
    std::string pad;
    for (std::size_t i = 0; i < s.caret && i < s.text.size(); ++i) {
        if (s.text[i] == '\t') pad += '\t';
        else if (!isContinuationByte(s.text[i])) pad += ' ';
    }
    std::size_t width = 0;
    for (std::size_t i = s.caret; i < s.caret + s.width && i < s.text.size(); ++i)
        width += !isContinuationByte(s.text[i]);
    out << pad;
    if (color) out << "\x1b[1;32m";
    out << '^';
    for (std::size_t i = 1; i < width; ++i) out << '~';
    if (color) out << "\x1b[0m";
    out << '\n';
}

}  // namespace

void TextSink::report(const Diagnostic& d) {
    const bool color = m_options.color;
    const std::string loc = formatLocation(m_sources, d.range);
    if (!loc.empty()) {
        if (color) m_out << "\x1b[1m";
        m_out << loc << ": ";
        if (color) m_out << "\x1b[0m";
    }
    if (color) m_out << colorOf(d.severity);
    m_out << toString(d.severity) << ':';
    if (color) m_out << "\x1b[0m";
    m_out << ' ' << d.message << " [" << diagInfo(d.code).id << "]\n";
    if (m_options.snippets) printSnippet(m_out, d.snippet, color);
    for (const DiagnosticNote& n : d.notes) {
        const std::string nloc = formatLocation(m_sources, n.range);
        if (!nloc.empty()) m_out << nloc << ": ";
        if (color) m_out << colorOf(Severity::Note);
        m_out << "note:";
        if (color) m_out << "\x1b[0m";
        m_out << ' ' << n.message << '\n';
        if (m_options.snippets && n.range.valid()) {
            if (auto snippet = snippetOf(m_sources, n.range)) printSnippet(m_out, *snippet, color);
        }
    }
}

std::ostream& operator<<(std::ostream& os, const Diagnostic& d) {
    os << toString(d.severity) << ' ' << diagInfo(d.code).id << " at " << d.range << ": " << d.message;
    return os;
}

}  // namespace rib
