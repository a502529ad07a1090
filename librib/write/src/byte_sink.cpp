// SPDX-License-Identifier: Apache-2.0
// Byte sinks: file descriptors, atomic file replacement (temp + rename) and gzip.
#include "rib/write/byte_sink.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace rib {

namespace {

bool writeAll(int fd, std::string_view bytes, int& err) {
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            err = errno;
            return false;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace

bool FdSink::write(std::string_view bytes) {
    if (!ok()) return false;
    int err = 0;
    if (!writeAll(m_fd, bytes, err)) {
        m_error = "cannot write " + m_name + ": " + std::strerror(err);
        return false;
    }
    return true;
}

AtomicFileSink::AtomicFileSink(std::filesystem::path target) : m_target(std::move(target)) {
    // Replace what a symbolic link points to, not the link itself.
    std::error_code ec;
    if (std::filesystem::is_symlink(m_target, ec)) {
        std::filesystem::path real = std::filesystem::weakly_canonical(m_target, ec);
        if (!ec) m_target = real;
    }
    std::filesystem::path dir = m_target.parent_path();
    std::string name = m_target.filename().string();
    std::string pattern = (dir.empty() ? std::string() : dir.string() + "/") + "." + name + ".tmp-XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    m_fd = ::mkstemp(buf.data());
    if (m_fd < 0) {
        fail("cannot create a temporary file next to " + m_target.string(), errno);
        return;
    }
    m_tempPath.assign(buf.data());
    struct stat st {};
    if (::stat(m_target.c_str(), &st) == 0) {
        m_replacing = true;
        // Keep the target's permissions and, where we may, its owner.
        if (::fchmod(m_fd, st.st_mode & 07777) != 0) {
            fail("cannot set permissions of " + m_tempPath, errno);
            return;
        }
        if (st.st_uid != ::geteuid() || st.st_gid != ::getegid()) {
            [[maybe_unused]] int ignored = ::fchown(m_fd, st.st_uid, st.st_gid);
        }
    } else {
        mode_t mask = ::umask(0);
        ::umask(mask);
        if (::fchmod(m_fd, 0666 & ~mask) != 0) {
            fail("cannot set permissions of " + m_tempPath, errno);
            return;
        }
    }
}

AtomicFileSink::~AtomicFileSink() {
    if (!m_closed) abandon();
}

bool AtomicFileSink::fail(const std::string& what, int err) {
    if (m_error.empty()) m_error = what + ": " + std::strerror(err);
    abandon();
    return false;
}

void AtomicFileSink::abandon() {
    if (m_fd >= 0) {
        ::close(m_fd);
        m_fd = -1;
    }
    if (!m_tempPath.empty()) {
        ::unlink(m_tempPath.c_str());
        m_tempPath.clear();
    }
    if (m_error.empty()) m_error = "output abandoned";
    m_closed = true;
    m_result = false;
}

bool AtomicFileSink::write(std::string_view bytes) {
    if (!ok() || m_fd < 0) return false;
    int err = 0;
    if (!writeAll(m_fd, bytes, err)) return fail("cannot write " + m_target.string(), err);
    return true;
}

bool AtomicFileSink::close() {
    if (m_closed) return m_result;
    if (!ok() || m_fd < 0) {
        abandon();
        return false;
    }
    if (m_replacing && ::fsync(m_fd) != 0 && errno != EINVAL) return fail("cannot sync " + m_tempPath, errno);
    if (::close(m_fd) != 0) {
        m_fd = -1;
        return fail("cannot close " + m_tempPath, errno);
    }
    m_fd = -1;
    if (::rename(m_tempPath.c_str(), m_target.c_str()) != 0)
        return fail("cannot rename " + m_tempPath + " to " + m_target.string(), errno);
    m_tempPath.clear();
    m_closed = true;
    m_result = true;
    return true;
}

struct GzipSink::State {
    z_stream z{};
    bool init = false;
    std::vector<unsigned char> out = std::vector<unsigned char>(1 << 16);
};

GzipSink::GzipSink(ByteSink& inner, int level) : m_state(std::make_unique<State>()), m_inner(inner) {
    if (level < -1 || level > 9) level = -1;
    // windowBits 15 + 16: a gzip header and trailer instead of zlib's.
    if (deflateInit2(&m_state->z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        m_error = "cannot initialise gzip compression";
    else
        m_state->init = true;
}

GzipSink::GzipSink(std::unique_ptr<ByteSink> inner, int level) : GzipSink(*inner, level) {
    m_owned = std::move(inner);
}

GzipSink::~GzipSink() {
    if (m_state->init) deflateEnd(&m_state->z);
}

bool GzipSink::deflateChunk(std::string_view bytes, int flush) {
    z_stream& z = m_state->z;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = static_cast<uInt>(bytes.size());
    for (;;) {
        z.next_out = m_state->out.data();
        z.avail_out = static_cast<uInt>(m_state->out.size());
        int rc = deflate(&z, flush);
        if (rc == Z_STREAM_ERROR) {
            m_error = "gzip compression failed";
            return false;
        }
        std::size_t produced = m_state->out.size() - z.avail_out;
        if (produced > 0 &&
            !m_inner.write(std::string_view(reinterpret_cast<const char*>(m_state->out.data()), produced))) {
            m_error = m_inner.error();
            return false;
        }
        if (flush == Z_FINISH ? rc == Z_STREAM_END : (z.avail_in == 0 && z.avail_out != 0)) break;
    }
    return true;
}

bool GzipSink::write(std::string_view bytes) {
    if (!ok()) return false;
    // Large inputs are fed in pieces so avail_in (32-bit) cannot overflow.
    constexpr std::size_t kPiece = std::size_t{1} << 30;
    while (bytes.size() > kPiece) {
        if (!deflateChunk(bytes.substr(0, kPiece), Z_NO_FLUSH)) return false;
        bytes.remove_prefix(kPiece);
    }
    return deflateChunk(bytes, Z_NO_FLUSH);
}

bool GzipSink::close() {
    if (m_closed) return m_result;
    m_closed = true;
    m_result = ok() && deflateChunk({}, Z_FINISH);
    bool innerOk = m_inner.close();
    if (m_result && !innerOk) {
        m_error = m_inner.error();
        m_result = false;
    }
    return m_result;
}

bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes, std::string* error) {
    AtomicFileSink sink(path);
    if (sink.write(bytes) && sink.close()) return true;
    if (error) *error = sink.error();
    return false;
}

}  // namespace rib
