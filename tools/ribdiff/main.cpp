// SPDX-License-Identifier: Apache-2.0
// ribdiff: what changed between two RIB files, by meaning (docs/ribdiff.md).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <unistd.h>

#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rib/diagnostics.hpp"
#include "rib/diff/diff.hpp"
#include "rib/diff/image.hpp"
#include "rib/parser.hpp"
#include "rib/render/render.hpp"
#include "rib/render/scene.hpp"
#include "rib/spelling.hpp"
#include "rib/tools/archive_options.hpp"
#include "rib/tools/common.hpp"

using namespace rib;
using Json = nlohmann::ordered_json;

namespace {

/// Prints one input's reading diagnostics (from its reader thread), at most kShown of them,
/// under one lock so the two inputs' reports do not interleave.
class LockedSink final : public DiagnosticSink {
public:
    static constexpr std::size_t kShown = 20;
    LockedSink(std::mutex& mutex, const SourceManager& sources) : m_mutex(mutex), m_text(std::cerr, sources) {}
    void report(const Diagnostic& d) override {
        std::lock_guard lock(m_mutex);
        if (++m_count <= kShown) m_text.report(d);
    }
    std::size_t hidden() const { return m_count > kShown ? m_count - kShown : 0; }

private:
    std::mutex& m_mutex;
    TextSink m_text;
    std::size_t m_count = 0;
};

/// One input: its sources, its engine and the parse options of the run.
struct Side {
    Side(std::mutex& mutex) : sink(mutex, sources), diags(sink, sources) {}
    SourceManager sources;
    LockedSink sink;
    DiagnosticEngine diags;
    std::optional<FileId> file;
    std::string name;
};

/// Keeps the first `max` changes (0: all) for printing; counts the rest.
class CappedSink final : public diff::ChangeSink {
public:
    explicit CappedSink(std::size_t max) : m_max(max) {}
    void change(const diff::Change& c) override {
        if (m_max == 0 || kept.size() < m_max) kept.push_back(c);
        else ++omitted;
    }
    std::vector<diff::Change> kept;
    std::uint64_t omitted = 0;

private:
    std::size_t m_max;
};

Json positionJson(const diff::Position& p) {
    if (!p.valid) return nullptr;
    Json j{{"file", p.file}};
    if (p.line) j["line"] = p.line, j["column"] = p.column;
    j["offset"] = p.offset;
    return j;
}

Json changeJson(const diff::Change& c) {
    Json j{{"kind", std::string(diff::toString(c.kind))}, {"a", positionJson(c.a)}, {"b", positionJson(c.b)},
           {"path", c.path}, {"request", c.request}};
    if (!c.what.empty()) j["what"] = c.what;
    if (!c.oldValue.empty()) j["old"] = c.oldValue;
    if (!c.newValue.empty()) j["new"] = c.newValue;
    if (c.differing) j["elements"] = c.elements, j["differing"] = c.differing, j["firstIndex"] = c.firstIndex;
    if (c.ulps) j["ulps"] = *c.ulps;
    if (c.requests) j["requests"] = c.requests;
    return j;
}

struct RenderResult {
    bool ok = false;
    render::Image image;
};

/// Renders the first frame of one input at `width` x `height` (the Format overridden).
RenderResult renderFirstFrame(const std::string& path, int width, int height, const ParseOptions& options) {
    RenderResult r;
    SourceManager sources;
    TextSink sink(std::cerr, sources);
    DiagnosticEngine diags(sink, sources);
    OpenError err;
    auto file = sources.open(path, &err);
    if (!file) return r;
    render::BuildOptions build;
    build.onlyFrame = 0;
    render::SceneBuilder builder(diags, build);
    builder.setSceneCallback([&](render::Scene&& scene) {
        if (r.ok) return;
        scene.camera.xres = width;
        scene.camera.yres = height;
        render::RenderOptions ro;
        ro.threads = 1;
        if (!render::checkFrameBudgets(scene, ro, diags)) return;
        r.image = render::render(scene, ro);
        r.ok = true;
    });
    rib::parse(sources, *file, builder, diags, options);
    builder.finish();
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ribdiff: what changed between two RIB files, by meaning (encoding, spelling, comments, "
                 "parameter order and inline versus Declare declarations do not count).\n"
                 "Exit codes: 0 the inputs are the same, 1 they differ, 2 usage error, unreadable input or "
                 "reading errors (the comparison cannot be trusted)."};
    std::string pathA, pathB, format = "text", diffImage, renderSize = "128";
    std::vector<std::string> ignores, includes;
    diff::Options options;
    bool stat = false, followArchives = false, doRender = false;
    std::size_t maxChanges = 100;
    tools::ArchiveCliOptions archiveOptions;
    app.add_option("A", pathA, "the old file ('-' for standard input)")->required();
    app.add_option("B", pathB, "the new file")->required();
    app.add_option("--format", format, "output: text (default) or json")->check(CLI::IsMember({"text", "json"}));
    app.add_flag("--stat", stat, "a summary per block instead of each change");
    app.add_option("--ulps", options.tolerance.ulps, "floats at most N ULPs apart are equal")->type_name("N");
    app.add_option("--abs", options.tolerance.abs, "floats at most EPS apart are equal")->type_name("EPS")->check(CLI::NonNegativeNumber);
    app.add_option("--rel", options.tolerance.rel, "floats within EPS times the larger magnitude are equal")
        ->type_name("EPS")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--ignore", ignores, "leave these requests out: Display, 'Option \"statistics\"', Option:statistics")
        ->type_name("REQUEST");
    app.add_flag("--ignore-comments", options.ignoreComments, "leave ## structure comments out");
    app.add_option("--max-changes", maxChanges, "print at most N changes (0: all; default 100)")->type_name("N");
    app.add_option("--max-edits", options.maxEdits,
                   "align at most N differing requests per window before reporting it as replaced (default 2000)")
        ->type_name("N");
    app.add_flag("--follow-archives", followArchives, "compare ReadArchive'd files in place");
    app.add_option("-I,--archive-path", includes, "extra directory searched for archives (repeatable)");
    archiveOptions.add(app);
    app.add_flag("--render", doRender, "render the first frame of both and report the pixel difference");
    app.add_option("--render-size", renderSize, "image size for --render: N or WxH (default 128)");
    app.add_option("--diff-image", diffImage, "with --render, write |A - B| per pixel here (.png, .tif, .exr)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    for (const std::string& text : ignores) {
        std::string why;
        auto rule = diff::parseIgnoreRule(text, &why);
        if (!rule) {
            std::cerr << "ribdiff: --ignore: " << why << "\n";
            return tools::toInt(tools::ExitCode::UsageOrIo);
        }
        options.ignore.push_back(*rule);
    }
    int width = 0, height = 0;
    {
        const auto x = renderSize.find('x');
        try {
            width = std::stoi(renderSize.substr(0, x));
            height = x == std::string::npos ? width : std::stoi(renderSize.substr(x + 1));
        } catch (const std::exception&) {
            width = 0;
        }
        if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
            std::cerr << "ribdiff: --render-size: expected N or WxH, from 1 to 8192\n";
            return tools::toInt(tools::ExitCode::UsageOrIo);
        }
    }
    if (pathA == "-" && pathB == "-") {
        std::cerr << "ribdiff: only one input can be standard input\n";
        return tools::toInt(tools::ExitCode::UsageOrIo);
    }

    std::mutex printing;
    Side sides[2] = {Side(printing), Side(printing)};
    diff::Input inputs[2];
    const std::string* paths[2] = {&pathA, &pathB};
    for (int k = 0; k < 2; ++k) {
        Side& s = sides[k];
        const std::string& path = *paths[k];
        if (path == "-") {
            s.file = s.sources.openStdin();
        } else {
            OpenError err;
            s.file = s.sources.open(path, &err);
            if (!s.file) {
                s.diags.report(DiagCode::FileNotFound, SourceRange{}, err.message);
                return tools::toInt(tools::ExitCode::UsageOrIo);
            }
        }
        s.name = displayText(s.sources.name(*s.file));
        diff::Input& in = inputs[k];
        in.sources = &s.sources;
        in.file = *s.file;
        in.diags = &s.diags;
        in.parse.followArchives = followArchives;
        in.parse.archiveBudget = archiveOptions.budget;
        in.parse.maxErrors = 100;   // a file that is not RIB stops early
        for (const auto& i : includes) in.parse.search.extraPaths.emplace_back(i);
        if (path != "-") in.parse.search.inputFile = std::filesystem::absolute(path);
        if (std::string error; !archiveOptions.apply(in.parse.search, error)) {
            std::cerr << "ribdiff: " << error << "\n";
            return tools::toInt(tools::ExitCode::UsageOrIo);
        }
    }

    // Diff diagnostics carry no position (both inputs are being read on other threads).
    SourceManager noSources;
    LockedSink diffSink(printing, noSources);
    DiagnosticEngine diffDiags(diffSink, noSources);
    CappedSink capped(maxChanges);
    diff::StatCollector statCollector;
    diff::TeeSink tee(capped, statCollector);
    const diff::Summary summary = diff::compare(inputs[0], inputs[1], options, tee, diffDiags);
    if (!summary.inputsRead)
        diffDiags.report(DiagCode::DiffInputUnread, SourceRange{}, "an input could not be read to its end");
    for (const Side& s : sides)
        if (s.sink.hidden()) std::cerr << "ribdiff: " << s.sink.hidden() << " more diagnostics for " << s.name << "\n";

    Json renderJson;
    bool renderFailed = false;
    if (doRender) {
        RenderResult ra = renderFirstFrame(pathA, width, height, inputs[0].parse);
        RenderResult rb = renderFirstFrame(pathB, width, height, inputs[1].parse);
        if (!ra.ok || !rb.ok || ra.image.rgba.size() != rb.image.rgba.size()) {
            std::cerr << "ribdiff: --render: " << (!ra.ok ? sides[0].name : sides[1].name)
                      << " rendered no image of the requested size\n";
            renderFailed = true;
        } else {
            const diff::ImageDifference d = diff::compareImages(ra.image.rgba, rb.image.rgba, 4);
            const std::size_t pixels = ra.image.rgba.size() / 4;
            renderJson = {{"width", ra.image.width},         {"height", ra.image.height},
                          {"maxDifference", d.maxDifference}, {"rmsDifference", d.rmsDifference},
                          {"differingPixels", d.differingPixels}, {"pixels", pixels}};
            if (!diffImage.empty()) {
                render::Image out = ra.image;
                out.rgba = d.image;
                out.depth.assign(out.depth.size(), 0.f);
                render::WriteOptions wo;
                wo.format = render::formatForPath(diffImage, render::ImageFormat::Png);
                SourceManager imageSources;
                TextSink imageSink(std::cerr, imageSources);
                DiagnosticEngine imageDiags(imageSink, imageSources);
                if (!render::writeImage(out, diffImage, wo, imageDiags)) renderFailed = true;
                else renderJson["diffImage"] = displayText(diffImage);
            }
        }
    }

    if (format == "json") {
        Json j{{"a", sides[0].name}, {"b", sides[1].name}, {"same", summary.same()}, {"changes", Json::array()}};
        if (!stat)
            for (const auto& c : capped.kept) j["changes"].push_back(changeJson(c));
        j["omitted"] = stat ? summary.changes : capped.omitted;
        Json kinds = Json::object();
        for (std::size_t k = 0; k < diff::kChangeKinds; ++k)
            if (summary.byKind[k]) kinds[std::string(diff::toString(static_cast<diff::ChangeKind>(k)))] = summary.byKind[k];
        j["summary"] = {{"changes", summary.changes}, {"byKind", kinds}, {"requestsA", summary.requestsA},
                        {"requestsB", summary.requestsB}, {"alignedWindows", summary.alignedWindows},
                        {"limitedWindows", summary.limitedWindows}};
        if (stat) {
            Json blocks = Json::array();
            for (const auto& [name, k] : statCollector.blocks())
                blocks.push_back({{"block", name}, {"changed", k.changed}, {"added", k.added}, {"removed", k.removed},
                                  {"moved", k.moved}});
            j["stat"] = blocks;
        }
        if (!renderJson.is_null()) j["render"] = renderJson;
        std::cout << j.dump(2) << "\n";
    } else {
        std::string out;
        if (stat) {
            if (!summary.same()) out = statCollector.format();
        } else {
            for (const auto& c : capped.kept) out += diff::formatChange(c) + "\n";
            if (capped.omitted)
                out += "... and " + std::to_string(capped.omitted) + " more change" + (capped.omitted == 1 ? "" : "s") +
                       " (--max-changes)\n";
        }
        if (!renderJson.is_null()) {
            out += "render " + std::to_string(renderJson["width"].get<int>()) + "x" +
                   std::to_string(renderJson["height"].get<int>()) + ": max difference " +
                   doubleText(renderJson["maxDifference"].get<double>()) + ", RMS " +
                   doubleText(renderJson["rmsDifference"].get<double>()) + ", " +
                   std::to_string(renderJson["differingPixels"].get<std::size_t>()) + " of " +
                   std::to_string(renderJson["pixels"].get<std::size_t>()) + " pixels differ\n";
        }
        std::cout << out;
    }
    std::cout.flush();
    const bool readErrors = sides[0].diags.errorCount() > 0 || sides[1].diags.errorCount() > 0 || !summary.inputsRead;
    if (readErrors || renderFailed || !std::cout) return tools::toInt(tools::ExitCode::UsageOrIo);
    return summary.same() ? 0 : 1;
}
