// SPDX-License-Identifier: Apache-2.0
// Source layer: owns every input's bytes and name; positions into them.
//
// Entry points: SourceManager::open / openStdin / addMemory, SourceManager::stream
// (bounded-memory reading for the parser), SourceManager::contents (whole input, for
// the lossless document mode and the formatter).
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rib {

/// Identifies one input (file, stdin or memory buffer) inside a SourceManager.
using FileId = std::uint32_t;
inline constexpr FileId kNoFile = 0xFFFFFFFFu;

/// A half-open byte range [begin, end) of one input's decoded (decompressed) bytes, with
/// the line and column of `begin`. `line == 0` means the position is inside binary-encoded
/// RIB, where only the byte offset is meaningful; diagnostics then print the offset.
struct SourceRange {
    FileId file = kNoFile;
    std::uint32_t line = 0;     ///< 1-based; 0 = binary (offset only)
    std::uint32_t column = 0;   ///< 1-based byte column; 0 = binary
    std::uint64_t begin = 0;    ///< byte offset of the first byte
    std::uint64_t end = 0;      ///< byte offset one past the last byte

    bool valid() const { return file != kNoFile; }
    bool isBinary() const { return line == 0; }
    /// The range covering both `a` and `b` (same file), positioned at the earlier one.
    static SourceRange join(const SourceRange& a, const SourceRange& b);
    friend bool operator==(const SourceRange&, const SourceRange&) = default;
};
std::ostream& operator<<(std::ostream&, const SourceRange&);

/// How the bytes of an input are stored. Detected from the bytes (gzip magic 1F 8B), never
/// from the file name: real files named `.rib` are often gzip.
enum class Compression : std::uint8_t { None, Gzip };

/// How SourceManager::stream() reads a regular uncompressed file. open() maps the file in
/// both cases, so contents(), residentBytes() and diagnostic snippets always see all of it.
enum class FileStreaming : std::uint8_t {
    /// Through a window filled by read() (the default): the kernel copies the file into a
    /// buffer that stays in cache, and no page of the mapping is faulted in. The faster of
    /// the two on every input measured (docs/reader.md, "Fifth pass"), ASCII and binary.
    Read,
    /// The mapping itself is the window: tokens point into it, and fill() gives back the
    /// pages behind the parser so resident memory stays bounded.
    Map,
};

/// A bounded window over one input's decoded bytes, for streaming parsers.
///
/// The window holds bytes [base(), base() + data().size()). `fill(keepFrom)` makes more bytes
/// resident: bytes before `keepFrom` may be discarded and the resident bytes may move, so a
/// consumer keeps offsets, not pointers, across calls to fill(). For a mapped file streamed
/// with FileStreaming::Map the window is the whole file and fill() only tells the kernel
/// that pages before `keepFrom` are no longer needed (so resident memory stays bounded on
/// multi-gigabyte files).
class SourceStream {
public:
    virtual ~SourceStream() = default;
    virtual std::string_view data() const = 0;
    virtual std::uint64_t base() const = 0;
    /// Reads more bytes, keeping [keepFrom, end of window). Returns false when no byte was
    /// added (end of input, or a read/decompression error, see error()).
    virtual bool fill(std::uint64_t keepFrom) = 0;
    /// Empty unless reading or decompression failed; then a message naming the cause.
    virtual const std::string& error() const = 0;
};

/// Why an input could not be opened.
struct OpenError {
    enum class Reason : std::uint8_t {
        System,       ///< the system refused (no such file, permission, I/O error)
        NotRegular,   ///< OpenOptions::regularOnly and the path is a FIFO, device, socket or directory
        Replaced,     ///< OpenOptions::expect and the path is now a different file
    };
    std::string message;   ///< e.g. "cannot open 'a.rib': No such file or directory"
    Reason reason = Reason::System;
};

/// A file's identity on this machine: the same file under two names (hard links, symlinks,
/// `a/../b`) has one identity. What cycle detection compares.
struct FileIdentity {
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
    friend bool operator==(const FileIdentity&, const FileIdentity&) = default;
};

/// How SourceManager::open treats what it finds at the path.
struct OpenOptions {
    /// Refuse anything but a regular file, without blocking on it (a FIFO with no writer,
    /// a device): what archives need, which a file may name freely.
    bool regularOnly = false;
    /// Refuse the file unless it is this one (checked on the open descriptor, so a file
    /// swapped in after the caller looked at the path is not read).
    std::optional<FileIdentity> expect;
    /// False: a regular file is not mapped but read through a window each time it is
    /// streamed, so nothing of it stays resident (archives a run may open by the thousand).
    /// Each stream then reopens it and checks it is still the same regular file.
    bool map = true;
};

/// Owns all inputs of one run. Lifetime: every string_view into an input (tokens, parameter
/// names, diagnostics snippets) is valid while the SourceManager lives and, for streamed
/// inputs, while the bytes are inside the stream's current window.
class SourceManager {
public:
    SourceManager();
    ~SourceManager();
    SourceManager(const SourceManager&) = delete;
    SourceManager& operator=(const SourceManager&) = delete;

    /// Opens a file: memory-mapped when it is a regular uncompressed file (stream() still
    /// reads it, see FileStreaming), otherwise read. gzip is detected by its magic bytes and
    /// decompressed on the fly. Returns the id, or an error; never throws on I/O failure.
    std::optional<FileId> open(const std::filesystem::path& path, OpenError* error = nullptr,
                               const OpenOptions& options = {});
    /// Standard input, read as a stream (pipes cannot be mapped); named "<stdin>" unless
    /// `displayName` is given (e.g. an editor's --stdin-filename).
    FileId openStdin(std::string displayName = "<stdin>");
    /// An owned copy of in-memory bytes (tests, programmatic input). gzip is detected here
    /// too.
    FileId addMemory(std::string name, std::string bytes);

    std::size_t size() const;
    /// The name diagnostics print: the path as given, "<stdin>", or the memory name.
    std::string_view name(FileId) const;
    /// The filesystem path (empty for stdin and memory inputs).
    const std::filesystem::path& path(FileId) const;
    Compression compression(FileId) const;
    /// The identity of an input opened from the file system (nullopt for stdin and memory).
    std::optional<FileIdentity> identity(FileId) const;

    /// A new streaming window over the input, positioned at its start. Each call starts
    /// over (stdin can be streamed once only; later calls see what contents() kept).
    std::unique_ptr<SourceStream> stream(FileId);
    /// How stream() reads regular uncompressed files (default Read); for streams made after.
    void setFileStreaming(FileStreaming);
    FileStreaming fileStreaming() const;
    /// The whole decoded input (decompressing gzip fully on first use). Stable for the
    /// SourceManager's lifetime. Returns nullopt and sets `error` if reading failed.
    std::optional<std::string_view> contents(FileId, std::string* error = nullptr);

    /// The bytes of `range` when they are available without reading anything: always for
    /// mapped, in-memory and fully decoded inputs; for a streamed input while they are in the
    /// current window of the stream reading it (a request being handled always is).
    std::optional<std::string_view> residentBytes(const SourceRange& range) const;

    /// The text of the source line containing `range.begin`, when those bytes are
    /// available without re-reading (always for whole-buffer inputs); for snippets.
    std::optional<std::string_view> lineText(const SourceRange& range) const;

    /// At most `radius` bytes either side of `range.begin` on its line, for snippets: the
    /// work is bounded by the radius, however long the line (a 10 MB mesh line costs no more
    /// than a short one). Same availability as lineText.
    struct LineExcerpt {
        std::string_view text;
        std::uint64_t offset = 0;   ///< of text's first byte
        bool startsLine = false;    ///< text begins where the line does
        bool endsLine = false;      ///< text ends where the line does
    };
    std::optional<LineExcerpt> lineExcerpt(const SourceRange& range, std::size_t radius) const;

private:
    struct Entry;
    std::unique_ptr<SourceStream> readMappedFile(Entry&);
    std::vector<std::unique_ptr<Entry>> m_entries;
    FileStreaming m_fileStreaming = FileStreaming::Read;
    friend class SourceStreamRegistry;
};

}  // namespace rib
