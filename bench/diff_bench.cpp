// SPDX-License-Identifier: Apache-2.0
// rib_bench_diff: ribdiff against the reader in the same run (issue 17's targets).
//
// Every measurement is a child process timed from fork to exit, with its peak RSS from
// wait4() (process.hpp). The reader is rib_bench's parse-to-nothing worker (it hashes every
// value); ribdiff compares the ASCII scene with its binary twin (must exit 0 and print
// nothing), then with a copy of the ASCII scene in which one digit in the middle of the file
// is changed (must exit 1 and print exactly one change, with both positions).
//   rib_bench_diff --ascii FILE --binary FILE --tmp DIR [--runs N] [--clock wall|cpu]
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace fs = std::filesystem;

namespace {

double mb(std::uintmax_t bytes) { return static_cast<double>(bytes) / 1e6; }
double mib(long kib) { return static_cast<double>(kib) / 1024.0; }

std::uint64_t field(const std::string& out, const std::string& name) {
    const auto p = out.find(name + "=");
    return p == std::string::npos ? 0 : std::strtoull(out.c_str() + p + name.size() + 1, nullptr, 10);
}

/// A copy of `from` with one digit in the middle changed: the first digit after the middle
/// that follows a '.' or another digit and is followed by a digit (inside a number).
bool writeChanged(const fs::path& from, const fs::path& to, std::uint64_t& offset) {
    std::string bytes(static_cast<std::size_t>(fs::file_size(from)), '\0');
    std::ifstream in(from, std::ios::binary);
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) return false;
    for (std::size_t i = bytes.size() / 2; i + 1 < bytes.size(); ++i) {
        const auto digit = [&](std::size_t k) { return bytes[k] >= '0' && bytes[k] <= '9'; };
        if (digit(i) && (digit(i - 1) || bytes[i - 1] == '.') && digit(i + 1)) {
            bytes[i] = bytes[i] == '9' ? '8' : static_cast<char>(bytes[i] + 1);
            offset = i;
            std::ofstream out(to, std::ios::binary);
            out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
            return static_cast<bool>(out);
        }
    }
    return false;
}

}  // namespace

/// A command capturing its standard output.
bench::Command command(std::vector<std::string> argv) {
    bench::Command c;
    c.argv = std::move(argv);
    c.captureStdout = true;
    return c;
}

int main(int argc, char** argv) {
    std::string ascii, binary, tmp = fs::temp_directory_path().string(), clock = "wall";
    int runs = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) {
            std::fprintf(stderr, "rib_bench_diff: '%s' needs a value\n", a.c_str());
            return 2;
        }
        if (a == "--ascii") ascii = argv[++i];
        else if (a == "--binary") binary = argv[++i];
        else if (a == "--tmp") tmp = argv[++i];
        else if (a == "--runs") runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--clock") clock = argv[++i];
        else {
            std::fprintf(stderr, "rib_bench_diff: unknown argument '%s'\n", a.c_str());
            return 2;
        }
    }
#if defined(RIB_BENCH_RIBDIFF) && defined(RIB_BENCH_READER)
    const std::string ribdiff = RIB_BENCH_RIBDIFF, reader = RIB_BENCH_READER;
#else
    std::fprintf(stderr, "rib_bench_diff: built without ribdiff or rib_bench\n");
    return 2;
#endif
    if (ascii.empty() || binary.empty()) {
        std::fprintf(stderr, "usage: rib_bench_diff --ascii FILE --binary FILE --tmp DIR [--runs N] [--clock wall|cpu]\n");
        return 2;
    }
    const bool cpu = clock == "cpu";
    auto secs = [&](const bench::Measurement& m) { return cpu ? m.cpu : m.wall; };
    bool ok = true;
    auto fail = [&](const std::string& why) {
        std::printf("FAILED: %s\n", why.c_str());
        ok = false;
    };

    const fs::path changed = fs::path(tmp) / "bench.changed.rib";
    std::uint64_t changedAt = 0;
    if (!writeChanged(ascii, changed, changedAt)) {
        std::fprintf(stderr, "rib_bench_diff: no digit to change in %s\n", ascii.c_str());
        return 2;
    }
    const auto aBytes = fs::file_size(ascii), bBytes = fs::file_size(binary);

    const bench::Measurement ra = bench::runBest(command({reader, "--worker", ascii}), tmp, runs);
    const bench::Measurement rb = bench::runBest(command({reader, "--worker", binary}), tmp, runs);
    if (ra.exitCode != 0 || rb.exitCode != 0) fail("the reader failed: " + ra.err + rb.err);
    const std::uint64_t largest = std::max(field(ra.out, "largest"), field(rb.out, "largest"));
    if (field(ra.out, "digest") == 0 || ra.out.substr(0, 23) != rb.out.substr(0, 23))
        fail("the binary twin does not hash like the ASCII scene");

    const bench::Measurement ds = bench::runBest(command({ribdiff, ascii, binary}), tmp, runs);
    if (ds.exitCode != 0 || !ds.out.empty()) fail("ribdiff ASCII vs binary twin: exit " + std::to_string(ds.exitCode) + ", " + ds.out.substr(0, 300));

    const bench::Measurement dc = bench::runBest(command({ribdiff, ascii, changed.string()}), tmp, runs);
    const long lines = std::count(dc.out.begin(), dc.out.end(), '\n');
    if (dc.exitCode != 1 || lines != 1) fail("ribdiff one-value change: exit " + std::to_string(dc.exitCode) + ", " + std::to_string(lines) + " lines: " + dc.out.substr(0, 300));
    const bench::Measurement db = bench::runBest(command({ribdiff, binary, changed.string()}), tmp, runs);
    const long linesB = std::count(db.out.begin(), db.out.end(), '\n');
    if (db.exitCode != 1 || linesB != 1) fail("ribdiff binary vs changed ASCII: exit " + std::to_string(db.exitCode) + ", " + db.out.substr(0, 300));

    const double readBoth = secs(ra) + secs(rb), readAscii2 = 2 * secs(ra), readMixed = secs(ra) + secs(rb);
    std::printf("rib_bench_diff  best of %d runs, ratios use %s time\n", runs, cpu ? "CPU" : "wall");
    std::printf("  ASCII  %-44s %8.1f MB\n  binary %-44s %8.1f MB\n  changed: one digit at byte %" PRIu64 "\n",
                ascii.c_str(), mb(aBytes), binary.c_str(), mb(bBytes), changedAt);
    std::printf("  measurement                               wall s    cpu s   peak RSS  note\n");
    auto row = [&](const char* what, const bench::Measurement& m, const std::string& note) {
        std::printf("  %-40s %7.3f  %7.3f  %6.1f MiB  %s\n", what, m.wall, m.cpu, mib(m.maxRssKiB), note.c_str());
    };
    char note[160];
    row("parse ASCII (reader)", ra, "");
    row("parse binary twin (reader)", rb, "");
    std::snprintf(note, sizeof note, "= %.2fx the reader on both files", readBoth / secs(ds));
    row("ribdiff ASCII binary (same scene)", ds, note);
    std::snprintf(note, sizeof note, "= %.2fx the reader on both files", readAscii2 / secs(dc));
    row("ribdiff ASCII changed (one value)", dc, note);
    std::snprintf(note, sizeof note, "= %.2fx the reader on both files", readMixed / secs(db));
    row("ribdiff binary changed (one value)", db, note);
    std::printf("  reported: %s", dc.out.c_str());

    // The reader's bound (docs/performance.md) is 64 MB + the largest request; two readers
    // run at once, so twice that.
    const double bound = 2 * (64.0 + static_cast<double>(largest) / (1024.0 * 1024.0));
    const double peak = mib(std::max({ds.maxRssKiB, dc.maxRssKiB, db.maxRssKiB}));
    std::printf("Targets\n");
    auto target = [&](const char* what, const char* goal, double value, const char* unit, bool holds) {
        std::printf("  %-52s %-22s %9.2f%s  %s\n", what, goal, value, unit, holds ? "holds" : "MISSED");
        if (!holds) ok = false;
    };
    target("ribdiff same scene (ASCII vs binary) vs reader", ">= 0.5x", readBoth / secs(ds), "x", readBoth / secs(ds) >= 0.5);
    target("ribdiff one-value change vs reader", ">= 0.5x", readAscii2 / secs(dc), "x", readAscii2 / secs(dc) >= 0.5);
    char goal[64];
    std::snprintf(goal, sizeof goal, "<= %.1f MiB", bound);
    target("ribdiff peak RSS (2 x the reader's bound)", goal, peak, " MiB", peak <= bound);
    std::printf("%s\n", ok ? "all checks passed" : "SOME CHECKS FAILED");
    return ok ? 0 : 1;
}
