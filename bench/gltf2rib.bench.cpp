// SPDX-License-Identifier: Apache-2.0
// gltf2rib_bench [FILE] [--seconds S] [--runs N] [--binary] [--null]: the gltf2rib targets
// (docs/performance.md) on FILE, by default the largest model of the shared corpus (the
// .gltf/.glb plus the buffers it references).
//
//  1. Throughput, in-process: FILE is converted again and again through the encoder into a
//     sink that counts and drops the bytes (--null: into a handler that ignores the calls,
//     to separate the importer's cost from the encoder's; the rate is then of the RIB the
//     encoder would write). The rate is MB of RIB per CPU second of the conversion (this
//     single-threaded process's CPU time, so other load on the machine does not count),
//     best and median over the iterations. Every iteration must write as many bytes.
//  2. Memory: in a fresh child process (this program again), a one-triangle glTF is converted
//     first (it touches the code and the fixed buffers every conversion has), the peak RSS
//     is reset (/proc/self/clear_refs 5), then FILE is converted as gltf2rib does it (ASCII
//     encoder into a temporary file renamed over the target); the peak RSS growth over the
//     input size is the ratio (best, i.e. lowest, of --runs children: RSS moves by a few
//     pages from run to run).
//  3. The gltf2rib executable converts FILE `--runs` times: its own rate (RIB bytes per CPU
//     second of the process, start-up included) and peak RSS, for reference; process
//     start-up dominates both for the small corpus files.
// Exit status 0 when the conversion works (targets missed are reported, not failures), 1 on
// a failed or nondeterministic conversion, 2 on usage errors.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"
#include "rib/diagnostics.hpp"
#include "rib/import/gltf.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/writer.hpp"

namespace fs = std::filesystem;

namespace {

class CountingSink final : public rib::ByteSink {
public:
    bool write(std::string_view bytes) override {
        bytesWritten += bytes.size();
        return true;
    }
    bool close() override { return true; }
    std::size_t bytesWritten = 0;
};

double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

/// The input's size: the file plus the external buffers its JSON references (images are
/// not read: RIB refers to them by path).
std::uintmax_t inputSize(const fs::path& file) {
    std::uintmax_t s = fs::file_size(file);
    if (file.extension() != ".gltf") return s;
    std::ifstream in(file);
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("buffers")) return s;
    for (const auto& b : j["buffers"]) {
        if (!b.contains("uri") || !b["uri"].is_string()) continue;
        std::string uri = b["uri"];
        if (uri.rfind("data:", 0) == 0) continue;
        fs::path p = file.parent_path() / uri;
        std::error_code ec;
        if (fs::exists(p, ec)) s += fs::file_size(p);
    }
    return s;
}

fs::path largestCorpusGltf() {
    fs::path best;
    std::uintmax_t size = 0;
    fs::path root = fs::path(LIBRIB_SHARED_CORPUS) / "gltf";
    if (!fs::exists(root)) return best;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (!e.is_regular_file() || (e.path().extension() != ".gltf" && e.path().extension() != ".glb")) continue;
        if (e.path().string().find("Invalid") != std::string::npos || e.path().string().find("Draco") != std::string::npos) continue;
        std::uintmax_t s = inputSize(e.path());
        if (s > size || (s == size && e.path() < best)) size = s, best = e.path();
    }
    return best;
}

// One triangle, buffer embedded: what every run of the tool costs whatever the input.
const char* kMinimalGltf = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";

struct Rate {
    double best = 0, median = 0;
};

Rate rates(std::vector<double> perIteration) {
    std::sort(perIteration.begin(), perIteration.end());
    Rate r;
    if (perIteration.empty()) return r;
    r.best = perIteration.back();
    r.median = perIteration[perIteration.size() / 2];
    return r;
}

long statusKiB(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    std::size_t n = std::strlen(field);
    while (std::getline(in, line))
        if (line.compare(0, n, field) == 0) return std::atol(line.c_str() + n);
    return -1;
}

bool convertToFile(const fs::path& in, const fs::path& out, bool binary) {
    rib::SourceManager sources;
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sources);
    rib::AtomicFileSink file(out);
    std::unique_ptr<rib::Encoder> enc;
    if (binary) enc = std::make_unique<rib::BinaryEncoder>(file);
    else enc = std::make_unique<rib::AsciiEncoder>(file);
    rib::Writer writer(*enc);
    bool ok = rib::import::importGltf(in, writer, sources, diags, rib::import::GltfOptions{});
    return enc->finish() && ok && diags.errorCount() == 0;
}

/// The memory child (a fresh process, so no earlier allocation can be reused): convert
/// `warm`, reset the peak RSS, convert `file`; prints the peak growth in KiB.
int memoryChild(const fs::path& warm, const fs::path& file, const fs::path& out, bool binary) {
    long growth = -1;
    if (convertToFile(warm, out, binary)) {
        std::ofstream("/proc/self/clear_refs") << "5";
        long before = statusKiB("VmRSS:");
        if (convertToFile(file, out, binary)) growth = statusKiB("VmHWM:") - before;
    }
    std::printf("%ld\n", growth);
    return growth < 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 6 && !std::strcmp(argv[1], "--memory-child")) return memoryChild(argv[2], argv[3], argv[4], !std::strcmp(argv[5], "binary"));
    fs::path file;
    double seconds = 3;
    int runs = 5;
    bool binary = false, null = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--null")) null = true;
        else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--binary")) binary = true;
        else if (argv[i][0] == '-') {
            std::cerr << "usage: gltf2rib_bench [FILE] [--seconds S] [--runs N] [--binary] [--null]\n";
            return 2;
        } else file = argv[i];
    }
    if (file.empty()) file = largestCorpusGltf();
    if (file.empty() || !fs::exists(file)) {
        std::cerr << "gltf2rib_bench: no input (give a glTF file)\n";
        return 2;
    }
    const std::uintmax_t inputBytes = inputSize(file);

    // ---- 2. memory, in fresh child processes
    char dirTemplate[] = "/tmp/gltf2rib_bench.XXXXXX";
    if (!mkdtemp(dirTemplate)) {
        std::perror("gltf2rib_bench: mkdtemp");
        return 1;
    }
    std::string dir = dirTemplate;
    std::string minimal = dir + "/minimal.gltf";
    std::ofstream(minimal) << kMinimalGltf;
    long bestGrowth = -1;
    for (int i = 0; i < runs; ++i) {
        bench::Command child;
        child.argv = {fs::read_symlink("/proc/self/exe").string(), "--memory-child", minimal, file.string(), dir + "/out.rib",
                      binary ? "binary" : "ascii"};
        child.captureStdout = true;
        auto m = bench::runOnce(child, dir);
        long growth = m.exitCode == 0 ? std::atol(m.out.c_str()) : -1;
        if (growth < 0) {
            std::cerr << "gltf2rib_bench: the memory child failed\n";
            return 1;
        }
        bestGrowth = bestGrowth < 0 ? growth : std::min(bestGrowth, growth);
    }
    double ratio = static_cast<double>(bestGrowth) * 1024.0 / static_cast<double>(std::max<std::uintmax_t>(inputBytes, 1));
    char memoryLine[256];
    std::snprintf(memoryLine, sizeof memoryLine, "  memory: peak RSS grows by %ld KiB converting it after a one-triangle file: %.2fx the input, "
                "target <= 3: %s\n",
                bestGrowth, ratio, ratio <= 3 ? "met" : "MISSED");

    // ---- 1. in-process throughput
    // A fresh encoder per conversion, as each gltf2rib process has (its buffer is allocated
    // and freed inside the timed part).
    CountingSink out;
    rib::RequestHandler ignore;
    std::vector<double> perIteration;
    std::size_t bytesPer = 0;
    double firstRate = 0;
    auto start = std::chrono::steady_clock::now();
    for (std::size_t it = 0;; ++it) {
        rib::SourceManager sources;
        rib::CollectingSink sink;
        rib::DiagnosticEngine diags(sink, sources);
        std::size_t before = out.bytesWritten;
        bool measureNull = null && it > 0;   // the first run writes, to know the size
        double c0 = cpuSeconds();
        bool ok;
        {
            std::unique_ptr<rib::Encoder> enc;
            if (binary) enc = std::make_unique<rib::BinaryEncoder>(out);
            else enc = std::make_unique<rib::AsciiEncoder>(out);
            rib::Writer writer(*enc);
            ok = rib::import::importGltf(file, measureNull ? ignore : static_cast<rib::RequestHandler&>(writer), sources,
                                         diags, rib::import::GltfOptions{});
            ok = enc->finish() && ok;
        }
        double cpu = cpuSeconds() - c0;
        std::size_t bytes = measureNull ? bytesPer : out.bytesWritten - before;
        if (!ok || diags.errorCount() || bytes == 0 || (it && bytes != bytesPer)) {
            std::cerr << "gltf2rib_bench: conversion failed or is not deterministic\n";
            return 1;
        }
        bytesPer = bytes;
        if (it > 0) perIteration.push_back(static_cast<double>(bytes) / 1e6 / std::max(cpu, 1e-9));
        else firstRate = static_cast<double>(bytes) / 1e6 / std::max(cpu, 1e-9);   // cold: first touch of everything
        if (it >= 2 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= seconds) break;
    }
    Rate r = rates(perIteration);
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1) load[0] = -1;
    std::printf("gltf2rib_bench %s: input %ju bytes (file + buffers), RIB %zu bytes (%s), %zu timed conversions, load %.2f\n",
                file.filename().c_str(), inputBytes, bytesPer, null ? "null handler" : binary ? "binary" : "ascii",
                perIteration.size(), load[0]);
    std::printf("  in-process: %.1f MB/s of RIB per CPU second (median; best %.1f; the first, cold, conversion %.1f), "
                "target >= 100: %s (%.2fx)\n",
                r.median, r.best, firstRate, r.median >= 100 ? "met" : "MISSED", r.median / 100);
    std::fputs(memoryLine, stdout);

    // ---- 3. the tool
#ifdef LIBRIB_GLTF2RIB
    long peakFile = 0;
    double bestCpu = 1e300;
    for (int i = 0; i < runs; ++i) {
        bench::Command big;
        big.argv = {LIBRIB_GLTF2RIB, file.string(), "-o", dir + "/tool.rib", "--no-color"};
        if (binary) big.argv.push_back("--binary");
        auto mb = bench::runOnce(big, dir);
        if (mb.exitCode != 0) {
            std::cerr << "gltf2rib_bench: gltf2rib failed:\n" << mb.err;
            return 1;
        }
        peakFile = std::max(peakFile, mb.maxRssKiB);
        bestCpu = std::min(bestCpu, mb.cpu);
    }
    std::uintmax_t written = fs::file_size(dir + "/tool.rib");
    std::printf("  gltf2rib -o: %.1f MB/s of RIB per CPU second of the whole process, start-up included (best of %d); "
                "peak RSS %ld KiB\n",
                static_cast<double>(written) / 1e6 / std::max(bestCpu, 1e-9), runs, peakFile);
#endif
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 0;
}
