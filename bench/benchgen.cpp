// SPDX-License-Identifier: Apache-2.0
// rib_benchgen: writes the deterministic benchmark scene (scene_generator.hpp) of a chosen
// size, through the typed API.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "bench_output.hpp"
#include "rib/api/emitter.hpp"
#include "rib/handler.hpp"
#include "scene_generator.hpp"

namespace {

/// The typed API over the benchmark output, so the generator's calls are written as is.
class EmitterOutput final : public rib::RequestHandler {
public:
    explicit EmitterOutput(bench::RibOutput& out) : m_out(out) {}
    void request(const rib::Call& c) override { m_out.request(c); }
    void comment(const rib::Comment& c) override {
        if (c.structure) m_out.structureComment(c.text);
        else m_out.comment(c.text);
    }

private:
    bench::RibOutput& m_out;
};

const char* const kUsage = R"(usage: rib_benchgen [--mb N] [--seed N] [--binary] [-o FILE]
Writes a deterministic, production-like RIB scene: many AttributeBegin blocks with
ConcatTransform, Color, Surface and PointsPolygons meshes carrying "P", "N" and "st".
  --mb N       stop after about N MB (10^6 bytes) of ASCII RIB (default 200)
  --seed N     the same seed gives the same bytes (default 1)
  --binary     binary RIB instead of ASCII: the same calls (the twin of the same --mb/--seed)
  -o FILE      output file, '-' for standard output (default)
Statistics go to stderr. Exit status: 0 on success, 2 on a usage or I/O error.
)";

int usageError(const std::string& message) {
    std::fprintf(stderr, "rib_benchgen: %s\n%s", message.c_str(), kUsage);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    double megabytes = 200;
    std::uint64_t seed = 1;
    std::string output = "-";
    bool binary = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        const bool hasValue = i + 1 < argc;
        char* end = nullptr;
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--binary") {
            binary = true;
        } else if (a == "--mb" && hasValue) {
            megabytes = std::strtod(argv[++i], &end);
            if (*end != '\0' || !(megabytes > 0)) return usageError("--mb needs a positive number");
        } else if (a == "--seed" && hasValue) {
            seed = std::strtoull(argv[++i], &end, 10);
            if (*end != '\0') return usageError("--seed needs an integer");
        } else if ((a == "-o" || a == "--output") && hasValue) {
            output = argv[++i];
        } else {
            return usageError("unknown option or missing value: " + std::string(a));
        }
    }

    std::string error;
    auto out = bench::RibOutput::open(output, binary, &error);
    if (!out) {
        std::fprintf(stderr, "rib_benchgen: %s\n", error.c_str());
        return 2;
    }
    // The size target counts ASCII bytes even for --binary, so `--mb 200 --binary` is the
    // binary twin of `--mb 200`: same seed, same objects.
    EmitterOutput handler(*out);
    rib::api::Emitter ri(handler);
    bench::SceneGenerator gen(seed, ri);
    const auto target = static_cast<std::uint64_t>(megabytes * 1e6);
    gen.header();
    while (out->bytesWritten() < target) gen.object();
    gen.footer();
    if (!out->close(&error)) {
        std::fprintf(stderr, "rib_benchgen: %s\n", error.c_str());
        return 2;
    }
    std::fprintf(stderr, "rib_benchgen: %llu bytes, %llu requests, %llu objects, largest request %llu bytes\n",
                 static_cast<unsigned long long>(out->bytesOut()),
                 static_cast<unsigned long long>(out->requests()),
                 static_cast<unsigned long long>(gen.objects()),
                 static_cast<unsigned long long>(out->largestRequest()));
    return 0;
}
