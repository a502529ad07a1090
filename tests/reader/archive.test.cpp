// SPDX-License-Identifier: Apache-2.0
// The archive policy (rib/archive.hpp): order of places, variables, dirmap, zip members,
// regular files only, the confinement root, cycles by identity, and the budgets.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <map>

#include "reader_helpers.hpp"
#include "rib/archive.hpp"

using namespace rib;
using rib::test::TempDir;
using V = std::vector<std::string>;
namespace fs = std::filesystem;

namespace {


std::string ids(const test::Parsed& p) {
    std::string out;
    for (const auto& d : p.diags) out += std::string(diagInfo(d.code).id) + ";";
    return out;
}

void put16(std::string& s, unsigned v) {
    s += static_cast<char>(v & 0xff);
    s += static_cast<char>((v >> 8) & 0xff);
}
void put32(std::string& s, std::uint32_t v) {
    put16(s, v & 0xffff);
    put16(s, v >> 16);
}

/// A zip file whose members are stored (not compressed): the smallest valid zip.
std::string storedZip(const std::vector<std::pair<std::string, std::string>>& members) {
    std::string local, central;
    for (const auto& [name, data] : members) {
        const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(data.data()),
                                                          static_cast<uInt>(data.size())));
        const auto offset = static_cast<std::uint32_t>(local.size());
        local += "PK\3\4";
        put16(local, 20), put16(local, 0), put16(local, 0), put16(local, 0), put16(local, 0x21);
        put32(local, crc), put32(local, static_cast<std::uint32_t>(data.size())),
            put32(local, static_cast<std::uint32_t>(data.size()));
        put16(local, static_cast<unsigned>(name.size())), put16(local, 0);
        local += name + data;
        central += "PK\1\2";
        put16(central, 20), put16(central, 20), put16(central, 0), put16(central, 0), put16(central, 0),
            put16(central, 0x21);
        put32(central, crc), put32(central, static_cast<std::uint32_t>(data.size())),
            put32(central, static_cast<std::uint32_t>(data.size()));
        put16(central, static_cast<unsigned>(name.size())), put16(central, 0), put16(central, 0), put16(central, 0),
            put16(central, 0);
        put32(central, 0), put32(central, offset);
        central += name;
    }
    std::string out = local + central + "PK\5\6";
    put16(out, 0), put16(out, 0), put16(out, static_cast<unsigned>(members.size())),
        put16(out, static_cast<unsigned>(members.size()));
    put32(out, static_cast<std::uint32_t>(central.size())), put32(out, static_cast<std::uint32_t>(local.size()));
    put16(out, 0);
    return out;
}

/// A chain f1 .. fN in which each file reads the next twice; fN holds one request.
void writeFanOut(const TempDir& d, int n) {
    d.write("top.rib", "ReadArchive \"f1.rib\"\nReadArchive \"f1.rib\"\n");
    for (int k = 1; k < n; ++k) {
        const std::string next = "f" + std::to_string(k + 1) + ".rib";
        d.write("f" + std::to_string(k) + ".rib", "ReadArchive \"" + next + "\"\nReadArchive \"" + next + "\"\n");
    }
    d.write("f" + std::to_string(n) + ".rib", "Sides 1\n");
}

}  // namespace

TEST_CASE("archive order: search path entries, '.', relative entries against each base, -I last", "[archive]") {
    ArchiveSearch s;
    s.currentDirectory = "/cwd";
    s.inputFile = "/proj/scenes/main.rib";
    s.extraPaths = {"/opt/lib"};
    // The default path is "." (the current directory, then the input's and the including file's).
    CHECK(s.candidates("a.rib", "/proj/scenes/sub/part.rib") ==
          std::vector<fs::path>{"/cwd/a.rib", "/proj/scenes/a.rib", "/proj/scenes/sub/a.rib", "/opt/lib/a.rib"});
    // A path without "@" replaces the default: the base directories are not tried for "a.rib".
    s.setSearchPath("/show/assets:lib");
    CHECK(s.candidates("a.rib", "/proj/scenes/main.rib") ==
          std::vector<fs::path>{"/show/assets/a.rib", "/cwd/lib/a.rib", "/proj/scenes/lib/a.rib", "/opt/lib/a.rib"});
    // "&" is the previous path, "@" the default.
    s.setSearchPath("/first:&:@");
    CHECK(s.searchPath() == V{"/first", "/show/assets", "lib", "."});
    // Names starting with ./ or ../ are never searched: only the base directories.
    CHECK(s.candidates("./x.rib", "/proj/scenes/main.rib") == std::vector<fs::path>{"/cwd/./x.rib", "/proj/scenes/./x.rib"});
    CHECK(s.candidates("../x.rib", "") == std::vector<fs::path>{"/cwd/../x.rib", "/proj/scenes/../x.rib"});
    CHECK(s.candidates("/abs/x.rib", "/proj/scenes/main.rib") == std::vector<fs::path>{"/abs/x.rib"});
    // A zip member is looked up by its zip file.
    CHECK(s.candidates("/abs/pkg.zip!in/a.rib", "") == std::vector<fs::path>{"/abs/pkg.zip"});
}

TEST_CASE("archive variables: $VAR and ${VAR} in names and search paths", "[archive]") {
    ArchiveSearch s;
    s.currentDirectory = "/cwd";
    std::map<std::string, std::string> env{{"SHOW", "/shows/x"}, {"ASSET", "chair"}};
    s.environment = [&](std::string_view v) -> std::optional<std::string> {
        auto it = env.find(std::string(v));
        if (it == env.end()) return std::nullopt;
        return it->second;
    };
    CHECK(s.expand("$SHOW/${ASSET}.rib") == "/shows/x/chair.rib");
    CHECK(s.expand("cost$5.rib") == "cost$5.rib");   // `$` that starts no name stays
    std::string undefined;
    CHECK_FALSE(s.expand("${NOPE}/a.rib", &undefined));
    CHECK(undefined == "NOPE");
    ArchiveSearch::Location loc = s.locate("${NOPE}/a.rib", "");
    CHECK(loc.status == ArchiveSearch::Status::Unjudged);
    CHECK(loc.reason == "it uses $NOPE, which is not defined here");
    // In a search path an undefined variable is empty, as in rendermn.ini.
    s.setSearchPath("${SHOW}/lib:${NOPE}:@");
    CHECK(s.searchPath() == V{"/shows/x/lib", "."});

    TempDir d;
    d.write("main.rib", "ReadArchive \"${PARTS}/p.rib\"\n");
    d.write("parts/p.rib", "Sides 2\n");
    ParseOptions o;
    o.search.environment = [&](std::string_view v) -> std::optional<std::string> {
        if (v == "PARTS") return (d.path / "parts").string();
        return std::nullopt;
    };
    auto p = test::parseFollowingArchives(d.path / "main.rib", o);
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"> begin 0", "> begin 1", "Sides i:2", "< end 1", "< end 0"});
}

TEST_CASE("archive dirmap: paths of another zone are mapped to this one", "[archive]") {
    TempDir d;
    d.write("proj/geo/a.rib", "Sides 2\n");
    const std::string to = (d.path / "proj").string() + "/";
    d.write("main.rib", "Option \"searchpath\" \"dirmap\" \"[\\\"UNC\\\" \\\"//server/share/\\\" \\\"/nowhere/\\\"] "
                        "[\\\"NFS\\\" \\\"//server/share/\\\" \\\"" + to + "\\\"]\"\n"
                        "ReadArchive \"//server/share/geo/a.rib\"\n"
                        "ReadArchive \"\\\\\\\\server\\\\share\\\\geo\\\\a.rib\"\n"
                        "ReadArchive \"C:/other/b.rib\"\n");
    auto p = test::parseFollowingArchives(d.path / "main.rib");
    CHECK(p.diags.empty());
    // Both spellings of the UNC path map through the NFS mapping (to one file, one input);
    // the drive path is unjudged and passed on.
    REQUIRE(p.lines.size() == 10);
    CHECK(p.lines[1].starts_with("Option s:\"searchpath\" \"dirmap\""));
    p.lines[1] = "Option";
    CHECK(p.lines == V{"> begin 0", "Option", "> begin 1", "Sides i:2", "< end 1", "> begin 1", "Sides i:2", "< end 1",
                       "ReadArchive s:\"C:/other/b.rib\"", "< end 0"});

    ArchiveSearch s;
    CHECK(s.setDirmap("[\"NFS\" \"X:/\" \"/mnt/x/\"]"));
    CHECK(s.expand("X:\\proj\\a.rib") == "/mnt/x/proj/a.rib");
    CHECK_FALSE(s.setDirmap("[\"NFS\" \"X:/\"]"));             // two fields: malformed, kept as before
    CHECK(s.expand("X:/a.rib") == "/mnt/x/a.rib");
    s.dirmapZone = "UNC";
    CHECK(s.expand("X:/a.rib") == "X:/a.rib");
}

TEST_CASE("archive not found: the diagnostic lists the places tried, in order", "[archive]") {
    TempDir d;
    d.write("scenes/main.rib", "Option \"searchpath\" \"archive\" \"lib:@\"\nReadArchive \"nope.rib\"\n");
    auto p = test::parseFollowingArchives(d.path / "scenes/main.rib", {}, d.path);
    REQUIRE(p.where() == V{"archive-not-found 2:13"});
    V tried;
    for (const auto& n : p.diags[0].notes) tried.push_back(n.message);
    CHECK(tried == V{"tried '" + (d.path / "lib/nope.rib").string() + "'",
                     "tried '" + (d.path / "scenes/lib/nope.rib").string() + "'",
                     "tried '" + (d.path / "nope.rib").string() + "'",
                     "tried '" + (d.path / "scenes/nope.rib").string() + "'"});
}

TEST_CASE("archive: a project checked from its root finds archives relative to it", "[archive]") {
    TempDir d;
    d.write("scenes/shot.rib", "ReadArchive \"assets/chair.rib\"\n");
    d.write("assets/chair.rib", "Sides 2\n");
    auto p = test::parseFollowingArchives(d.path / "scenes/shot.rib", {}, d.path);
    CHECK(p.diags.empty());
    CHECK(p.lines == V{"> begin 0", "> begin 1", "Sides i:2", "< end 1", "< end 0"});
    // Run from elsewhere it is not found, and the root-relative place is among those tried.
    p = test::parseFollowingArchives(d.path / "scenes/shot.rib", {}, d.path / "scenes");
    CHECK(p.where() == V{"archive-not-found 1:13"});
}

TEST_CASE("archive: only regular files are read (FIFO, device, directory)", "[archive]") {
    TempDir d;
    REQUIRE(::mkfifo((d.path / "fifo.rib").c_str(), 0600) == 0);
    std::filesystem::create_directories(d.path / "dir.rib");
    d.write("main.rib", "ReadArchive \"fifo.rib\"\nReadArchive \"/dev/zero\"\nReadArchive \"dir.rib\"\nSides 1\n");
    auto p = test::parseFollowingArchives(d.path / "main.rib");   // a FIFO without a writer must not block
    CHECK(p.where() == V{"archive-not-regular 1:13", "archive-not-regular 2:13", "archive-not-regular 3:13"});
    REQUIRE(p.diags.size() == 3);
    CHECK(p.diags[0].message == "archive 'fifo.rib' ('" + (d.path / "fifo.rib").string() +
                                    "') is not read: it is a FIFO, not a regular file");
    CHECK(p.diags[1].message == "archive '/dev/zero' ('/dev/zero') is not read: it is a character device, not a regular file");
    CHECK(p.diags[2].message.ends_with("is not read: it is a directory"));
    CHECK(p.lines == V{"> begin 0", "Sides i:1", "< end 0"});

    // SourceManager::open with regularOnly refuses a device that a caller names directly.
    SourceManager sm;
    OpenError err;
    OpenOptions regular;
    regular.regularOnly = true;
    CHECK_FALSE(sm.open("/dev/zero", &err, regular));
    CHECK(err.reason == OpenError::Reason::NotRegular);
    CHECK(sm.open(d.path / "main.rib", &err, regular));
}

TEST_CASE("archive root: nothing outside it is opened, '..' and symbolic links included", "[archive]") {
    TempDir d;
    d.write("outside.rib", "Sides 9\n");
    d.write("root/inside.rib", "Sides 2\n");
    fs::create_symlink(d.path / "outside.rib", d.path / "root/link.rib");
    fs::create_symlink(d.path / "root/inside.rib", d.path / "root/good-link.rib");
    d.write("root/main.rib", "ReadArchive \"inside.rib\"\nReadArchive \"good-link.rib\"\nReadArchive \"link.rib\"\n"
                             "ReadArchive \"../outside.rib\"\nReadArchive \"" + (d.path / "outside.rib").string() + "\"\n");
    ParseOptions o;
    REQUIRE(o.search.setRoot(d.path / "root"));
    auto p = test::parseFollowingArchives(d.path / "root/main.rib", o);
    CHECK(p.where() == V{"archive-outside-root 3:13", "archive-outside-root 4:13", "archive-outside-root 5:13"});
    REQUIRE(p.diags.size() == 3);
    CHECK(p.diags[0].message.find("its real path '" + fs::canonical(d.path / "outside.rib").string() +
                                  "' is outside the archive root") != std::string::npos);
    // inside.rib and good-link.rib are one file: one input, read twice.
    CHECK(p.lines == V{"> begin 0", "> begin 1", "Sides i:2", "< end 1", "> begin 1", "Sides i:2", "< end 1", "< end 0"});
    std::string error;
    CHECK_FALSE(o.search.setRoot(d.path / "root/inside.rib", &error));
    CHECK(error.find("is not a directory") != std::string::npos);
}

TEST_CASE("archive cycles are found by file identity (hard links, symbolic links)", "[archive]") {
    TempDir d;
    d.write("a.rib", "Sides 1\nReadArchive \"b.rib\"\n");
    fs::create_hard_link(d.path / "a.rib", d.path / "b.rib");   // a.rib reads itself under another name
    auto p = test::parseFollowingArchives(d.path / "a.rib");
    CHECK(p.where() == V{"archive-cycle 2:13"});

    d.write("s/x.rib", "Sides 3\nReadArchive \"../loop/s/x.rib\"\n");
    fs::create_directory_symlink(d.path, d.path / "loop");
    p = test::parseFollowingArchives(d.path / "s/x.rib");
    CHECK(p.where() == V{"archive-cycle 2:13"});
    CHECK(p.lines == V{"> begin 0", "Sides i:3", "< end 0"});
}

TEST_CASE("archive budgets: fan-out is bounded by reads, requests and bytes, exactly at the limit", "[archive]") {
    TempDir d;
    const int n = 5;
    writeFanOut(d, n);
    // Reads: 2 + 4 + ... + 2^n. Requests: two in each of f1..f(n-1) per read, one in fn.
    std::uint64_t reads = 0, requests = 0, bytes = 0;
    for (int k = 1; k <= n; ++k) {
        const std::uint64_t times = std::uint64_t{1} << k;
        reads += times;
        requests += times * (k < n ? 2 : 1);
        bytes += times * fs::file_size(d.path / ("f" + std::to_string(k) + ".rib"));
    }
    auto run = [&](ArchiveBudget b) {
        ParseOptions o;
        o.archiveBudget = b;
        return test::parseFollowingArchives(d.path / "top.rib", o);
    };
    ArchiveBudget exact;
    exact.maxReads = reads;
    exact.maxRequests = requests;
    exact.maxBytes = bytes;
    auto p = run(exact);
    CHECK(p.diags.empty());
    CHECK(std::count(p.lines.begin(), p.lines.end(), "Sides i:1") == (1 << n));

    ArchiveBudget oneLess = exact;
    --oneLess.maxReads;
    p = run(oneLess);
    REQUIRE(ids(p) == "archive-budget;");
    CHECK(p.diags[0].message == "archive budget exceeded: more than " + std::to_string(reads - 1) +
                                    " archives read in this run; raise it with --max-archive-reads "
                                    "(ArchiveBudget::maxReads)");
    oneLess = exact;
    --oneLess.maxRequests;
    CHECK(ids(run(oneLess)) == "archive-budget;");
    oneLess = exact;
    --oneLess.maxBytes;
    CHECK(ids(run(oneLess)) == "archive-budget;");
}

TEST_CASE("archive budgets: a 40-file chain reading each file twice ends at the read budget", "[archive]") {
    TempDir d;
    writeFanOut(d, 40);
    ArchiveSession session;
    session.budget.maxReads = 1000;
    ParseOptions o;
    o.archiveSession = &session;
    auto p = test::parseFollowingArchives(d.path / "top.rib", o);
    CHECK(ids(p) == "archive-budget;");
    CHECK(session.reads() == 1001);
    CHECK(session.exhausted());
}

TEST_CASE("archive zip members: pkg.zip!member.rib is read from the zip", "[archive]") {
    TempDir d;
    d.write("pkg.zip", storedZip({{"geo/a.rib", "Sides 2\n"}, {"big.rib", std::string(4000, ' ') + "Sides 3\n"}}));
    d.write("main.rib", "ReadArchive \"pkg.zip!geo/a.rib\"\nReadArchive \"pkg.zip!missing.rib\"\n");
    auto p = test::parseFollowingArchives(d.path / "main.rib");
    CHECK(p.where() == V{"archive-read-error 2:13"});
    REQUIRE(p.diags.size() == 1);
    CHECK(p.diags[0].message == "zip archive '" + (d.path / "pkg.zip").string() + "' has no member 'missing.rib'");
    CHECK(p.lines == V{"> begin 0", "> begin 1", "Sides i:2", "< end 1", "< end 0"});

    // A member is never read past the byte budget, whatever the zip's directory says.
    d.write("big.rib", "ReadArchive \"pkg.zip!big.rib\"\n");
    ParseOptions o;
    o.archiveBudget.maxBytes = 1000;
    p = test::parseFollowingArchives(d.path / "big.rib", o);
    CHECK(ids(p) == "archive-budget;");

    // A member reading its own zip member again is a cycle.
    d.write("self.zip", storedZip({{"s.rib", "ReadArchive \"self.zip!s.rib\"\n"}}));
    d.write("self.rib", "ReadArchive \"self.zip!s.rib\"\n");
    p = test::parseFollowingArchives(d.path / "self.rib");
    CHECK(ids(p) == "archive-cycle;");
}

TEST_CASE("archive: inline archives of earlier inputs are not looked up as files", "[archive]") {
    TempDir d;
    d.write("b.rib", "ReadArchive \"box\"\nReadArchive \"other\"\n");
    ParseOptions o;
    o.search.inlineArchives = {"box"};
    auto p = test::parseFollowingArchives(d.path / "b.rib", o);
    CHECK(p.where() == V{"archive-not-found 2:13"});
    CHECK(p.lines == V{"> begin 0", "ReadArchive s:\"box\"", "< end 0"});
}
