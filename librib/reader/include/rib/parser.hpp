// SPDX-License-Identifier: Apache-2.0
// Streaming parser: bytes -> bound Calls to a RequestHandler.
//
// Entry point: parse(). It reads ASCII, binary and mixed RIB (gzip is undone by the source
// layer), binds every request to the request table, resolves parameter tokens against the
// declaration table (updated by Declare requests as they pass), reports problems to the
// DiagnosticEngine, skips to the next request after an error, and keeps going.
// Memory stays bounded: a request's bytes are released once its handler call returns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rib/diagnostics.hpp"
#include "rib/handler.hpp"
#include "rib/source.hpp"

namespace rib {

/// Where ReadArchive and DelayedReadArchive look for files, as a renderer does: relative
/// names against the directory of the including file, then each entry of
/// `Option "searchpath" "archive"` (`:`-separated; `&` = the previous path, `@` = the
/// default), then the extra paths given by the tool (-I). Absolute names are used as is.
class ArchiveSearch {
public:
    /// Paths from the command line, searched after the file's own search path.
    std::vector<std::filesystem::path> extraPaths;

    /// Applies `Option "searchpath" "archive" [value]` (also "resource", which current
    /// prman searches for archives too).
    void setSearchPath(std::string_view value);
    const std::vector<std::string>& searchPath() const { return m_paths; }

    /// The first existing candidate, or nullopt. `includingFile` may be empty (stdin).
    std::optional<std::filesystem::path> resolve(std::string_view name,
                                                 const std::filesystem::path& includingFile) const;
    /// Every candidate tried, in order (for "not found" notes).
    std::vector<std::filesystem::path> candidates(std::string_view name,
                                                  const std::filesystem::path& includingFile) const;

private:
    std::vector<std::string> m_paths;
};

struct ParseOptions {
    /// Parse ReadArchive'd files in place (the handler sees beginInput/endInput around
    /// them). Off: ReadArchive is passed to the handler like any request.
    bool followArchives = false;
    /// Replaces the default file lookup for followed archives. Receives the archive name and
    /// the including file; returns the path to open, or nullopt when not found.
    std::function<std::optional<std::filesystem::path>(std::string_view name, FileId includingFile)>
        resolveArchive;
    ArchiveSearch search;            ///< used when resolveArchive is empty
    std::uint32_t maxArchiveDepth = 64;
    std::size_t maxErrors = 0;       ///< stop after this many errors; 0 = unlimited
    /// Compatibility: keep backslashes in ASCII strings verbatim (Windows paths), as Aqsis
    /// since 2014 does, instead of the spec's escape processing.
    bool rawBackslashes = false;
    /// Compatibility: decode 1-3 byte binary integers and fixed-point numbers as unsigned,
    /// as Aqsis 1.8 does, instead of signed as RISpec, Affine and prman (docs/reader.md).
    bool unsignedBinaryIntegers = false;
    /// A single request larger than this (bytes of source) is an error and skipped, so a
    /// corrupt length field cannot make the parser allocate without bound.
    std::size_t maxRequestBytes = std::size_t{1} << 31;
    /// Begin/End blocks nested deeper than this (archives followed included) stop the
    /// parse with a nesting-too-deep error, so no handler ever sees a deeper stack.
    std::uint32_t maxBlockDepth = kDefaultMaxBlockDepth;
    /// Give every float value its elements' spellings (Value::spellings), for writers that
    /// must keep each number's decimal value (ribconv's float-or-double choice).
    bool keepNumberSpellings = false;
};

/// Parses one input to the end. Returns true if no error was reported for it.
bool parse(SourceManager& sources, FileId file, RequestHandler& handler, DiagnosticEngine& diags,
           const ParseOptions& options = {});

}  // namespace rib
