// SPDX-License-Identifier: Apache-2.0
// rib_bench: parse-to-nothing throughput and peak memory, against wc/cat/zcat baselines.
//
// Every measurement is a separate child process (this program re-run in --worker mode, or a
// baseline or tool), timed from fork to exit, with its peak RSS from wait4(). The worker
// hashes every bound value, and the run fails unless the ASCII, binary and gzip twins (and
// every tool output that must mean the same) give the same hash: a fast but wrong path
// cannot pass. See docs/performance.md.
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "checksum.hpp"
#include "process.hpp"
#include "rib/diagnostics.hpp"
#include "rib/parser.hpp"
#include "rib/source.hpp"

namespace fs = std::filesystem;

namespace {

const char* const kUsage = R"(usage: rib_bench --ascii FILE [--binary FILE] [--gzip FILE] [--big FILE]...
                 [--multi FILE]... [--runs N] [--tmp DIR] [--no-pipe] [--clock wall|cpu]
                 [--ribcheck PROG] [--ribfmt PROG] [--ribconv PROG]
Measures librib's parse-to-nothing (MB/s, peak RSS) against wc -w, cat and zcat on the same
files, checks that the ASCII, binary and gzip twins give the same call-stream checksum, then
times the tools (defaults: the ones built alongside; '' skips one) against the parse.
  --big FILE    further ASCII files for the streaming-memory table (e.g. 1 GB)
  --multi FILE  several files for the ribcheck -j 2 speed-up
  --runs N      runs per measurement, the fastest is reported (default 3)
  --tmp DIR     where tool outputs go (default: the ASCII file's directory)
  --no-pipe     skip parsing from a pipe
  --clock C     ratios and MB/s from wall time (default) or from the measured process's
                CPU time (for a machine other work is using; -j speed-ups stay wall time)
Exit status: 0 if every parse succeeded and every checksum agrees (a missed target is
reported, not fatal), 1 on a correctness failure, 2 on a usage error.
)";

// ---- worker: one parse-to-nothing run, result on stdout --------------------------------------

class CountingSink final : public rib::DiagnosticSink {
public:
    void report(const rib::Diagnostic& d) override {
        if (d.severity < rib::Severity::Error) return;
        if (errors++ == 0) first = d.message;
    }
    std::size_t errors = 0;
    std::string first;
};

/// How a worker parses: hashing every call; with a handler that ignores every call (what
/// the checksum itself costs); or hashing, with regular files streamed from their mapping
/// instead of read (rib::FileStreaming::Map, the alternative the default was chosen over).
enum class WorkerMode { Hash, Ignore, Mapped };
constexpr const char* kWorkerFlags[] = {"--worker", "--worker-ignore", "--worker-mapped"};

int worker(const std::string& file, WorkerMode mode) {
    rib::SourceManager sources;
    if (mode == WorkerMode::Mapped) sources.setFileStreaming(rib::FileStreaming::Map);
    CountingSink sink;
    rib::DiagnosticEngine diags(sink, sources);
    std::optional<rib::FileId> id;
    if (file == "-") {
        id = sources.openStdin();
    } else {
        rib::OpenError err;
        id = sources.open(file, &err);
        if (!id) {
            std::fprintf(stderr, "%s\n", err.message.c_str());
            return 2;
        }
    }
    bench::ChecksumHandler handler;
    rib::RequestHandler ignore;
    rib::parse(sources, *id, mode == WorkerMode::Ignore ? ignore : static_cast<rib::RequestHandler&>(handler), diags);
    std::printf("digest=%016" PRIx64 " calls=%" PRIu64 " params=%" PRIu64 " values=%" PRIu64
                " largest=%" PRIu64 " errors=%zu\n",
                handler.digest(), handler.calls(), handler.params(), handler.values(),
                handler.largestRequest(), sink.errors);
    if (sink.errors) std::fprintf(stderr, "first error: %s\n", sink.first.c_str());
    return 0;
}

// ---- driver ----------------------------------------------------------------------------------

struct ParseResult {
    bench::Measurement m;
    std::string digest;
    std::uint64_t calls = 0, values = 0, largest = 0, errors = 0;
    bool ok = false;
};

std::uint64_t field(const std::string& line, const std::string& key) {
    const auto at = line.find(key + "=");
    if (at == std::string::npos) return 0;
    return std::strtoull(line.c_str() + at + key.size() + 1, nullptr, 10);
}

// Which clock the ratios use: wall time (default), or the measured process's user+system CPU
// time (--clock cpu), which other processes competing for the cores do not inflate.
bool g_cpuClock = false;
double T(const bench::Measurement& m) { return g_cpuClock ? m.cpu : m.wall; }

double mb(std::uint64_t bytes) { return static_cast<double>(bytes) / 1e6; }
double mib(long kib) { return static_cast<double>(kib) / 1024.0; }
std::uint64_t fileSize(const std::string& p) {
    std::error_code ec;
    const auto s = fs::file_size(p, ec);
    return ec ? 0 : s;
}

std::string cpuName() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

class Bench {
public:
    std::string self;
    std::string tmp;
    int runs = 3;
    int failures = 0;   // correctness failures: decide the exit status
    struct Target {
        std::string what, goal, measured;
        bool holds;
    };
    std::vector<Target> targets;

    ParseResult parse(const std::string& file, const std::string& pipeFrom = {}, WorkerMode mode = WorkerMode::Hash) {
        bench::Command c;
        c.argv = {self, kWorkerFlags[static_cast<int>(mode)], pipeFrom.empty() ? file : "-"};
        c.pipeFromFile = pipeFrom;
        c.captureStdout = true;
        ParseResult r;
        r.m = bench::runBest(c, tmp, runs);
        r.ok = r.m.exitCode == 0 && r.m.out.find("digest=") != std::string::npos;
        if (r.ok) {
            const auto at = r.m.out.find("digest=") + 7;
            r.digest = r.m.out.substr(at, 16);
            r.calls = field(r.m.out, "calls");
            r.values = field(r.m.out, "values");
            r.largest = field(r.m.out, "largest");
            r.errors = field(r.m.out, "errors");
        }
        if (!r.ok || r.errors) {
            ++failures;
            std::printf("  FAILED: parse of %s: exit %d, %" PRIu64 " errors\n%s", file.c_str(), r.m.exitCode,
                        r.errors, indent(r.m.err).c_str());
        }
        return r;
    }

    bench::Measurement tool(std::vector<std::string> argv, const std::string& stdoutFile = {},
                            const std::string& stdinFile = {}, const std::string& removeFirst = {}) {
        bench::Command c;
        c.argv = std::move(argv);
        c.stdoutFile = stdoutFile;
        c.stdinFile = stdinFile;
        c.removeFirst = removeFirst;
        bench::Measurement m = bench::runBest(c, tmp, runs);
        if (m.exitCode != 0) {
            ++failures;
            std::printf("  FAILED: %s exited %d\n%s", c.argv[0].c_str(), m.exitCode, indent(m.err).c_str());
        }
        return m;
    }

    static std::string indent(const std::string& text) {
        std::string out;
        std::istringstream in(text);
        std::string line;
        for (int n = 0; std::getline(in, line) && n < 8; ++n) out += "    | " + line + "\n";
        return out;
    }

    static void header() {
        std::printf("  %-34s %8s %8s %9s %10s  %s\n", "measurement", "wall s", "cpu s", "MB/s", "peak RSS",
                    "note");
    }
    static void row(const std::string& what, const bench::Measurement& m, std::uint64_t bytes,
                    const std::string& note = {}) {
        std::printf("  %-34s %8.3f %8.3f %9.1f %6.1f MiB  %s\n", what.c_str(), m.wall, m.cpu,
                    mb(bytes) / T(m), mib(m.maxRssKiB), note.c_str());
    }

    void target(std::string what, std::string goal, double value, double bound, bool atLeast,
                const char* unit) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f%s", value, unit);
        targets.push_back({std::move(what), std::move(goal), buf, atLeast ? value >= bound : value <= bound});
    }

    void checkSame(const std::string& what, const ParseResult& a, const ParseResult& b) {
        const bool same = a.ok && b.ok && a.digest == b.digest && a.calls == b.calls;
        std::printf("  %-44s %s (%s vs %s)\n", what.c_str(), same ? "same" : "DIFFERENT",
                    a.digest.c_str(), b.digest.c_str());
        if (!same) ++failures;
    }
};

std::string ratio(double x, const char* of) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "= %.2fx %s", x, of);
    return buf;
}

}  // namespace

int main(int argc, char** argv) {
    std::string ascii, binary, gzip, tmp, ribcheck, ribfmt, ribconv;
    std::vector<std::string> big, multi;
    int runs = 3;
    bool pipe = true;
#ifdef RIB_BENCH_RIBCHECK
    ribcheck = RIB_BENCH_RIBCHECK;
#endif
#ifdef RIB_BENCH_RIBFMT
    ribfmt = RIB_BENCH_RIBFMT;
#endif
#ifdef RIB_BENCH_RIBCONV
    ribconv = RIB_BENCH_RIBCONV;
#endif
    // Internal mode used by the measurements: parse one file ('-' = stdin), print the checksum.
    for (int m = 0; m < 3; ++m)
        if (argc == 3 && std::string_view(argv[1]) == kWorkerFlags[m]) return worker(argv[2], static_cast<WorkerMode>(m));
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--no-pipe") {
            pipe = false;
        } else if (!hasValue) {
            std::fprintf(stderr, "rib_bench: '%s' needs a value or is unknown\n%s", argv[i], kUsage);
            return 2;
        } else if (a == "--ascii") {
            ascii = argv[++i];
        } else if (a == "--binary") {
            binary = argv[++i];
        } else if (a == "--gzip") {
            gzip = argv[++i];
        } else if (a == "--big") {
            big.emplace_back(argv[++i]);
        } else if (a == "--multi") {
            multi.emplace_back(argv[++i]);
        } else if (a == "--runs") {
            runs = std::atoi(argv[++i]);
        } else if (a == "--tmp") {
            tmp = argv[++i];
        } else if (a == "--clock") {
            const std::string_view c = argv[++i];
            if (c != "wall" && c != "cpu") {
                std::fprintf(stderr, "rib_bench: --clock is 'wall' or 'cpu'\n");
                return 2;
            }
            g_cpuClock = c == "cpu";
        } else if (a == "--ribcheck") {
            ribcheck = argv[++i];
        } else if (a == "--ribfmt") {
            ribfmt = argv[++i];
        } else if (a == "--ribconv") {
            ribconv = argv[++i];
        } else {
            std::fprintf(stderr, "rib_bench: unknown option '%s'\n%s", argv[i], kUsage);
            return 2;
        }
    }
    if (ascii.empty()) {
        std::fprintf(stderr, "rib_bench: --ascii FILE is required\n%s", kUsage);
        return 2;
    }

    Bench b;
    b.self = fs::canonical("/proc/self/exe").string();
    b.tmp = tmp.empty() ? fs::absolute(ascii).parent_path().string() : tmp;
    b.runs = std::max(1, runs);

    const std::uint64_t asciiBytes = fileSize(ascii);
    if (asciiBytes == 0) {
        std::fprintf(stderr, "rib_bench: cannot read '%s'\n", ascii.c_str());
        return 2;
    }

    // Context, so every table says where it came from.
    char date[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    utsname un{};
    uname(&un);
    std::string load;
    std::getline(std::ifstream("/proc/loadavg"), load);
    std::printf("rib_bench  %s  %s, %ld CPUs, Linux %s\n  best of %d runs, load average %s\n", date,
                cpuName().c_str(), sysconf(_SC_NPROCESSORS_ONLN), un.release, b.runs,
                load.substr(0, load.find(' ', load.find(' ', load.find(' ') + 1) + 1)).c_str());
    std::printf("  ratios and MB/s use %s\n", g_cpuClock ? "CPU time (user+sys of the measured process)" : "wall time");
    std::printf("  ASCII  %-40s %10.1f MB\n", ascii.c_str(), mb(asciiBytes));
    if (!binary.empty())
        std::printf("  binary %-40s %10.1f MB (%.1f%% of ASCII)\n", binary.c_str(), mb(fileSize(binary)),
                    100.0 * static_cast<double>(fileSize(binary)) / static_cast<double>(asciiBytes));
    if (!gzip.empty())
        std::printf("  gzip   %-40s %10.1f MB (%.1f%% of ASCII)\n", gzip.c_str(), mb(fileSize(gzip)),
                    100.0 * static_cast<double>(fileSize(gzip)) / static_cast<double>(asciiBytes));

    // Warm the page cache so no measurement pays for the disk.
    for (const std::string& f : {ascii, binary, gzip})
        if (!f.empty()) bench::runOnce({{"cat", f}, {}, {}, {}, false, {}}, b.tmp);

    std::printf("\nBaselines and the reader (MB/s over the bytes of the file read; gzip over decompressed bytes)\n");
    Bench::header();
    // wc -w under C.UTF-8: coreutils 9.1 counts faster there than under C/POSIX, so this is
    // the stricter baseline, and pinning it makes the figure independent of the caller's locale.
    const bench::Measurement wc = b.tool({"env", "LC_ALL=C.UTF-8", "wc", "-w", ascii});
    Bench::row("wc -w FILE (LC_ALL=C.UTF-8)", wc, asciiBytes);
    const bench::Measurement cat = b.tool({"cat", ascii});
    Bench::row("cat FILE > /dev/null", cat, asciiBytes);
    bench::Measurement zcat;
    if (!gzip.empty()) {
        zcat = b.tool({"zcat", gzip});
        Bench::row("zcat FILE.gz > /dev/null", zcat, asciiBytes);
    }

    const ParseResult pa = b.parse(ascii);
    Bench::row("parse ASCII", pa.m, asciiBytes, ratio(T(wc) / T(pa.m), "wc -w"));
    const ParseResult pn = b.parse(ascii, {}, WorkerMode::Ignore);
    {
        char note[64];
        std::snprintf(note, sizeof note, "(the checksum adds %.0f%%)", 100 * (T(pa.m) / T(pn.m) - 1));
        Bench::row("parse ASCII, handler ignores calls", pn.m, asciiBytes, note);
    }
    // The default reads regular files through a window; streaming the mapping is the
    // alternative, measured here so the choice is re-checked on every machine.
    auto mappedNote = [](const ParseResult& read, const ParseResult& mapped) {
        char note[64];
        std::snprintf(note, sizeof note, "(the read window is %.2fx as fast)", T(mapped.m) / T(read.m));
        return std::string(note);
    };
    const ParseResult pam = b.parse(ascii, {}, WorkerMode::Mapped);
    Bench::row("parse ASCII, streaming the mapping", pam.m, asciiBytes, mappedNote(pa, pam));
    b.target("ASCII parse vs wc -w", ">= 2x (aim 3x)", T(wc) / T(pa.m), 2.0, true, "x");

    ParseResult pb, pbm, pg;
    if (!binary.empty()) {
        pb = b.parse(binary);
        Bench::row("parse binary", pb.m, fileSize(binary),
                   ratio(T(pa.m) / T(pb.m), "ASCII parse speed on the same scene"));
        char scene[64];
        std::snprintf(scene, sizeof scene, "scene rate %.1f MB/s of ASCII", mb(asciiBytes) / T(pb.m));
        std::printf("  %-34s %s\n", "", scene);
        b.target("binary parse vs ASCII parse (same scene)", ">= 3x", T(pa.m) / T(pb.m), 3.0, true, "x");
        pbm = b.parse(binary, {}, WorkerMode::Mapped);
        Bench::row("parse binary, streaming the mapping", pbm.m, fileSize(binary), mappedNote(pb, pbm));
    }
    if (!gzip.empty()) {
        pg = b.parse(gzip);
        Bench::row("parse gzip", pg.m, asciiBytes, ratio(T(pg.m) / T(zcat), "the time of zcat"));
        b.target("gzip parse time vs zcat time", "<= 1.5x", T(pg.m) / T(zcat), 1.5, false, "x");
    }

    std::printf("\nChecksums of the call stream (request ids, every value bit-exact)\n");
    std::printf("  ASCII: %s, %" PRIu64 " calls, %" PRIu64 " values\n", pa.digest.c_str(), pa.calls, pa.values);
    b.checkSame("ASCII, streaming the mapping == ASCII", pam, pa);
    if (!binary.empty()) b.checkSame("binary twin == ASCII", pb, pa);
    if (!binary.empty()) b.checkSame("binary, streaming the mapping == ASCII", pbm, pa);
    if (!gzip.empty()) b.checkSame("gzip twin == ASCII", pg, pa);

    // Larger files: throughput again, and memory must not grow with the size.
    struct MemRow {
        std::string what, file;
        ParseResult r;
        std::uint64_t size;
    };
    std::vector<MemRow> memRows;
    memRows.push_back({"ASCII file (read window)", ascii, pa, asciiBytes});
    memRows.push_back({"ASCII file, streaming the mapping", ascii, pam, asciiBytes});
    if (!binary.empty()) memRows.push_back({"binary file (read window)", binary, pb, fileSize(binary)});
    if (!gzip.empty()) memRows.push_back({"gzip, streamed", gzip, pg, asciiBytes});
    if (pipe) {
        const ParseResult pp = b.parse("<pipe>", ascii);
        b.checkSame("ASCII from a pipe == ASCII", pp, pa);
        memRows.push_back({"ASCII from a pipe (cat FILE | parse)", ascii, pp, asciiBytes});
        if (!gzip.empty()) {
            const ParseResult pz = b.parse("<pipe>", gzip);
            b.checkSame("gzip from a pipe == ASCII", pz, pa);
            memRows.push_back({"gzip from a pipe", gzip, pz, asciiBytes});
        }
    }
    if (!big.empty()) {
        std::printf("\nLarger files\n");
        Bench::header();
    }
    for (const std::string& f : big) {
        bench::runOnce({{"cat", f}, {}, {}, {}, false, {}}, b.tmp);
        const bench::Measurement w = b.tool({"env", "LC_ALL=C.UTF-8", "wc", "-w", f});
        Bench::row("wc -w " + fs::path(f).filename().string(), w, fileSize(f));
        const ParseResult r = b.parse(f);
        Bench::row("parse " + fs::path(f).filename().string(), r.m, fileSize(f), ratio(T(w) / T(r.m), "wc -w"));
        memRows.push_back({"ASCII file (read window)", f, r, fileSize(f)});
        if (pipe) {
            const ParseResult pp = b.parse("<pipe>", f);
            b.checkSame("pipe == file", pp, r);
            memRows.push_back({"ASCII from a pipe", f, pp, fileSize(f)});
        }
    }

    // Streaming memory: the bound is 64 MB plus the largest single request, whatever the size.
    std::printf("\nStreaming memory (parse-to-nothing peak RSS; bound = 64 MB + the largest request's bytes)\n");
    std::printf("  %-38s %-14s %9s %12s %10s %9s\n", "input", "file", "size MB", "largest MiB", "peak RSS",
                "bound");
    for (const MemRow& row : memRows) {
        if (!row.r.ok) continue;
        const double largest = static_cast<double>(row.r.largest) / (1024.0 * 1024.0);
        const double bound = 64e6 / (1024.0 * 1024.0) + largest;   // 64 MB (10^6), strictly
        const double rss = mib(row.r.m.maxRssKiB);
        const std::string name = fs::path(row.file).filename().string();
        std::printf("  %-38s %-14s %9.1f %12.2f %6.1f MiB %s\n", row.what.c_str(), name.c_str(), mb(row.size),
                    largest, rss, rss <= bound ? "holds" : "EXCEEDED");
        char goal[32];
        std::snprintf(goal, sizeof goal, "<= %.1f MiB", bound);
        b.target("peak RSS, " + row.what + " (" + name + ")", goal, rss, bound, false, " MiB");
    }

    // The tools, when built: each against the reader's parse-to-nothing on the same input.
    auto exists = [](const std::string& p) { return !p.empty() && access(p.c_str(), X_OK) == 0; };
    if (exists(ribcheck) || exists(ribfmt) || exists(ribconv)) {
        std::printf("\nTools (ratio = reader parse time / tool time, i.e. throughput relative to the reader)\n");
        Bench::header();
    }
    if (exists(ribcheck)) {
        const bench::Measurement m = b.tool({ribcheck, "--no-config", ascii});
        Bench::row("ribcheck FILE", m, asciiBytes, ratio(T(pa.m) / T(m), "parse"));
        b.target("ribcheck vs parse", ">= 0.7x", T(pa.m) / T(m), 0.7, true, "x");
        if (multi.size() >= 2) {
            std::uint64_t total = 0;
            std::vector<std::string> args1 = {ribcheck, "--no-config", "-j", "1"},
                                     args2 = {ribcheck, "--no-config", "-j", "2"};
            for (const std::string& f : multi) {
                total += fileSize(f);
                args1.push_back(f);
                args2.push_back(f);
                bench::runOnce({{"cat", f}, {}, {}, {}, false, {}}, b.tmp);
            }
            const std::string n = std::to_string(multi.size());
            const bench::Measurement j1 = b.tool(args1);
            Bench::row("ribcheck -j 1 (" + n + " files)", j1, total);
            const bench::Measurement j2 = b.tool(args2);
            Bench::row("ribcheck -j 2 (" + n + " files)", j2, total, ratio(j1.wall / j2.wall, "speed-up"));
            b.target("ribcheck -j 2 speed-up over " + n + " files", ">= 1.8x (near-linear)", j1.wall / j2.wall,
                     1.8, true, "x");
        }
    }
    if (exists(ribfmt)) {
        const std::string out = b.tmp + "/bench.ribfmt.rib";
        const bench::Measurement m = b.tool({ribfmt, ascii}, out);
        Bench::row("ribfmt FILE > out", m, asciiBytes, ratio(T(pa.m) / T(m), "parse"));
        b.target("ribfmt vs parse", ">= 0.5x", T(pa.m) / T(m), 0.5, true, "x");
        b.checkSame("ribfmt output == ASCII", b.parse(out), pa);
        fs::remove(out);
    }
    if (exists(ribconv)) {
        const std::string toBin = b.tmp + "/bench.ribconv.ribb", toAscii = b.tmp + "/bench.ribconv.rib";
        // Each run writes a new file, as a farm's conversion does. Replacing an existing file
        // adds the wait for the disk (the sink syncs before it renames over old contents),
        // which measures the disk, not the conversion: that is the informational row below.
        const bench::Measurement mb1 = b.tool({ribconv, "--binary", "-o", toBin, ascii}, {}, {}, toBin);
        Bench::row("ribconv --binary (ASCII -> binary)", mb1, asciiBytes, ratio(T(pa.m) / T(mb1), "parse"));
        const double sizeRatio = static_cast<double>(fileSize(toBin)) / static_cast<double>(asciiBytes);
        std::printf("  %-34s %.1f MB = %.1f%% of the ASCII size\n", "  binary output", mb(fileSize(toBin)),
                    100 * sizeRatio);
        b.target("ribconv ASCII -> binary vs parse", ">= 0.5x", T(pa.m) / T(mb1), 0.5, true, "x");
        b.target("ribconv --binary size / ASCII size", "<= 45% (aim 40%)", 100 * sizeRatio, 45, false, "%");
        const bench::Measurement replace = b.tool({ribconv, "--binary", "-o", toBin, ascii});
        Bench::row("  replacing the output (synced)", replace, asciiBytes, ratio(T(pa.m) / T(replace), "parse"));
        const ParseResult conv = b.parse(toBin);
        b.checkSame("ribconv --binary output == ASCII", conv, pa);
        const bench::Measurement ma = b.tool({ribconv, "--ascii", "-o", toAscii, toBin}, {}, {}, toAscii);
        Bench::row("ribconv --ascii (binary -> ASCII)", ma, asciiBytes, ratio(T(pa.m) / T(ma), "ASCII parse"));
        b.target("ribconv binary -> ASCII vs ASCII parse", ">= 0.5x", T(pa.m) / T(ma), 0.5, true, "x");
        b.checkSame("ribconv --ascii output == ASCII", b.parse(toAscii), pa);
        fs::remove(toBin);
        fs::remove(toAscii);
    }

    std::printf("\nTargets\n");
    for (const auto& t : b.targets)
        std::printf("  %-62s %-22s %12s  %s\n", t.what.c_str(), t.goal.c_str(), t.measured.c_str(),
                    t.holds ? "holds" : "MISSED");
    std::getline(std::ifstream("/proc/loadavg"), load);
    std::printf("\nload average at the end: %s\n", load.substr(0, load.find(' ', load.find(' ', load.find(' ') + 1) + 1)).c_str());
    std::printf("%s\n", b.failures ? "CORRECTNESS FAILURES: see FAILED/DIFFERENT lines above" : "all checks passed");
    return b.failures ? 1 : 0;
}
