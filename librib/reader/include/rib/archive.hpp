// SPDX-License-Identifier: Apache-2.0
// The one archive-resolution policy: where ReadArchive names are looked up, what may be
// opened, and how much work following archives may do (docs/archives.md).
//
// Entry points: ArchiveSearch (the places tried, in one documented order: variables,
// dirmap, absolute / `./` / search path / -I), openArchive() (regular files only, inside the
// optional root, zip members, cycles by file identity, budgets), ArchiveSession (what a run
// has used so far). The parser, the validator, `ribconv --inline-archives` and `ribrender`
// all go through these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "rib/diagnostics.hpp"
#include "rib/handler.hpp"
#include "rib/source.hpp"

namespace rib {

/// Where ReadArchive and DelayedReadArchive names are looked up. The order, written once in
/// candidates() and documented in docs/archives.md:
///  1. `$VAR` and `${VAR}` are replaced from the environment; a name that uses an undefined
///     variable cannot be judged here (a renderer may define it) and is not looked up.
///  2. `Option "searchpath" "dirmap"` rewrites a leading `from` to `to` for mappings of this
///     machine's zone (`NFS` on POSIX systems, as prman's rendermn.ini sets it).
///  3. An absolute name is used as is. A name starting with `./` or `../` is not searched
///     (prman searches only names that start with neither `.` nor `/`): it is tried against
///     each base directory. Any other name is tried in each entry of the archive search path
///     (`.` and relative entries against each base directory), then in each -I directory.
/// The base directories stand for the renderer's current directory: the process's current
/// directory, then the directory of the top-level input (where exporters start the renderer),
/// then the directory of the including file.
class ArchiveSearch {
public:
    ArchiveSearch();

    /// Directories from the command line (-I), searched after the search path.
    std::vector<std::filesystem::path> extraPaths;
    /// The renderer's current directory; empty (the default): the process's, and candidates
    /// under it are relative paths.
    std::filesystem::path currentDirectory;
    /// The top-level input, whose directory is the second base directory (empty: none).
    std::filesystem::path inputFile;
    /// The dirmap zone of this machine.
    std::string dirmapZone = "NFS";
    /// Looks up an environment variable (default: getenv).
    std::function<std::optional<std::string>(std::string_view)> environment;
    /// Inline archives (ArchiveBegin) defined by inputs read before this one in the same run:
    /// a ReadArchive of one of these names is not a file.
    std::set<std::string, std::less<>> inlineArchives;

    /// Confines every archive to the directory `root`: nothing whose real path (after `..`
    /// and symbolic links) is outside it is opened. False if `root` is not a directory.
    bool setRoot(const std::filesystem::path& root, std::string* error = nullptr);
    const std::optional<std::filesystem::path>& root() const { return m_root; }

    /// Applies `Option "searchpath" "archive" [value]` (also "resource", which current prman
    /// searches for archives too): `:`-separated, `@` = the default path (`.`), `&` = the
    /// previous path, variables replaced.
    void setSearchPath(std::string_view value);
    const std::vector<std::string>& searchPath() const { return m_paths; }
    /// Applies `Option "searchpath" "dirmap" [value]`: a list of `["zone" "from" "to"]`.
    /// Returns false (and keeps the previous mappings) if the value is malformed.
    bool setDirmap(std::string_view value);
    /// Applies an `Option "searchpath"` call's archive, resource and dirmap parameters;
    /// any other call is ignored. What every consumer calls for each request it sees.
    void apply(const Call& call);

    /// A name after variables and dirmap; nullopt if it uses an undefined variable (then
    /// `undefined`, if given, receives the variable's name).
    std::optional<std::string> expand(std::string_view name, std::string* undefined = nullptr) const;
    /// Every place tried for the (expanded) name, in order, without duplicates. `.zip!member`
    /// names are looked up by their zip file.
    std::vector<std::filesystem::path> candidates(std::string_view name,
                                                  const std::filesystem::path& includingFile) const;

    enum class Status : std::uint8_t {
        Found,      ///< `path` (and `member`) name the archive
        NotFound,   ///< no candidate exists; `tried` lists them
        Refused,    ///< the first existing candidate is not a regular file, or outside the root
        Unjudged,   ///< an undefined variable or a Windows drive path: cannot be judged here
    };
    struct Location {
        Status status = Status::NotFound;
        std::filesystem::path path;            ///< the file found (the zip file for a member)
        std::string member;                    ///< the zip member, for `pkg.zip!member.rib`
        FileIdentity identity;                 ///< of `path`, when found
        std::vector<std::filesystem::path> tried;
        DiagCode refusal = DiagCode::ArchiveNotRegular;
        std::string reason;                    ///< why refused, or the undefined variable
    };
    /// Resolves a name as the renderer would: the first candidate that exists decides.
    Location locate(std::string_view name, const std::filesystem::path& includingFile) const;
    /// The checks of locate() for one given path (a resolver callback's answer).
    Location at(const std::filesystem::path& path) const;
    /// The first existing candidate's path, or nullopt (a quick existence check).
    std::optional<std::filesystem::path> resolve(std::string_view name,
                                                 const std::filesystem::path& includingFile) const;

private:
    std::vector<std::filesystem::path> bases(const std::filesystem::path& includingFile) const;
    std::vector<std::string> m_paths{"."};
    struct DirMapping {
        std::string zone, from, to;
    };
    std::vector<DirMapping> m_dirmaps;
    std::optional<std::filesystem::path> m_root;
};

/// How much work following archives may do in one run (all inputs it reads), so that fan-out
/// (each archive reading the next twice) is bounded, not only depth. Defaults are in
/// docs/archives.md; the tools raise them with --max-archive-*.
struct ArchiveBudget {
    std::uint32_t maxDepth = 64;                            ///< nesting of archives being read
    std::uint64_t maxReads = 100'000;                       ///< archives (files, members) opened
    std::uint64_t maxRequests = 100'000'000;                ///< requests read from archives
    std::uint64_t maxBytes = std::uint64_t{8} << 30;        ///< bytes read from archives (8 GiB)
};

/// What following archives has used so far. One per run: a caller that reads archives
/// through its own loader (ribrender) passes the same session to every parse().
class ArchiveSession {
public:
    ArchiveBudget budget;

    /// Identity (and zip member) of one input being read.
    struct OpenInput {
        FileIdentity identity;
        std::string member;
        friend bool operator==(const OpenInput&, const OpenInput&) = default;
    };
    std::uint32_t depth() const { return static_cast<std::uint32_t>(m_open.size()); }
    bool isOpen(const OpenInput& in) const;
    void enter(OpenInput in) { m_open.push_back(std::move(in)); }
    void leave() {
        if (!m_open.empty()) m_open.pop_back();
    }
    /// The top-level input, so that an archive reading it is a cycle.
    void setTop(OpenInput in) { m_top = std::move(in); }
    /// The input already opened for `in` in this run: a file read again is streamed again
    /// from the same SourceManager entry (a session serves one SourceManager).
    std::optional<FileId> opened(const OpenInput& in) const;
    void remember(const OpenInput& in, FileId file);

    /// Counts one archive opened, `requests` requests or `bytes` bytes read from archives.
    /// False (and exhausted()) once a budget is exceeded; the message names it and the option
    /// that raises it.
    bool countRead();
    bool countRequests(std::uint64_t requests);
    bool countBytes(std::uint64_t bytes);
    bool exhausted() const { return !m_exhausted.empty(); }
    /// Empty until a budget is exceeded; then says which and how to raise it.
    const std::string& exhaustedMessage() const { return m_exhausted; }
    std::uint64_t reads() const { return m_reads; }
    std::uint64_t requests() const { return m_requests; }
    std::uint64_t bytes() const { return m_bytes; }

private:
    bool exceed(std::string message);
    std::vector<OpenInput> m_open;
    std::optional<OpenInput> m_top;
    std::map<std::tuple<std::uint64_t, std::uint64_t, std::string>, FileId> m_files;
    std::uint64_t m_reads = 0, m_requests = 0, m_bytes = 0;
    std::string m_exhausted;
};

/// The outcome of trying to open an archive.
struct ArchiveOpen {
    enum class Outcome : std::uint8_t {
        Opened,    ///< `file` is open; the caller reads it between session.enter and leave
        Found,     ///< (checkLocation only) the archive exists and may be opened
        PassOn,    ///< cannot be judged (undefined variable): give the request to the handler
        Failed,    ///< `code`, `message`, `notes` say why (not found, refused, cycle, budget)
    };
    Outcome outcome = Outcome::Failed;
    FileId file = kNoFile;
    ArchiveSession::OpenInput input;     ///< what to enter into the session
    std::filesystem::path base;          ///< the including-file path for names inside it
    DiagCode code = DiagCode::ArchiveNotFound;
    std::string message;
    std::vector<DiagnosticNote> notes;
};

/// Resolves `name` (from a request in `includingFile`) and opens it under the policy:
/// regular files only, inside the root, not already being read (by identity), within the
/// session's budget; zip members are read into memory (at most the bytes left in the
/// budget). Never reports: the caller reports `code`/`message`/`notes` on failure.
ArchiveOpen openArchive(SourceManager& sources, const ArchiveSearch& search, ArchiveSession& session,
                        std::string_view name, const std::filesystem::path& includingFile);
/// What a location means for the request that names it, without opening anything: Found,
/// PassOn, or Failed with the not-found (places tried) or refusal diagnostic. The validator's
/// reference check and openArchive() say the same thing this way.
ArchiveOpen checkLocation(std::string_view name, const ArchiveSearch::Location& location);
/// The same for a name already located (ArchiveSearch::locate or at).
ArchiveOpen openArchive(SourceManager& sources, ArchiveSession& session, std::string_view name,
                        const ArchiveSearch::Location& location);

namespace detail {
/// Reads one member of a zip file open as `fd` (libzip, private to archive_zip.cpp); at
/// most `maxBytes` bytes. Returns the bytes, or nullopt with `error` set (empty `error`: the
/// member is larger than `maxBytes`).
std::optional<std::string> readZipMember(int fd, const std::string& zipName, const std::string& member,
                                         std::uint64_t maxBytes, std::string& error);
}  // namespace detail

}  // namespace rib
