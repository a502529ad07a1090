// SPDX-License-Identifier: Apache-2.0
// unifiedDiff output, and the byte sinks: atomic replacement, permissions, failures, gzip.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "corpus.hpp"
#include "rib/source.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/diff.hpp"

using namespace rib;
namespace fs = std::filesystem;

namespace {

fs::path scratchDir(const char* name) {
    fs::path d = fs::temp_directory_path() / ("librib-write-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void writePlain(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

std::size_t entries(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace

TEST_CASE("unified diff of a changed line with context", "[write][diff]") {
    const std::string a = "1\n2\n3\n4\n5\n6\n7\n8\n9\n";
    const std::string b = "1\n2\n3\n4\nfive\n6\n7\n8\n9\n";
    CHECK(unifiedDiff(a, b, "a.rib", "b.rib") ==
          "--- a.rib\n+++ b.rib\n"
          "@@ -2,7 +2,7 @@\n 2\n 3\n 4\n-5\n+five\n 6\n 7\n 8\n");
    CHECK(unifiedDiff(a, a, "a", "b").empty());
}

TEST_CASE("unified diff: insertions, deletions, separate hunks, missing final newline", "[write][diff]") {
    CHECK(unifiedDiff("", "x\n", "a", "b") == "--- a\n+++ b\n@@ -0,0 +1 @@\n+x\n");
    CHECK(unifiedDiff("x\ny\n", "x\n", "a", "b") == "--- a\n+++ b\n@@ -1,2 +1 @@\n x\n-y\n");
    CHECK(unifiedDiff("x", "x\n", "a", "b") ==
          "--- a\n+++ b\n@@ -1 +1 @@\n-x\n\\ No newline at end of file\n+x\n");
    std::string a, b;
    for (int i = 1; i <= 20; ++i) {
        a += std::to_string(i) + "\n";
        b += (i == 2 ? std::string("two") : i == 19 ? std::string("nineteen") : std::to_string(i)) + "\n";
    }
    CHECK(unifiedDiff(a, b, "a", "b", DiffOptions{1, 2000}) ==
          "--- a\n+++ b\n"
          "@@ -1,3 +1,3 @@\n 1\n-2\n+two\n 3\n"
          "@@ -18,3 +18,3 @@\n 18\n-19\n+nineteen\n 20\n");
}

TEST_CASE("unified diff beyond the edit limit is still a correct diff", "[write][diff]") {
    std::string a, b;
    for (int i = 0; i < 50; ++i) {
        a += 'a';
        a += std::to_string(i);
        a += '\n';
        b += 'b';
        b += std::to_string(i);
        b += '\n';
    }
    std::string d = unifiedDiff(a, b, "x", "y", DiffOptions{3, 10});
    CHECK(d.rfind("--- x\n+++ y\n@@ -1,50 +1,50 @@\n-a0\n", 0) == 0);
    CHECK(d.find("+b49\n") != std::string::npos);
}

TEST_CASE("AtomicFileSink replaces the target and keeps its permissions", "[write][sink]") {
    fs::path dir = scratchDir("perm");
    fs::path target = dir / "scene.rib";
    writePlain(target, "old\n");
    REQUIRE(::chmod(target.c_str(), 0640) == 0);
    std::string err;
    REQUIRE(writeFileAtomically(target, "new\n", &err));
    CHECK(test::readFile(target) == "new\n");
    struct stat st {};
    REQUIRE(::stat(target.c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0640);
    CHECK(entries(dir) == 1);   // no temporary file left behind
    fs::remove_all(dir);
}

TEST_CASE("AtomicFileSink abandoned or failing leaves the original untouched", "[write][sink]") {
    fs::path dir = scratchDir("fail");
    fs::path target = dir / "scene.rib";
    writePlain(target, "precious\n");
    {
        AtomicFileSink sink(target);
        CHECK(sink.write("partial"));
        // destroyed without close(): as if the program stopped here
    }
    CHECK(test::readFile(target) == "precious\n");
    CHECK(entries(dir) == 1);

    // A write that fails half way (file size limit, as a full disk would): run it in a child
    // process so the limit does not leak into the test runner.
    const std::string big(1 << 20, 'x');
    pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::signal(SIGXFSZ, SIG_IGN);
        struct rlimit lim {4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &lim);
        AtomicFileSink sink(target);
        bool wrote = sink.write(big);
        bool closed = sink.close();
        ::_exit(!wrote && !closed && !sink.error().empty() ? 0 : 1);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(test::readFile(target) == "precious\n");
    CHECK(entries(dir) == 1);

    // A directory that does not exist: the error names the target.
    AtomicFileSink missing(dir / "no" / "such.rib");
    CHECK_FALSE(missing.write("x"));
    CHECK_FALSE(missing.close());
    CHECK(missing.error().find("such.rib") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("GzipSink output is read back by the source layer", "[write][sink]") {
    std::string compressed;
    StringSink inner(compressed);
    GzipSink gz(inner, 9);
    std::string text;
    for (int i = 0; i < 2000; ++i) text += "Sphere 1 -1 1 360\n";
    REQUIRE(gz.write(text.substr(0, 1000)));
    REQUIRE(gz.write(text.substr(1000)));
    REQUIRE(gz.close());
    REQUIRE(compressed.size() > 2);
    CHECK(static_cast<unsigned char>(compressed[0]) == 0x1F);
    CHECK(static_cast<unsigned char>(compressed[1]) == 0x8B);
    CHECK(compressed.size() < text.size() / 20);
    SourceManager sm;
    FileId id = sm.addMemory("z", compressed);
    CHECK(sm.compression(id) == Compression::Gzip);
    CHECK(*sm.contents(id) == text);
}
