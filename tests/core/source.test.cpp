// SPDX-License-Identifier: Apache-2.0
// Source layer: mmap, memory, pipes, gzip (detected by magic, streamed, multi-member).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "rib/source.hpp"

using namespace rib;

namespace {

std::string gzipBytes(const std::string& plain) {
    z_stream z{};
    REQUIRE(deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
    std::string out(deflateBound(&z, plain.size()) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(plain.data()));
    z.avail_in = static_cast<uInt>(plain.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

struct TempFile {
    std::filesystem::path path;
    explicit TempFile(const std::string& bytes, const char* name = "src.rib") {
        path = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
        std::ofstream(path, std::ios::binary) << bytes;
    }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
};

/// Reads a stream to the end in small steps, keeping only what the consumer needs, as the
/// parser does; returns every byte seen, in order.
std::string drain(SourceStream& s) {
    std::string out;
    std::uint64_t consumed = 0;
    for (;;) {
        std::string_view d = s.data();
        const std::uint64_t end = s.base() + d.size();
        if (end > consumed) {
            out.append(d.substr(static_cast<std::size_t>(consumed - s.base())));
            consumed = end;
        }
        if (!s.fill(consumed)) break;
    }
    return out;
}

std::string bigText(std::size_t n) {
    std::string s;
    for (std::size_t i = 0; s.size() < n; ++i) s += "Sphere 1 -1 1 " + std::to_string(i) + "\n";
    return s;
}

}  // namespace

TEST_CASE("memory inputs: contents, name, lineText", "[source]") {
    SourceManager sm;
    FileId id = sm.addMemory("mem.rib", "WorldBegin\nSphere 1 -1 1 360\r\nWorldEnd");
    CHECK(sm.name(id) == "mem.rib");
    CHECK(sm.path(id).empty());
    CHECK(sm.compression(id) == Compression::None);
    CHECK(*sm.contents(id) == "WorldBegin\nSphere 1 -1 1 360\r\nWorldEnd");
    CHECK(*sm.lineText(SourceRange{id, 2, 8, 18, 19}) == "Sphere 1 -1 1 360");
    CHECK(*sm.lineText(SourceRange{id, 3, 1, 31, 39}) == "WorldEnd");
    CHECK_FALSE(sm.lineText(SourceRange{id, 0, 0, 5, 6}));   // binary positions have no line
    auto s = sm.stream(id);
    CHECK(s->base() == 0);
    CHECK(s->data() == *sm.contents(id));
    CHECK_FALSE(s->fill(0));
}

TEST_CASE("regular files are mapped for contents and snippets, and streamed through a read window", "[source]") {
    const std::string text = bigText(40u << 20);
    TempFile f(text);
    SourceManager sm;
    CHECK(sm.fileStreaming() == FileStreaming::Read);
    OpenError err;
    auto id = sm.open(f.path, &err);
    REQUIRE(id);
    CHECK(sm.name(*id) == f.path.string());
    CHECK(sm.path(*id) == f.path);
    CHECK(sm.compression(*id) == Compression::None);
    auto s = sm.stream(*id);
    // The window holds a read's worth, not the file.
    CHECK(s->base() == 0);
    CHECK(s->data().size() < text.size());
    CHECK(text.starts_with(s->data()));
    // Bytes inside the window come from it (no page of the mapping is touched for them);
    // the rest of the file still comes from the mapping.
    const SourceRange inWindow{*id, 1, 1, 7, 9};
    REQUIRE(sm.residentBytes(inWindow));
    CHECK(*sm.residentBytes(inWindow) == text.substr(7, 2));
    CHECK(sm.residentBytes(inWindow)->data() == s->data().data() + 7);
    const std::uint64_t far = text.size() - 100;
    CHECK(*sm.residentBytes(SourceRange{*id, 0, 0, far, far + 10}) == text.substr(far, 10));
    const std::size_t farLine = text.rfind('\n', far) + 1;
    CHECK(*sm.lineText(SourceRange{*id, 9, 1, far, far + 1}) ==
          text.substr(farLine, text.find('\n', far) - farLine));
    CHECK(drain(*s) == text);
    CHECK(sm.contents(*id)->size() == text.size());
    CHECK(*sm.contents(*id) == text);
}

TEST_CASE("a file's read window holds all of it without moving when nothing may be dropped", "[source]") {
    // As for a file that is one request: keepFrom stays at 0 to the end.
    const std::string text = bigText(3u << 20);
    TempFile f(text);
    SourceManager sm;
    auto id = sm.open(f.path);
    REQUIRE(id);
    auto s = sm.stream(*id);
    const char* start = s->data().data();
    while (s->fill(0)) CHECK(s->data().data() == start);
    CHECK(s->data() == text);
}

TEST_CASE("FileStreaming::Map streams the mapping itself, and fill releases nothing visible", "[source]") {
    const std::string text = bigText(40u << 20);   // 40 MiB: crosses the 16 MiB release step
    TempFile f(text);
    SourceManager sm;
    sm.setFileStreaming(FileStreaming::Map);
    auto id = sm.open(f.path);
    REQUIRE(id);
    auto s = sm.stream(*id);
    CHECK(s->data().size() == text.size());
    // Releasing pages behind keepFrom keeps the mapping valid: bytes refault from the file.
    CHECK_FALSE(s->fill(32u << 20));
    CHECK(s->data().substr(0, 20) == text.substr(0, 20));
    CHECK(s->data().substr(text.size() - 20) == text.substr(text.size() - 20));
    CHECK(sm.contents(*id)->size() == text.size());
}

TEST_CASE("a streamed file is the one that was mapped, up to the size it had", "[source]") {
    const std::string text = bigText(1u << 20);
    SECTION("bytes appended after open are not read") {
        TempFile f(text);
        SourceManager sm;
        auto id = sm.open(f.path);
        REQUIRE(id);
        std::ofstream(f.path, std::ios::binary | std::ios::app) << "Sphere 2 -2 2 360\n";
        auto s = sm.stream(*id);
        CHECK(drain(*s) == text);
        CHECK(s->error().empty());
    }
    SECTION("a file renamed over the path: the mapping is streamed") {
        TempFile f(text);
        TempFile other("WorldBegin\nWorldEnd\n", "other.rib");
        SourceManager sm;
        auto id = sm.open(f.path);
        REQUIRE(id);
        std::filesystem::rename(other.path, f.path);
        auto s = sm.stream(*id);
        CHECK(drain(*s) == text);
        CHECK(s->error().empty());
    }
    SECTION("a removed file: the mapping is streamed") {
        auto f = std::make_unique<TempFile>(text);
        SourceManager sm;
        auto id = sm.open(f->path);
        REQUIRE(id);
        f.reset();
        auto s = sm.stream(*id);
        CHECK(drain(*s) == text);
    }
}

TEST_CASE("open errors are reported, never thrown", "[source]") {
    SourceManager sm;
    OpenError err;
    CHECK_FALSE(sm.open("/nonexistent/dir/x.rib", &err));
    CHECK(err.message == "cannot open '/nonexistent/dir/x.rib': No such file or directory");
    CHECK_FALSE(sm.open(std::filesystem::temp_directory_path(), &err));
    CHECK(err.message.find("Is a directory") != std::string::npos);
}

TEST_CASE("empty files", "[source]") {
    TempFile f("");
    SourceManager sm;
    auto id = sm.open(f.path);
    REQUIRE(id);
    CHECK(sm.contents(*id)->empty());
    CHECK(sm.stream(*id)->data().empty());
}

TEST_CASE("gzip is detected by magic bytes, not by name, and streamed", "[source]") {
    const std::string text = bigText(3u << 20);
    TempFile f(gzipBytes(text), "plain_name.rib");
    SourceManager sm;
    auto id = sm.open(f.path);
    REQUIRE(id);
    CHECK(sm.compression(*id) == Compression::Gzip);
    auto s = sm.stream(*id);
    CHECK(s->data().size() < text.size());   // a bounded window, not the whole input
    CHECK(drain(*s) == text);
    CHECK(s->error().empty());
    CHECK(*sm.contents(*id) == text);
    // After contents(), streams read the cached bytes.
    CHECK(sm.stream(*id)->data() == text);
}

TEST_CASE("multi-member gzip (cat a.gz b.gz) and zero padding", "[source]") {
    SourceManager sm;
    FileId id = sm.addMemory("m.rib.gz", gzipBytes("Sides 1\n") + gzipBytes("Sides 2\n") + std::string(7, '\0'));
    CHECK(sm.compression(id) == Compression::Gzip);
    auto s = sm.stream(id);
    CHECK(drain(*s) == "Sides 1\nSides 2\n");
    CHECK(s->error().empty());
}

TEST_CASE("corrupt and truncated gzip report an error", "[source]") {
    std::string gz = gzipBytes(bigText(100000));
    SourceManager sm;
    FileId truncated = sm.addMemory("t.gz", gz.substr(0, gz.size() / 2));
    auto s = sm.stream(truncated);
    std::string got = drain(*s);
    CHECK(s->error() == "gzip data is truncated (unexpected end of input)");
    CHECK(got.size() > 0);
    std::string bad = gz;
    bad[20] = static_cast<char>(bad[20] ^ 0x55);
    bad[21] = static_cast<char>(bad[21] ^ 0x55);
    FileId corrupt = sm.addMemory("c.gz", bad);
    std::string e;
    CHECK_FALSE(sm.contents(corrupt, &e));
    CHECK(e.rfind("gzip data is corrupt", 0) == 0);
    FileId trailing = sm.addMemory("g.gz", gzipBytes("x") + "garbage");
    auto s2 = sm.stream(trailing);
    CHECK(drain(*s2) == "x");
    CHECK(s2->error() == "gzip: trailing bytes after the last member");
}

TEST_CASE("pipes are read, not mapped, and may be gzip", "[source]") {
    auto path = std::filesystem::temp_directory_path() / ("librib_fifo_" + std::to_string(::getpid()));
    REQUIRE(::mkfifo(path.c_str(), 0600) == 0);
    const std::string text = bigText(1u << 20);
    const std::string gz = gzipBytes(text);
    std::thread writer([&] {
        int fd = ::open(path.c_str(), O_WRONLY);
        std::size_t off = 0;
        while (off < gz.size()) {
            ssize_t n = ::write(fd, gz.data() + off, std::min<std::size_t>(4096, gz.size() - off));
            if (n <= 0) break;
            off += static_cast<std::size_t>(n);
        }
        ::close(fd);
    });
    {
        SourceManager sm;
        auto id = sm.open(path);
        REQUIRE(id);
        auto s = sm.stream(*id);
        CHECK(drain(*s) == text);
        CHECK(sm.compression(*id) == Compression::Gzip);
        // A pipe is read once: the bytes are gone unless contents() kept them.
        std::string e;
        CHECK_FALSE(sm.contents(*id, &e));
        CHECK(e == "'" + path.string() + "' is a pipe and was already read");
        CHECK(sm.stream(*id)->data().empty());
    }
    writer.join();
    std::filesystem::remove(path);
}

TEST_CASE("streamed inputs give line text while the line is resident", "[source]") {
    SourceManager sm;
    FileId id = sm.addMemory("s.gz", gzipBytes("Sides 1\nSides 2\n"));
    CHECK_FALSE(sm.lineText(SourceRange{id, 2, 1, 8, 13}));   // nothing resident yet
    auto s = sm.stream(id);
    CHECK(*sm.lineText(SourceRange{id, 2, 1, 8, 13}) == "Sides 2");
    s.reset();
    CHECK_FALSE(sm.lineText(SourceRange{id, 2, 1, 8, 13}));
}

TEST_CASE("resident bytes: whole inputs always, streamed ones inside the current window", "[source]") {
    SourceManager sm;
    FileId plain = sm.addMemory("p.rib", "Sides 1\nSides 2\n");
    CHECK(*sm.residentBytes(SourceRange{plain, 2, 1, 8, 13}) == "Sides");
    CHECK_FALSE(sm.residentBytes(SourceRange{plain, 2, 1, 8, 99}));   // past the end
    const std::string text = bigText(3u << 20);
    FileId gz = sm.addMemory("s.gz", gzipBytes(text));
    const SourceRange first{gz, 1, 1, 0, 6};
    CHECK_FALSE(sm.residentBytes(first));   // nothing read yet
    auto s = sm.stream(gz);
    CHECK(*sm.residentBytes(first) == "Sphere");
    // Once the window has moved on, the start is gone; what is in the window is there, and
    // nothing was decoded whole to get it.
    const std::uint64_t later = 2u << 20;
    while (s->base() + s->data().size() < later + 6 && s->fill(later)) {
    }
    CHECK_FALSE(sm.residentBytes(first));
    const SourceRange inside{gz, 0, 0, later, later + 6};
    CHECK(*sm.residentBytes(inside) == text.substr(later, 6));
    CHECK(s->data().size() < text.size());
    s.reset();
    CHECK_FALSE(sm.residentBytes(inside));
}

TEST_CASE("SourceRange::join and printing", "[source]") {
    SourceRange a{0, 1, 5, 4, 8}, b{0, 2, 1, 10, 12};
    CHECK(SourceRange::join(a, b) == SourceRange{0, 1, 5, 4, 12});
    CHECK(SourceRange::join(b, a) == SourceRange{0, 1, 5, 4, 12});
    CHECK(SourceRange::join(SourceRange{}, b) == b);
    std::ostringstream os;
    os << a << ' ' << SourceRange{0, 0, 0, 17, 18};
    CHECK(os.str() == "1:5 @17");
}
