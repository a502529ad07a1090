// SPDX-License-Identifier: Apache-2.0
// Shared tool helpers: config discovery, atomic writes, diagnostic records and formats.
#include "rib/tools/common.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <ostream>
#include <random>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rib/spelling.hpp"

namespace rib::tools {

std::optional<std::filesystem::path> findUpwards(const std::filesystem::path& dir, std::string_view name) {
    std::error_code ec;
    std::filesystem::path d = std::filesystem::absolute(dir, ec);
    if (ec) return std::nullopt;
    d = d.lexically_normal();
    while (true) {
        const std::filesystem::path candidate = d / std::string(name);
        if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
        if (!d.has_parent_path() || d.parent_path() == d) return std::nullopt;
        d = d.parent_path();
    }
}

bool stdoutIsTerminal() { return ::isatty(STDOUT_FILENO) == 1; }

bool writeFileAtomically(const std::filesystem::path& target, std::string_view bytes, std::string* error) {
    std::random_device rd;
    const std::filesystem::path tmp =
        target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(rd()));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) {
            if (error) *error = "cannot create '" + tmp.string() + "'";
            return false;
        }
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            if (error) *error = "cannot write '" + tmp.string() + "'";
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            return false;
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        if (error) *error = "cannot replace '" + target.string() + "': " + ec.message();
        std::filesystem::remove(tmp, ec);
        return false;
    }
    return true;
}

namespace {

/// A relative URI reference (RFC 3986) for a file name: forward slashes, escapes.
std::string toUri(std::string_view file) {
    std::string out;
    for (char ch : file) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (ch == '\\') out += '/';
        else if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 ch == '/' || ch == '.' || ch == '-' || ch == '_' || ch == '~')
            out += ch;
        else {
            static const char* hex = "0123456789ABCDEF";
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (out.rfind("./", 0) == 0) out.erase(0, 2);
    return out;
}

}  // namespace

RecordLocation toRecordLocation(const SourceManager& sources, const SourceRange& range) {
    RecordLocation loc;
    loc.file = displayText(sources.name(range.file));   // a file name is input too
    loc.uri = toUri(sources.name(range.file));          // percent-encodes the name's own bytes
    loc.line = range.line;
    loc.column = range.column;
    loc.offset = range.begin;
    loc.length = range.end > range.begin ? range.end - range.begin : 0;
    if (!range.isBinary()) loc.endColumn = range.column + static_cast<std::uint32_t>(std::max<std::uint64_t>(loc.length, 1));
    return loc;
}

RecordingSink::RecordingSink(const SourceManager& sources, TextSinkOptions text)
    : m_sources(sources), m_text(text) {}

void RecordingSink::report(const Diagnostic& d) {
    DiagnosticRecord r;
    r.code = d.code;
    r.severity = d.severity;
    if (d.range.valid()) r.location = toRecordLocation(m_sources, d.range);
    r.message = d.message;
    r.snippet = d.snippet.text;
    for (const DiagnosticNote& n : d.notes) {
        RecordNote note;
        if (n.range.valid()) note.location = toRecordLocation(m_sources, n.range);
        note.message = n.message;
        r.notes.push_back(std::move(note));
    }
    std::ostringstream os;
    TextSink text(os, m_sources, m_text);
    text.report(d);
    r.text = os.str();
    records.push_back(std::move(r));
}

namespace {

nlohmann::json locationJson(const RecordLocation& l) {
    nlohmann::json j;
    j["file"] = l.file;
    if (l.binary()) {
        j["offset"] = l.offset;
    } else {
        j["line"] = l.line;
        j["column"] = l.column;
        j["endColumn"] = l.endColumn;
    }
    return j;
}

std::string_view sarifLevel(Severity s) {
    switch (s) {
    case Severity::Note: return "note";
    case Severity::Warning: return "warning";
    case Severity::Error:
    case Severity::Fatal: return "error";
    }
    return "error";
}

nlohmann::json sarifLocation(const RecordLocation& l) {
    nlohmann::json region;
    if (l.binary()) {
        region["byteOffset"] = l.offset;
        region["byteLength"] = l.length;
    } else {
        region["startLine"] = l.line;
        region["startColumn"] = l.column;
        if (l.endColumn > l.column) region["endColumn"] = l.endColumn;
    }
    nlohmann::json loc;
    loc["physicalLocation"]["artifactLocation"]["uri"] = l.uri;
    loc["physicalLocation"]["region"] = region;
    return loc;
}

std::string trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
    return std::string(s);
}

std::string githubEscapeData(std::string_view s) {
    std::string out;
    for (char c : s) {
        if (c == '%') out += "%25";
        else if (c == '\r') out += "%0D";
        else if (c == '\n') out += "%0A";
        else out += c;
    }
    return out;
}

std::string githubEscapeProperty(std::string_view s) {
    std::string out;
    for (char c : githubEscapeData(s)) {
        if (c == ':') out += "%3A";
        else if (c == ',') out += "%2C";
        else out += c;
    }
    return out;
}

}  // namespace

std::string fingerprint(std::string_view rule, std::string_view file, std::string_view snippet, std::size_t occurrence) {
    std::uint64_t h = 14695981039346656037ull;
    auto mix = [&](std::string_view s) {
        for (char c : s) {
            h ^= static_cast<unsigned char>(c);
            h *= 1099511628211ull;
        }
        h ^= 0xff;
        h *= 1099511628211ull;
    };
    mix(rule);
    mix(file);
    mix(trim(snippet));
    mix(std::to_string(occurrence));
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

void writeJson(std::ostream& os, const std::vector<DiagnosticRecord>& records, std::size_t filesChecked) {
    nlohmann::json out;
    out["version"] = 1;
    nlohmann::json list = nlohmann::json::array();
    std::size_t errors = 0, warnings = 0;
    for (const DiagnosticRecord& r : records) {
        nlohmann::json j;
        const DiagInfo& info = diagInfo(r.code);
        j["rule"] = info.id;
        j["code"] = static_cast<unsigned>(r.code);
        j["severity"] = toString(r.severity);
        j["category"] = toString(info.category);
        j["message"] = r.message;
        if (r.location) j["location"] = locationJson(*r.location);
        else j["location"] = nullptr;
        nlohmann::json notes = nlohmann::json::array();
        for (const RecordNote& n : r.notes) {
            nlohmann::json nj;
            nj["message"] = n.message;
            nj["location"] = n.location ? locationJson(*n.location) : nlohmann::json();
            notes.push_back(std::move(nj));
        }
        j["notes"] = std::move(notes);
        if (r.severity == Severity::Error || r.severity == Severity::Fatal) ++errors;
        if (r.severity == Severity::Warning) ++warnings;
        list.push_back(std::move(j));
    }
    out["diagnostics"] = std::move(list);
    out["summary"] = {{"files", filesChecked}, {"errors", errors}, {"warnings", warnings}};
    os << out.dump(2) << '\n';
}

void writeSarif(std::ostream& os, const std::vector<DiagnosticRecord>& records, const ToolInfo& tool,
                const std::vector<DiagCode>& rules, const std::function<RuleHelp(DiagCode)>& help) {
    nlohmann::json driver;
    driver["name"] = tool.name;
    driver["version"] = tool.version;
    driver["semanticVersion"] = tool.version;
    if (!tool.informationUri.empty()) driver["informationUri"] = tool.informationUri;
    std::map<DiagCode, std::size_t> ruleIndex;
    nlohmann::json ruleList = nlohmann::json::array();
    for (DiagCode code : rules) {
        const DiagInfo& info = diagInfo(code);
        nlohmann::json r;
        r["id"] = info.id;
        r["shortDescription"]["text"] = info.summary;
        const RuleHelp h = help ? help(code) : RuleHelp{};
        if (!h.fullDescription.empty()) r["fullDescription"]["text"] = h.fullDescription;
        if (!h.helpText.empty()) {
            r["help"]["text"] = h.helpText;
            if (!h.helpMarkdown.empty()) r["help"]["markdown"] = h.helpMarkdown;
        }
        r["defaultConfiguration"]["level"] = sarifLevel(info.severity);
        r["properties"]["category"] = toString(info.category);
        r["properties"]["code"] = static_cast<unsigned>(code);
        ruleIndex[code] = ruleList.size();
        ruleList.push_back(std::move(r));
    }
    driver["rules"] = std::move(ruleList);

    nlohmann::json results = nlohmann::json::array();
    std::map<std::string, std::size_t> occurrences;
    for (const DiagnosticRecord& rec : records) {
        const DiagInfo& info = diagInfo(rec.code);
        nlohmann::json r;
        r["ruleId"] = info.id;
        if (auto it = ruleIndex.find(rec.code); it != ruleIndex.end()) r["ruleIndex"] = it->second;
        r["level"] = sarifLevel(rec.severity);
        r["message"]["text"] = rec.message;
        const std::string file = rec.location ? rec.location->uri : std::string();
        if (rec.location) r["locations"] = nlohmann::json::array({sarifLocation(*rec.location)});
        nlohmann::json related = nlohmann::json::array();
        std::size_t id = 0;
        for (const RecordNote& n : rec.notes) {
            if (!n.location) continue;
            nlohmann::json l = sarifLocation(*n.location);
            l["id"] = id++;
            l["message"]["text"] = n.message;
            related.push_back(std::move(l));
        }
        if (!related.empty()) r["relatedLocations"] = std::move(related);
        const std::string key = std::string(info.id) + '\0' + file + '\0' + trim(rec.snippet);
        const std::size_t occurrence = occurrences[key]++;
        r["partialFingerprints"]["ribcheck/v1"] = fingerprint(info.id, file, rec.snippet, occurrence);
        results.push_back(std::move(r));
    }

    nlohmann::json run;
    run["tool"]["driver"] = std::move(driver);
    run["results"] = std::move(results);
    run["columnKind"] = "unicodeCodePoints";
    nlohmann::json log;
    log["$schema"] = "https://json.schemastore.org/sarif-2.1.0.json";
    log["version"] = "2.1.0";
    log["runs"] = nlohmann::json::array({std::move(run)});
    os << log.dump(2) << '\n';
}

void writeGithub(std::ostream& os, const std::vector<DiagnosticRecord>& records) {
    for (const DiagnosticRecord& r : records) {
        const std::string_view kind =
            r.severity == Severity::Error || r.severity == Severity::Fatal ? "error"
            : r.severity == Severity::Warning                              ? "warning"
                                                                           : "notice";
        os << "::" << kind;
        const DiagInfo& info = diagInfo(r.code);
        std::string props;
        if (r.location) {
            props += "file=" + githubEscapeProperty(r.location->file);
            if (!r.location->binary()) {
                props += ",line=" + std::to_string(r.location->line);
                props += ",col=" + std::to_string(r.location->column);
                if (r.location->endColumn > r.location->column)
                    props += ",endColumn=" + std::to_string(r.location->endColumn);
            }
            props += ",";
        }
        props += "title=" + githubEscapeProperty(info.id);
        os << ' ' << props << "::";
        std::string message = r.message;
        if (r.location && r.location->binary()) message += " (byte offset " + std::to_string(r.location->offset) + ")";
        for (const RecordNote& n : r.notes) {
            message += "\n";
            if (n.location) {
                // Appended piece by piece (`"@" + to_string(...)` draws a false g++ 12 -O3
                // warning, PR 105329).
                message += n.location->file;
                message += ':';
                if (n.location->binary()) {
                    message += '@';
                    message += std::to_string(n.location->offset);
                } else {
                    message += std::to_string(n.location->line);
                    message += ':';
                    message += std::to_string(n.location->column);
                }
                message += ": ";
            }
            message += "note: " + n.message;
        }
        os << githubEscapeData(message) << " [" << info.id << "]\n";
    }
}

}  // namespace rib::tools
