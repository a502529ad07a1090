// SPDX-License-Identifier: Apache-2.0
// Shared helpers for the librib command-line tools (static library librib::tool_common).
//
// What is here, and nothing else:
//  - ExitCode: the exit status every tool uses (0 ok, 1 findings, 2 usage or I/O error).
//  - findUpwards(): config discovery, walking up from a directory to the root for a file
//    name (`.ribcheck.toml`, `.ribfmt.toml`, ...).
//  - stdoutIsTerminal(): whether to colour output by default.
//  - writeFileAtomically(): write a temp file next to the target, then rename over it, so
//    a failed or interrupted write never loses the user's file.
//  - DiagnosticRecord + RecordingSink: diagnostics copied out of a SourceManager (file name,
//    line, column, snippet, the TextSink rendering), so tools can check files in parallel and
//    print or serialise the findings later, in a deterministic order.
//  - writeJson / writeSarif / writeGithub: the machine-readable output formats (JSON lines
//    object, SARIF 2.1.0 for code scanning, GitHub workflow annotations).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rib/diagnostics.hpp"

namespace rib::tools {

enum class ExitCode : int {
    Ok = 0,          ///< no errors (warnings allowed)
    Findings = 1,    ///< errors found (or warnings under --werror)
    UsageOrIo = 2,   ///< bad command line, unreadable input or config
};
inline int toInt(ExitCode c) { return static_cast<int>(c); }

/// The first `dir/name`, `dir/../name`, ... that exists as a regular file, or nullopt.
/// `dir` is made absolute first.
std::optional<std::filesystem::path> findUpwards(const std::filesystem::path& dir, std::string_view name);

bool stdoutIsTerminal();

/// Writes `bytes` to `target` through a temporary file in the same directory and a rename.
/// Returns false (and sets `error`) on failure; the target is then untouched.
bool writeFileAtomically(const std::filesystem::path& target, std::string_view bytes,
                         std::string* error = nullptr);

/// A resolved position: what every output format prints.
struct RecordLocation {
    std::string file;                ///< the name as the tool was given it, escaped for display
    std::string uri;                 ///< the name as a relative URI (SARIF), from its own bytes
    std::uint32_t line = 0;          ///< 0 for binary positions
    std::uint32_t column = 0;
    std::uint32_t endColumn = 0;     ///< on the same line; 0 if unknown
    std::uint64_t offset = 0;        ///< byte offset of the start
    std::uint64_t length = 0;
    bool binary() const { return line == 0; }
};

struct RecordNote {
    std::optional<RecordLocation> location;
    std::string message;
};

struct DiagnosticRecord {
    DiagCode code{};
    Severity severity = Severity::Error;
    std::optional<RecordLocation> location;
    std::string message;
    std::vector<RecordNote> notes;
    std::string snippet;   ///< the source line or its window around the range, escaped (Snippet::text)
    std::string text;      ///< the TextSink rendering (location, message, caret, notes)
};

RecordLocation toRecordLocation(const SourceManager& sources, const SourceRange& range);

/// Converts every diagnostic into a DiagnosticRecord while the sources are alive.
class RecordingSink final : public DiagnosticSink {
public:
    RecordingSink(const SourceManager& sources, TextSinkOptions text = {});
    void report(const Diagnostic& d) override;
    std::vector<DiagnosticRecord> records;

private:
    const SourceManager& m_sources;
    TextSinkOptions m_text;
};

/// Per-rule help for SARIF `rules[]` (id -> full description and help text).
struct RuleHelp {
    std::string fullDescription;
    std::string helpText;
    std::string helpMarkdown;
};

struct ToolInfo {
    std::string name;
    std::string version;
    std::string informationUri;
};

/// {"diagnostics": [...], "summary": {...}}; positions 1-based, binary ones as "offset".
void writeJson(std::ostream& os, const std::vector<DiagnosticRecord>& records, std::size_t filesChecked);

/// SARIF 2.1.0. Every rule in `rules` is listed in the driver (stable order by id), each
/// result has `ruleId`, `ruleIndex`, `level`, one physical location with a relative URI, the
/// notes as `relatedLocations`, and `partialFingerprints` independent of line numbers.
void writeSarif(std::ostream& os, const std::vector<DiagnosticRecord>& records, const ToolInfo& tool,
                const std::vector<DiagCode>& rules,
                const std::function<RuleHelp(DiagCode)>& help);

/// `::error file=...,line=...,col=...,endColumn=...,title=rule::message` lines.
void writeGithub(std::ostream& os, const std::vector<DiagnosticRecord>& records);

/// The fingerprint written as SARIF partialFingerprints["ribcheck/v1"]: a hash of the rule,
/// the file, the trimmed source line and the occurrence number of that triple in the file.
std::string fingerprint(std::string_view rule, std::string_view file, std::string_view snippet,
                        std::size_t occurrence);

}  // namespace rib::tools
