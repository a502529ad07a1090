// SPDX-License-Identifier: Apache-2.0
// Byte sinks for the writers: memory, a file descriptor, an atomically replaced file, gzip.
//
// Sinks never throw and never print: write() and close() return false once something failed
// and error() says why. Writers buffer their output and hand it over in large chunks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace rib {

class ByteSink {
public:
    virtual ~ByteSink() = default;
    /// Appends bytes. Returns false if this or an earlier write failed.
    virtual bool write(std::string_view bytes) = 0;
    /// Completes the output (gzip trailer, flush, rename into place). Returns false on error.
    /// Idempotent: a second call returns the first call's result.
    virtual bool close() = 0;
    /// Empty unless an operation failed; then a message naming the cause.
    const std::string& error() const { return m_error; }
    bool ok() const { return m_error.empty(); }

protected:
    std::string m_error;
};

/// Appends to a caller-owned string (tests, in-memory conversion, --diff).
class StringSink final : public ByteSink {
public:
    explicit StringSink(std::string& out) : m_out(out) {}
    bool write(std::string_view bytes) override {
        m_out.append(bytes);
        return true;
    }
    bool close() override { return true; }

private:
    std::string& m_out;
};

/// Writes to an open file descriptor it does not own (standard output: `FdSink(1, "<stdout>")`).
class FdSink final : public ByteSink {
public:
    FdSink(int fd, std::string name) : m_fd(fd), m_name(std::move(name)) {}
    bool write(std::string_view bytes) override;
    bool close() override { return ok(); }

private:
    int m_fd;
    std::string m_name;
};

/// Writes a file without ever exposing a partial result: the bytes go to a temporary file in
/// the target's directory, which close() renames over the target. When a file is being
/// replaced, close() first syncs the new bytes to disk, so that even a crash right after the
/// rename leaves either the old contents or the new ones; a new file is not synced (nothing
/// existed that a crash could lose, and waiting for the disk would dominate a conversion). The target's
/// permission bits (and owner, where allowed) are kept; a new file gets 0666 & ~umask. If
/// anything fails, or the sink is destroyed without close(), the temporary file is removed
/// and the target is untouched. A symbolic link is followed: the file it names is replaced
/// and the link stays.
class AtomicFileSink final : public ByteSink {
public:
    explicit AtomicFileSink(std::filesystem::path target);
    ~AtomicFileSink() override;
    AtomicFileSink(const AtomicFileSink&) = delete;
    AtomicFileSink& operator=(const AtomicFileSink&) = delete;

    bool write(std::string_view bytes) override;
    bool close() override;
    /// Drops the temporary file and leaves the target as it was.
    void abandon();
    const std::filesystem::path& target() const { return m_target; }

private:
    bool fail(const std::string& what, int err);
    std::filesystem::path m_target;
    std::string m_tempPath;
    int m_fd = -1;
    bool m_replacing = false;   // the target existed: sync before the rename
    bool m_closed = false;
    bool m_result = false;
};

/// gzip-compresses into another sink (RFC 1952 member, zlib `level` 0-9, -1 = default).
class GzipSink final : public ByteSink {
public:
    explicit GzipSink(ByteSink& inner, int level = -1);
    /// Owns the inner sink (one sink object per output file).
    GzipSink(std::unique_ptr<ByteSink> inner, int level = -1);
    ~GzipSink() override;
    GzipSink(const GzipSink&) = delete;
    GzipSink& operator=(const GzipSink&) = delete;

    bool write(std::string_view bytes) override;
    /// Writes the gzip trailer and closes the inner sink.
    bool close() override;

private:
    bool deflateChunk(std::string_view bytes, int flush);
    struct State;
    std::unique_ptr<State> m_state;
    std::unique_ptr<ByteSink> m_owned;
    ByteSink& m_inner;
    bool m_closed = false;
    bool m_result = false;
};

/// Writes `bytes` to `path` through an AtomicFileSink. Returns false and sets `error`.
bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         std::string* error = nullptr);

}  // namespace rib
