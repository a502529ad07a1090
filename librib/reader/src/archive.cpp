// SPDX-License-Identifier: Apache-2.0
// The archive-resolution policy: names to candidates (variables, dirmap, search path),
// candidates to one file (regular files only, inside the root), and opening it under the
// session's cycle check and budgets. docs/archives.md is this file's specification.
#include "rib/archive.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace rib {

namespace {

bool isNameStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool isNameChar(char c) { return isNameStart(c) || (c >= '0' && c <= '9'); }

/// `$VAR` and `${VAR}` replaced through `lookup`. An undefined variable: nullopt, its name in
/// `undefined` (or, with `undefinedAsEmpty`, the empty string, as rendermn.ini does). A `$`
/// that starts no name stays as it is.
std::optional<std::string> substitute(std::string_view text,
                                      const std::function<std::optional<std::string>(std::string_view)>& lookup,
                                      bool undefinedAsEmpty, std::string* undefined) {
    if (text.find('$') == std::string_view::npos) return std::string(text);
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        if (text[i] != '$' || i + 1 >= text.size()) {
            out += text[i++];
            continue;
        }
        std::size_t begin = i + 1, end = begin;
        const bool braced = text[begin] == '{';
        if (braced) {
            end = text.find('}', begin + 1);
            if (end == std::string_view::npos) {   // "${" without "}": literal
                out += text.substr(i);
                break;
            }
            ++begin;
        } else {
            if (!isNameStart(text[begin])) {
                out += text[i++];
                continue;
            }
            while (end < text.size() && isNameChar(text[end])) ++end;
        }
        const std::string_view var = text.substr(begin, end - begin);
        std::optional<std::string> value = lookup ? lookup(var) : std::nullopt;
        if (!value && !undefinedAsEmpty) {
            if (undefined) *undefined = std::string(var);
            return std::nullopt;
        }
        if (value) out += *value;
        i = braced ? end + 1 : end;
    }
    return out;
}

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if ((a[i] | 0x20) != (b[i] | 0x20)) return false;
    return true;
}

std::string forwardSlashes(std::string s) {
    std::replace(s.begin(), s.end(), '\\', '/');
    return s;
}

/// `C:/...`, `C:\...` and `\\server\share`: paths of another system, which only dirmap can
/// turn into paths of this one.
bool isWindowsPath(std::string_view s) {
    if (s.size() >= 3 && isNameStart(s[0]) && s[0] != '_' && s[1] == ':' && (s[2] == '/' || s[2] == '\\'))
        return true;
    return s.size() >= 2 && s[0] == '\\' && s[1] == '\\';
}

/// Names starting with `.` or `..` and a separator are not searched (prman's rule).
bool isDotRelative(std::string_view s) {
    return s == "." || s == ".." || s.starts_with("./") || s.starts_with("../");
}

/// The zip file of `pkg.zip!member.rib` (the whole name otherwise); the member in `member`.
std::string_view zipFileOf(std::string_view name, std::string* member) {
    const std::size_t bang = name.find(".zip!");
    if (bang == std::string_view::npos) return name;
    if (member) *member = std::string(name.substr(bang + 5));
    return name.substr(0, bang + 4);
}

std::string_view typeText(mode_t mode) {
    if (S_ISDIR(mode)) return "it is a directory";
    if (S_ISFIFO(mode)) return "it is a FIFO, not a regular file";
    if (S_ISCHR(mode)) return "it is a character device, not a regular file";
    if (S_ISBLK(mode)) return "it is a block device, not a regular file";
    if (S_ISSOCK(mode)) return "it is a socket, not a regular file";
    return "it is not a regular file";
}

bool isInside(const std::filesystem::path& p, const std::filesystem::path& root) {
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q) {
        if (r->empty()) continue;   // a trailing separator
        if (q == p.end() || *q != *r) return false;
    }
    return true;
}

std::string inQuotes(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

// ---------------------------------------------------------------------------------------
// ArchiveSearch

ArchiveSearch::ArchiveSearch() {
    environment = [](std::string_view var) -> std::optional<std::string> {
        const char* v = std::getenv(std::string(var).c_str());
        if (!v) return std::nullopt;
        return std::string(v);
    };
}

bool ArchiveSearch::setRoot(const std::filesystem::path& root, std::string* error) {
    std::error_code ec;
    std::filesystem::path canon = std::filesystem::canonical(root, ec);
    if (ec || !std::filesystem::is_directory(canon, ec)) {
        if (error) *error = "archive root '" + root.string() + "' is not a directory";
        return false;
    }
    m_root = canon;
    return true;
}

void ArchiveSearch::setSearchPath(std::string_view value) {
    std::vector<std::string> next;
    std::size_t start = 0;
    while (start <= value.size()) {
        std::size_t colon = value.find(':', start);
        if (colon == std::string_view::npos) colon = value.size();
        const std::string_view part = value.substr(start, colon - start);
        if (part == "&") {
            next.insert(next.end(), m_paths.begin(), m_paths.end());
        } else if (part == "@") {
            next.emplace_back(".");   // the default archive path: the current directory
        } else if (!part.empty()) {
            // rendermn.ini's rule for variables in paths: undefined ones are empty.
            if (auto entry = substitute(part, environment, true, nullptr); entry && !entry->empty())
                next.push_back(std::move(*entry));
        }
        start = colon + 1;
    }
    m_paths = std::move(next);
}

bool ArchiveSearch::setDirmap(std::string_view value) {
    // `["zone" "from" "to"] ["zone" "from" "to"] ...`, as exporters write it.
    std::vector<DirMapping> maps;
    std::size_t i = 0;
    auto skipSpace = [&] {
        while (i < value.size() && (value[i] == ' ' || value[i] == '\t' || value[i] == '\n' || value[i] == '\r')) ++i;
    };
    for (;;) {
        skipSpace();
        if (i >= value.size()) break;
        if (value[i] != '[') return false;
        ++i;
        std::vector<std::string> fields;
        for (;;) {
            skipSpace();
            if (i >= value.size()) return false;
            if (value[i] == ']') {
                ++i;
                break;
            }
            if (value[i] != '"') return false;
            const std::size_t close = value.find('"', i + 1);
            if (close == std::string_view::npos) return false;
            fields.emplace_back(value.substr(i + 1, close - i - 1));
            i = close + 1;
        }
        if (fields.size() != 3) return false;
        maps.push_back({fields[0], forwardSlashes(fields[1]), fields[2]});
    }
    m_dirmaps = std::move(maps);
    return true;
}

void ArchiveSearch::apply(const Call& call) {
    if (call.id != RequestId::Option || call.args.size() != 1 || call.args[0].strings.size() != 1 ||
        call.args[0].asString() != "searchpath")
        return;
    for (const Param& p : call.params) {
        if (p.value.strings.size() != 1) continue;
        if (p.name == "archive" || p.name == "resource") setSearchPath(p.value.strings[0]);
        else if (p.name == "dirmap") setDirmap(p.value.strings[0]);
    }
}

std::optional<std::string> ArchiveSearch::expand(std::string_view name, std::string* undefined) const {
    std::optional<std::string> out = substitute(name, environment, false, undefined);
    if (!out) return out;
    const std::string slashed = forwardSlashes(*out);
    for (const DirMapping& m : m_dirmaps) {
        if (!equalsIgnoringCase(m.zone, dirmapZone) || m.from.empty()) continue;
        if (slashed.compare(0, m.from.size(), m.from) == 0) return m.to + slashed.substr(m.from.size());
    }
    return out;
}

std::vector<std::filesystem::path> ArchiveSearch::bases(const std::filesystem::path& includingFile) const {
    std::vector<std::filesystem::path> out;
    // An empty currentDirectory is the process's: candidates under it stay relative (so
    // transcripts do not depend on where a tool runs).
    auto add = [&](std::filesystem::path dir) {
        if (dir.is_relative() && !currentDirectory.empty()) dir = currentDirectory / dir;
        if (std::find(out.begin(), out.end(), dir) == out.end()) out.push_back(std::move(dir));
    };
    add(currentDirectory);
    if (!inputFile.empty()) add(inputFile.parent_path());
    if (!includingFile.empty()) add(includingFile.parent_path());
    return out;
}

std::vector<std::filesystem::path> ArchiveSearch::candidates(std::string_view name,
                                                             const std::filesystem::path& includingFile) const {
    std::vector<std::filesystem::path> out;
    const std::optional<std::string> expanded = expand(name);
    if (!expanded || isWindowsPath(*expanded)) return out;
    const std::filesystem::path n{std::string(zipFileOf(*expanded, nullptr))};
    auto add = [&](std::filesystem::path p) {
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(std::move(p));
    };
    if (n.is_absolute()) {
        add(n);
        return out;
    }
    const std::vector<std::filesystem::path> dirs = bases(includingFile);
    if (isDotRelative(expanded->c_str())) {
        for (const auto& b : dirs) add(b / n);
        return out;
    }
    for (const std::string& entry : m_paths) {
        const std::optional<std::string> mapped = expand(entry);
        const std::filesystem::path e{mapped ? *mapped : entry};
        if (entry == ".") {
            for (const auto& b : dirs) add(b / n);
        } else if (e.is_absolute()) {
            add(e / n);
        } else {
            for (const auto& b : dirs) add(b / e / n);
        }
    }
    for (const auto& p : extraPaths) add(p / n);
    return out;
}

ArchiveSearch::Location ArchiveSearch::at(const std::filesystem::path& path) const {
    Location loc;
    loc.tried.push_back(path);
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        loc.status = Status::NotFound;
        return loc;
    }
    loc.path = path;
    loc.identity = {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
    if (!S_ISREG(st.st_mode)) {
        loc.status = Status::Refused;
        loc.refusal = DiagCode::ArchiveNotRegular;
        loc.reason = std::string(typeText(st.st_mode));
        return loc;
    }
    if (m_root) {
        std::error_code ec;
        std::filesystem::path real = std::filesystem::canonical(path, ec);
        if (ec || !isInside(real, *m_root)) {
            loc.status = Status::Refused;
            loc.refusal = DiagCode::ArchiveOutsideRoot;
            loc.reason = "its real path " + inQuotes((ec ? path : real).string()) + " is outside the archive root " +
                         inQuotes(m_root->string());
            return loc;
        }
        loc.path = std::move(real);   // opened by the path that was checked
    }
    loc.status = Status::Found;
    return loc;
}

ArchiveSearch::Location ArchiveSearch::locate(std::string_view name, const std::filesystem::path& includingFile) const {
    Location loc;
    std::string undefined;
    const std::optional<std::string> expanded = expand(name, &undefined);
    if (!expanded) {
        loc.status = Status::Unjudged;
        loc.reason = "it uses $" + undefined + ", which is not defined here";
        return loc;
    }
    if (isWindowsPath(*expanded)) {
        loc.status = Status::Unjudged;
        loc.reason = "it is a Windows path and no dirmap maps it";
        return loc;
    }
    zipFileOf(*expanded, &loc.member);
    loc.tried = candidates(name, includingFile);
    std::optional<Location> directory;   // a directory is skipped; refused only if nothing else exists
    for (const auto& c : loc.tried) {
        Location here = at(c);
        if (here.status == Status::NotFound) continue;
        if (here.status == Status::Refused && here.refusal == DiagCode::ArchiveNotRegular &&
            std::filesystem::is_directory(c)) {
            if (!directory) directory = std::move(here);
            continue;
        }
        here.member = loc.member;
        here.tried = std::move(loc.tried);
        return here;
    }
    if (directory) {
        directory->member = loc.member;
        directory->tried = std::move(loc.tried);
        return *directory;
    }
    loc.status = Status::NotFound;
    return loc;
}

std::optional<std::filesystem::path> ArchiveSearch::resolve(std::string_view name,
                                                            const std::filesystem::path& includingFile) const {
    Location loc = locate(name, includingFile);
    if (loc.status != Status::Found) return std::nullopt;
    return loc.path;
}

// ---------------------------------------------------------------------------------------
// ArchiveSession

bool ArchiveSession::isOpen(const OpenInput& in) const {
    return (m_top && *m_top == in) || std::find(m_open.begin(), m_open.end(), in) != m_open.end();
}

std::optional<FileId> ArchiveSession::opened(const OpenInput& in) const {
    auto it = m_files.find({in.identity.device, in.identity.inode, in.member});
    if (it == m_files.end()) return std::nullopt;
    return it->second;
}

void ArchiveSession::remember(const OpenInput& in, FileId file) {
    m_files[{in.identity.device, in.identity.inode, in.member}] = file;
}

bool ArchiveSession::exceed(std::string message) {
    if (m_exhausted.empty()) m_exhausted = std::move(message);
    return false;
}

bool ArchiveSession::countRead() {
    if (exhausted()) return false;
    if (++m_reads > budget.maxReads)
        return exceed("archive budget exceeded: more than " + std::to_string(budget.maxReads) +
                      " archives read in this run; raise it with --max-archive-reads (ArchiveBudget::maxReads)");
    return true;
}

bool ArchiveSession::countRequests(std::uint64_t requests) {
    if (exhausted()) return false;
    m_requests += requests;
    if (m_requests > budget.maxRequests)
        return exceed("archive budget exceeded: more than " + std::to_string(budget.maxRequests) +
                      " requests read from archives; raise it with --max-archive-requests (ArchiveBudget::maxRequests)");
    return true;
}

bool ArchiveSession::countBytes(std::uint64_t bytes) {
    if (exhausted()) return false;
    m_bytes += bytes;
    if (m_bytes > budget.maxBytes)
        return exceed("archive budget exceeded: more than " + std::to_string(budget.maxBytes) +
                      " bytes read from archives; raise it with --max-archive-bytes (ArchiveBudget::maxBytes)");
    return true;
}

// ---------------------------------------------------------------------------------------
// openArchive

ArchiveOpen checkLocation(std::string_view name, const ArchiveSearch::Location& loc) {
    ArchiveOpen out;
    using Status = ArchiveSearch::Status;
    const std::string shown = inQuotes(name);
    switch (loc.status) {
    case Status::Unjudged:
        out.outcome = ArchiveOpen::Outcome::PassOn;
        out.message = "archive " + shown + " is not looked up: " + loc.reason;
        return out;
    case Status::NotFound: {
        out.code = DiagCode::ArchiveNotFound;
        std::string member;
        const std::string_view zip = zipFileOf(name, &member);
        out.message = member.empty() ? "cannot find archive " + shown
                                     : "cannot find zip archive " + inQuotes(zip) + " (for " + shown + ")";
        constexpr std::size_t kShown = 12;
        for (std::size_t i = 0; i < loc.tried.size() && i < kShown; ++i)
            out.notes.push_back({SourceRange{}, "tried " + inQuotes(loc.tried[i].string())});
        if (loc.tried.size() > kShown)
            out.notes.push_back({SourceRange{}, "and " + std::to_string(loc.tried.size() - kShown) + " more places"});
        if (loc.tried.empty()) out.notes.push_back({SourceRange{}, "no place to look: the name is empty"});
        return out;
    }
    case Status::Refused:
        out.code = loc.refusal;
        out.message = "archive " + shown + " (" + inQuotes(loc.path.string()) + ") is not read: " + loc.reason;
        return out;
    case Status::Found: break;
    }
    out.outcome = ArchiveOpen::Outcome::Found;
    return out;
}

ArchiveOpen openArchive(SourceManager& sources, ArchiveSession& session, std::string_view name,
                        const ArchiveSearch::Location& loc) {
    ArchiveOpen out = checkLocation(name, loc);
    if (out.outcome != ArchiveOpen::Outcome::Found) return out;
    out.outcome = ArchiveOpen::Outcome::Failed;
    const std::string shown = inQuotes(name);
    out.input = {loc.identity, loc.member};
    if (session.depth() + 1 > session.budget.maxDepth) {
        out.code = DiagCode::ArchiveDepth;
        out.message = "ReadArchive nesting exceeds " + std::to_string(session.budget.maxDepth) +
                      " levels; raise it with --max-archive-depth (ArchiveBudget::maxDepth)";
        return out;
    }
    if (session.isOpen(out.input)) {
        out.code = DiagCode::ArchiveCycle;
        out.message = "archive " + shown + " (" + inQuotes(loc.path.string() + (loc.member.empty() ? "" : "!" + loc.member)) +
                      ") is already being read: ReadArchive cycle";
        return out;
    }
    if (!session.countRead()) {
        out.code = DiagCode::ArchiveBudget;
        out.message = session.exhaustedMessage();
        return out;
    }
    out.base = loc.path;
    if (std::optional<FileId> again = session.opened(out.input)) {
        out.file = *again;
        out.outcome = ArchiveOpen::Outcome::Opened;
        return out;
    }
    OpenOptions options;
    options.regularOnly = true;
    options.expect = loc.identity;
    options.map = false;   // nothing of an archive stays mapped once it is read
    if (loc.member.empty()) {
        OpenError err;
        std::optional<FileId> id = sources.open(loc.path, &err, options);
        if (!id) {
            out.code = err.reason == OpenError::Reason::NotRegular ? DiagCode::ArchiveNotRegular : DiagCode::ArchiveReadError;
            out.message = err.message;
            return out;
        }
        out.file = *id;
        out.outcome = ArchiveOpen::Outcome::Opened;
        session.remember(out.input, out.file);
        return out;
    }
    // A zip member: the zip file passes the same checks, then the member is read into memory,
    // no more than the bytes left in the budget.
    const int fd = ::open(loc.path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        FileIdentity{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)} != loc.identity) {
        out.code = DiagCode::ArchiveReadError;
        out.message = "cannot open zip archive " + inQuotes(loc.path.string()) + ": " +
                      (fd < 0 ? std::string(std::strerror(errno)) : std::string("it changed while being opened"));
        if (fd >= 0) ::close(fd);
        return out;
    }
    const std::uint64_t left = session.budget.maxBytes > session.bytes() ? session.budget.maxBytes - session.bytes() : 0;
    std::string error;
    std::optional<std::string> bytes = detail::readZipMember(fd, loc.path.string(), loc.member, left, error);
    if (!bytes) {
        out.code = error.empty() ? DiagCode::ArchiveBudget : DiagCode::ArchiveReadError;
        if (error.empty()) {
            session.countBytes(left + 1);
            out.message = session.exhaustedMessage();
        } else {
            out.message = error;
        }
        return out;
    }
    out.file = sources.addMemory(loc.path.string() + "!" + loc.member, std::move(*bytes));
    out.outcome = ArchiveOpen::Outcome::Opened;
    session.remember(out.input, out.file);
    return out;
}

ArchiveOpen openArchive(SourceManager& sources, const ArchiveSearch& search, ArchiveSession& session,
                        std::string_view name, const std::filesystem::path& includingFile) {
    return openArchive(sources, session, name, search.locate(name, includingFile));
}

}  // namespace rib
