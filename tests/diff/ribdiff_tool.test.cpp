// SPDX-License-Identifier: Apache-2.0
// The ribdiff tool: exit codes, text, JSON (parsed) and --stat output, the output cap,
// escaping, archives, and --render with a difference image.
#include <catch2/catch.hpp>

#ifdef RIBDIFF_EXE

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "corpus.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;

namespace {

using Run = rib::test::ToolRun;
using rib::test::runShell;
using rib::test::TempDir;
const auto& quote = rib::test::shellQuote;

fs::path diffDir() {
    const fs::path d = rib::test::projectCorpus() / "diff";
    REQUIRE(fs::is_regular_file(d / "scene.rib"));
    return d;
}

/// Runs ribdiff in corpus/diff with `args` (shell-quoted); stderr kept only if `withStderr`.
Run ribdiff(const std::string& args, bool withStderr = false) {
    const std::string cmd = "cd " + quote(diffDir().string()) + " && " + quote(RIBDIFF_EXE) + " " + args +
                            (withStderr ? " 2>&1" : " 2>/dev/null");
    return runShell(cmd);
}

}  // namespace

TEST_CASE("ribdiff exits 0 with no output for the same scene, 1 for a change, 2 for errors", "[ribdiff]") {
    const Run same = ribdiff("scene.rib scene_respelled.rib", true);
    CHECK(same.status == 0);
    CHECK(same.out.empty());
    const Run changed = ribdiff("scene.rib one_ulp.rib");
    CHECK(changed.status == 1);
    CHECK(changed.out ==
          "scene.rib:24:9 one_ulp.rib:24:9: Frame 1 / World / Attribute \"lamp\" / Translate: argument 2: 0.6 -> "
          "0.6000001 (1 ULP)\n");
    CHECK(ribdiff("scene.rib no-such-file.rib").status == 2);
    CHECK(ribdiff("scene.rib").status == 2);                                  // usage
    CHECK(ribdiff("--ignore Displya scene.rib scene.rib").status == 2);      // unknown request
    CHECK(ribdiff("--render-size 0 scene.rib scene.rib").status == 2);
    // A reading error makes the comparison untrustworthy: 2, with the diagnostic on stderr.
    TempDir t("ribdiff-tool-errors");
    const fs::path bad = t.write("bad.rib", "WorldBegin\nSpherre 1 -1 1 360\nWorldEnd\n");
    const Run err = ribdiff("scene.rib " + quote(bad.string()), true);
    CHECK(err.status == 2);
    CHECK(err.out.find("bad.rib:2:1: error: unknown request 'Spherre'") != std::string::npos);
}

TEST_CASE("ribdiff --help documents the exit codes and the options", "[ribdiff]") {
    const Run help = ribdiff("--help");
    CHECK(help.status == 0);
    CHECK(help.out.find("Exit codes: 0 the inputs are the same, 1 they differ, 2 usage error") != std::string::npos);
    for (const char* option : {"--format", "--stat", "--ulps", "--abs", "--rel", "--ignore", "--ignore-comments",
                               "--max-changes", "--follow-archives", "--archive-root", "--render", "--render-size",
                               "--diff-image"})
        CHECK(help.out.find(option) != std::string::npos);
}

TEST_CASE("ribdiff --format json is one document with every change's positions and values", "[ribdiff]") {
    const Run r = ribdiff("--format json scene.rib declaration_type.rib");
    CHECK(r.status == 1);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["same"] == false);
    CHECK(j["a"] == "scene.rib");
    REQUIRE(j["changes"].size() == 1);
    const auto& c = j["changes"][0];
    CHECK(c["kind"] == "declaration-changed");
    CHECK(c["a"]["line"] == 18);
    CHECK(c["a"]["column"] == 9);
    CHECK(c["b"]["file"] == "declaration_type.rib");
    CHECK(c["path"] == "Frame 1 / World / Attribute \"chair\"");
    CHECK(c["request"] == "PointsPolygons");
    CHECK(c["old"] == "varying float");
    CHECK(c["new"] == "vertex float");
    CHECK(j["summary"]["changes"] == 1);
    CHECK(j["summary"]["byKind"]["declaration-changed"] == 1);
    const auto same = nlohmann::json::parse(ribdiff("--format json scene.rib scene_respelled.rib").out);
    CHECK(same["same"] == true);
    CHECK(same["changes"].empty());
    CHECK(same["summary"]["alignedWindows"] == 0);
}

TEST_CASE("ribdiff --stat sums the changes per block", "[ribdiff]") {
    const Run r = ribdiff("--stat scene.rib display_changed.rib");
    CHECK(r.status == 1);
    CHECK(r.out == " (top level) | 4 changed, 1 added, 1 removed\n 6 changes in 1 block\n");
    CHECK(ribdiff("--stat scene.rib scene.rib").out.empty());
}

TEST_CASE("ribdiff options: tolerances, --ignore, --ignore-comments, --follow-archives", "[ribdiff]") {
    CHECK(ribdiff("--ulps 1 scene.rib one_ulp.rib").status == 0);
    CHECK(ribdiff("--abs 1e-7 scene.rib one_ulp.rib").status == 0);
    CHECK(ribdiff("--rel 1e-7 scene.rib one_ulp.rib").status == 0);
    CHECK(ribdiff("--rel 1e-8 scene.rib one_ulp.rib").status == 1);
    CHECK(ribdiff("--ignore Display 'Option \"statistics\"' --ignore-comments scene.rib display_changed.rib").status == 0);
    CHECK(ribdiff("--ignore Display Option:statistics scene.rib display_changed.rib").status == 1);   // comments
    CHECK(ribdiff("--follow-archives scene.rib archive_reference.rib").status == 0);
    CHECK(ribdiff("scene.rib archive_reference.rib").status == 1);
}

TEST_CASE("ribdiff caps its output with a count of the rest, and escapes what it echoes", "[ribdiff]") {
    TempDir t("ribdiff-tool-cap");
    std::string a, b;
    for (int i = 0; i < 500; ++i) {
        a += "Sphere " + std::to_string(i + 1) + " -1 1 360\n";
        b += "Sphere " + std::to_string(i + 1) + " -1 1 180\n";
    }
    const fs::path pa = t.write("a.rib", a), pb = t.write("b.rib", b);
    const Run r = ribdiff(quote(pa.string()) + " " + quote(pb.string()));
    CHECK(r.status == 1);
    CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 101);
    CHECK(r.out.ends_with("... and 400 more changes (--max-changes)\n"));
    const Run all = ribdiff("--max-changes 0 " + quote(pa.string()) + " " + quote(pb.string()));
    CHECK(std::count(all.out.begin(), all.out.end(), '\n') == 500);
    // A string with terminal escapes is shown escaped.
    const fs::path ea = t.write("e.rib", "Surface \"plastic\"\n"), eb = t.write("f.rib", "Surface \"\\033[31mred\"\n");
    const Run e = ribdiff(quote(ea.string()) + " " + quote(eb.string()));
    CHECK(e.out.find('\033') == std::string::npos);
    CHECK(e.out.find("\"\\033[31mred\"") != std::string::npos);   // spelled as RIB writes it
}

TEST_CASE("ribdiff --render reports the pixel difference and writes a difference image", "[ribdiff]") {
    TempDir t("ribdiff-tool-render");
    const fs::path image = t.path / "diff.png";
    const Run same = ribdiff("--render --render-size 16x12 scene.rib scene_respelled.rib");
    CHECK(same.status == 0);
    CHECK(same.out == "render 16x12: max difference 0, RMS 0, 0 of 192 pixels differ\n");
    const Run moved = ribdiff("--render --render-size 32 --diff-image " + quote(image.string()) +
                              " --format json scene.rib deleted_mesh.rib");
    CHECK(moved.status == 1);
    const auto j = nlohmann::json::parse(moved.out);
    CHECK(j["render"]["width"] == 32);
    CHECK(j["render"]["pixels"] == 32 * 32);
    CHECK(j["render"]["maxDifference"].get<double>() > 0.1);   // the mesh was visible
    CHECK(j["render"]["differingPixels"].get<int>() > 0);
    CHECK(fs::file_size(image) > 0);
    CHECK_FALSE(fs::exists(t.path / "diff.png.tmp"));
}

#endif
