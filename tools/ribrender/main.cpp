// SPDX-License-Identifier: Apache-2.0
// ribrender: render a RIB file with the reference renderer (docs/ribrender.md).
// CLI11's inlined std::string code trips GCC 12's -Wnull-dereference (a false positive).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "rib/parser.hpp"
#include "rib/render/render.hpp"
#include "rib/render/scene.hpp"
#include "rib/tools/common.hpp"

namespace {

using namespace rib;
using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Keeps Option "searchpath" for archives and textures, then forwards to the builder.
class SearchPathFilter final : public Filter {
public:
    SearchPathFilter(RequestHandler& next, ArchiveSearch& archives, std::vector<std::string>& textures)
        : Filter(next), m_archives(archives), m_textures(textures) {}
    void request(const Call& c) override {
        if (c.id == RequestId::Option && !c.args.empty() && !c.args[0].strings.empty() &&
            c.args[0].strings[0] == "searchpath") {
            for (const Param& p : c.params) {
                if (p.value.strings.empty()) continue;
                if (p.name == "archive" || p.name == "resource") m_archives.setSearchPath(p.value.strings[0]);
                if (p.name == "texture" || p.name == "resource") {
                    m_textures.clear();
                    std::string v(p.value.strings[0]);
                    std::size_t start = 0;
                    while (start <= v.size()) {
                        const std::size_t end = std::min(v.find(':', start), v.size());
                        if (end > start) m_textures.push_back(v.substr(start, end - start));
                        start = end + 1;
                    }
                }
            }
        }
        Filter::request(c);
    }

private:
    ArchiveSearch& m_archives;
    std::vector<std::string>& m_textures;
};

// Runs `program` with the RunProgram protocol: writes "detail data\n" to its stdin, reads
// RIB from its stdout until EOF or byte 0377.
std::optional<std::string> runProgram(const std::string& program, std::string_view data) {
    int toChild[2], fromChild[2];
    if (pipe(toChild) != 0) return std::nullopt;
    if (pipe(fromChild) != 0) {
        close(toChild[0]), close(toChild[1]);
        return std::nullopt;
    }
    const pid_t pid = fork();
    if (pid < 0) return std::nullopt;
    if (pid == 0) {
        dup2(toChild[0], 0);
        dup2(fromChild[1], 1);
        close(toChild[1]), close(fromChild[0]);
        execl("/bin/sh", "sh", "-c", program.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    close(toChild[0]), close(fromChild[1]);
    const std::string line = "1000000 " + std::string(data) + "\n";
    if (write(toChild[1], line.data(), line.size()) < 0) {}
    close(toChild[1]);
    std::string out;
    char buf[65536];
    for (;;) {
        const ssize_t n = read(fromChild[0], buf, sizeof buf);
        if (n <= 0) break;
        out.append(buf, static_cast<std::size_t>(n));
        if (out.find('\377') != std::string::npos) break;
    }
    close(fromChild[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (auto p = out.find('\377'); p != std::string::npos) out.resize(p);
    return out;
}

std::filesystem::path framePath(const std::filesystem::path& base, int index, bool numbered) {
    if (!numbered) return base;
    std::filesystem::path p = base;
    p.replace_filename(base.stem().string() + "." + std::to_string(index) + base.extension().string());
    return p;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ribrender: render a RIB file with librib's reference renderer.\n"
                 "Exit codes: 0 ok, 1 errors were reported while reading or rendering, 2 usage or I/O error."};
    std::string input;
    std::string output;
    int samples = 0, frame = -1, threads = 0;
    std::vector<float> crop;
    double tolerance = 0;
    bool allowRunProgram = false, quiet = false;
    std::vector<std::string> includes;
    std::uint64_t seed = 1;
    std::uint64_t maxPixels = render::kDefaultMaxPixels;
    std::uint64_t maxPrimitiveTriangles = render::kDefaultMaxPrimitiveTriangles;
    std::uint64_t maxFrameTriangles = render::kDefaultMaxFrameTriangles;
    int maxSamples = render::kDefaultMaxSamples;
    app.add_option("file", input, "RIB file to render ('-' for standard input)")->required();
    app.add_option("-o,--output", output,
                   "write the image here instead of the Display (format by extension: .png, .tif, .exr); with several "
                   "frames, frames after the first get '.N' before the extension");
    app.add_option("--samples", samples, "samples per pixel side (n x n), overriding PixelSamples")->check(CLI::Range(1, 64));
    app.add_option("--frame", frame, "render only this world block (0-based)")->check(CLI::NonNegativeNumber);
    app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
    app.add_option("--crop", crop, "crop window xmin xmax ymin ymax (NDC), overriding CropWindow")->expected(4);
    app.add_option("--tolerance", tolerance, "tessellation tolerance in pixels (default 0.25 * sqrt(ShadingRate))")
        ->check(CLI::PositiveNumber);
    app.add_option("--seed", seed, "sampling seed");
    app.add_option("-I,--archive-path", includes, "extra directory searched for archives and textures");
    app.add_flag("--allow-run-program", allowRunProgram, "execute RunProgram procedurals (never done otherwise)");
    app.add_flag("-q,--quiet", quiet, "no progress bar and no timing line");
    app.add_option("--max-pixels", maxPixels, "budget: pixels of a rendered image (the crop region)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--max-samples", maxSamples, "budget: samples per pixel (x samples times y samples)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--max-primitive-triangles", maxPrimitiveTriangles,
                   "budget: triangles one primitive is tessellated into (a quadric or a point counts as one)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--max-frame-triangles", maxFrameTriangles, "budget: triangles of all the primitives of a frame")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }

    const auto start = Clock::now();
    SourceManager sources;
    TextSinkOptions sinkOptions;
    sinkOptions.color = isatty(2) != 0;
    TextSink sink(std::cerr, sources, sinkOptions);
    DiagnosticEngine diags(sink, sources);

    std::optional<FileId> file;
    if (input == "-") {
        file = sources.openStdin();
    } else {
        OpenError err;
        file = sources.open(input, &err);
        if (!file) {
            // Through the engine, so the name (any bytes) is printed escaped like every finding.
            diags.report(DiagCode::FileNotFound, SourceRange{},
                         err.message.empty() ? "cannot open '" + input + "'" : err.message);
            return tools::toInt(tools::ExitCode::UsageOrIo);
        }
    }
    const std::filesystem::path inputDir =
        input == "-" ? std::filesystem::current_path() : std::filesystem::absolute(input).parent_path();

    ArchiveSearch search;
    for (const auto& i : includes) search.extraPaths.emplace_back(i);
    std::vector<std::string> texturePaths;
    std::set<std::string> missingArchives;

    render::BuildOptions build;
    build.tessellationTolerance = tolerance;
    build.onlyFrame = frame;
    build.allowRunProgram = allowRunProgram;
    build.maxPrimitiveTriangles = maxPrimitiveTriangles;
    build.maxFrameTriangles = maxFrameTriangles;
    build.loadArchive = [&](std::string_view name, const SourceRange& from, RequestHandler& into) {
        const std::filesystem::path including = from.valid() ? sources.path(from.file) : std::filesystem::path{};
        auto path = search.resolve(name, including.empty() ? inputDir / "x" : including);
        if (!path && !missingArchives.insert(std::string(name)).second) return false;   // reported once per name
        if (!path) {
            std::vector<DiagnosticNote> notes;
            for (const auto& cand : search.candidates(name, including.empty() ? inputDir / "x" : including))
                notes.push_back({SourceRange{}, "tried " + cand.string()});
            diags.report(DiagCode::RenderArchiveNotFound, from, "archive \"" + std::string(name) + "\" not found",
                         std::move(notes));
            return false;
        }
        OpenError err;
        auto id = sources.open(*path, &err);
        if (!id) {
            diags.report(DiagCode::RenderArchiveNotFound, from, err.message);
            return false;
        }
        SearchPathFilter filter(into, search, texturePaths);
        parse(sources, *id, filter, diags);
        return true;
    };
    build.resolveTexture = [&](std::string_view name) -> std::optional<std::filesystem::path> {
        const std::filesystem::path n{std::string(name)};
        if (n.is_absolute()) return std::filesystem::exists(n) ? std::optional(n) : std::nullopt;
        std::vector<std::filesystem::path> dirs{inputDir};
        for (const auto& t : texturePaths) dirs.emplace_back(t == "." ? inputDir : std::filesystem::path(t));
        for (const auto& i : includes) dirs.emplace_back(i);
        for (const auto& d : dirs) {
            std::error_code ec;
            const auto p = (d.is_relative() ? inputDir / d : d) / n;
            if (std::filesystem::is_regular_file(p, ec)) return p;
        }
        return std::nullopt;
    };
    build.runProgram = [&](std::string_view program, std::string_view data, const SourceRange& from,
                           RequestHandler& into) {
        auto out = runProgram(std::string(program), data);
        if (!out) {
            diags.report(DiagCode::RenderArchiveNotFound, from, "cannot run \"" + std::string(program) + "\"");
            return false;
        }
        const FileId id = sources.addMemory("<RunProgram " + std::string(program) + ">", std::move(*out));
        parse(sources, id, into, diags);
        return true;
    };

    render::SceneBuilder builder(diags, build);
    render::RenderOptions ropts;
    ropts.samples = samples;
    ropts.threads = threads;
    ropts.seed = seed;
    ropts.maxPixels = maxPixels;
    ropts.maxSamples = maxSamples;
    if (crop.size() == 4) ropts.crop = std::array<float, 4>{crop[0], crop[1], crop[2], crop[3]};
    const bool progress = !quiet && isatty(2) != 0;
    if (progress)
        ropts.progress = [](int done, int total) {
            const int width = 40, filled = total > 0 ? done * width / total : width;
            std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                         std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), total > 0 ? done * 100 / total : 100);
            if (done == total) std::fputc('\n', stderr);
        };

    int frames = 0, refused = 0;
    std::size_t primitives = 0;
    bool ioError = false;
    double renderTime = 0;
    std::string lastSize;
    int lastSpp = 0;
    builder.setSceneCallback([&](render::Scene&& scene) {
        if (!render::checkFrameBudgets(scene, ropts, diags)) {
            ++refused;   // reported; no image
            return;
        }
        const auto t0 = Clock::now();
        render::Image img = render::render(scene, ropts);
        renderTime += seconds(Clock::now() - t0);
        const auto& cam = scene.camera;
        lastSize = std::to_string(img.width) + "x" + std::to_string(img.height);
        lastSpp = samples > 0 ? samples * samples
                              : static_cast<int>(std::ceil(cam.xsamples)) * static_cast<int>(std::ceil(cam.ysamples));
        std::vector<std::pair<std::filesystem::path, render::WriteOptions>> targets;
        render::WriteOptions wo;
        wo.rgbaQuantize = cam.rgbaQuantize;
        wo.zQuantize = cam.zQuantize;
        wo.ditherSeed = seed;
        if (!output.empty()) {
            wo.format = render::formatForPath(output, render::ImageFormat::Png);
            // -o replaces the Display: keep its colour channels, or write rgba for depth-only
            // displays (shadow and occlusion passes) so the override always yields a picture.
            wo.mode = cam.displays.empty() ? "rgba" : cam.displays.front().mode;
            if (wo.mode.find("rgb") == std::string::npos) wo.mode = "rgba";
            if (wo.format == render::ImageFormat::Png && wo.mode.find('z') != std::string::npos)
                wo.mode.erase(wo.mode.find('z'), 1);
            targets.emplace_back(framePath(output, frames, frames > 0), wo);
        } else {
            std::vector<render::DisplaySpec> displays = cam.displays;
            if (displays.empty()) displays.push_back({});
            for (const auto& d : displays) {
                render::WriteOptions w = wo;
                w.mode = d.mode.empty() ? "rgba" : d.mode;
                if (d.type == "png") w.format = render::ImageFormat::Png;
                else if (d.type == "openexr" || d.type == "exr") w.format = render::ImageFormat::Exr;
                else if (d.type == "file" || d.type == "tiff") w.format = render::ImageFormat::Tiff;
                else {
                    w.format = render::formatForPath(d.name, render::ImageFormat::Tiff);
                    diags.report(DiagCode::RenderUnsupportedFeature, d.range,
                                 "display type \"" + d.type + "\" is not available; writing the file '" + d.name + "'");
                }
                if (w.format == render::ImageFormat::Png && w.mode.find('z') != std::string::npos && w.mode != "z")
                    w.mode.erase(w.mode.find('z'), 1);
                std::filesystem::path p = d.name.empty() ? std::filesystem::path("ri.tif") : std::filesystem::path(d.name);
                if (p.is_relative()) p = std::filesystem::current_path() / p;
                targets.emplace_back(p, w);
            }
        }
        for (const auto& [path, w] : targets)
            if (!render::writeImage(img, path, w, diags)) ioError = true;
        ++frames;
        primitives += scene.stats.triangles + scene.stats.quadrics + scene.stats.spheres;
    });

    SearchPathFilter filter(builder, search, texturePaths);
    const auto parseStart = Clock::now();
    parse(sources, *file, filter, diags);
    builder.finish();
    const double total = seconds(Clock::now() - start);
    if (frames == 0 && refused == 0)
        diags.report(DiagCode::RenderNothingRendered, SourceRange{},
                     (input == "-" ? std::string("<stdin>") : input) +
                         " has no world block and no geometry: nothing was rendered");
    (void)parseStart;
    if (!quiet)
        std::fprintf(stderr,
                     "ribrender: %d frame(s), %s, %d spp, %zu primitives, %.3f s total (%.3f s rendering, %.3f s "
                     "reading and building)\n",
                     frames, lastSize.empty() ? "no image" : lastSize.c_str(), lastSpp, primitives, total, renderTime,
                     total - renderTime);
    if (ioError) return tools::toInt(tools::ExitCode::UsageOrIo);
    return diags.errorCount() > 0 ? tools::toInt(tools::ExitCode::Findings) : tools::toInt(tools::ExitCode::Ok);
}
