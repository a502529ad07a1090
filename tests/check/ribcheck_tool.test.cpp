// SPDX-License-Identifier: Apache-2.0
// The ribcheck tool: exit codes, output formats (SARIF checked structurally), selection,
// config files, suppressions, parallel determinism, and the shared-corpus transcript.
#include <catch2/catch.hpp>

#ifdef RIBCHECK_EXE

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "corpus.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;
using rib::test::projectCorpus;
using rib::test::readFile;

namespace {

using Run = rib::test::ToolRun;
using rib::test::runShell;
using rib::test::TempDir;
const auto& quote = rib::test::shellQuote;

/// Runs ribcheck with `args` (already shell-quoted) in `dir`; stderr is discarded unless
/// `withStderr`.
Run ribcheck(const std::string& args, const fs::path& dir = fs::current_path(), bool withStderr = false) {
    const std::string cmd = "cd " + quote(dir.string()) + " && " + quote(RIBCHECK_EXE) + " --no-config --color never " + args +
                            (withStderr ? " 2>&1" : " 2>/dev/null");
    return runShell(cmd);
}

fs::path checkCorpus() { return projectCorpus() / "check"; }

}  // namespace

TEST_CASE("ribcheck exit codes", "[tool]") {
    TempDir t("ribcheck_exit");
    t.write("clean.rib", "WorldBegin\nSphere 1 -1 1 360\nWorldEnd\n");
    t.write("warn.rib", "WorldBegin\nScale 1 0 1\nWorldEnd\n");
    t.write("bad.rib", "WorldBegin\nAttributeEnd\nWorldEnd\n");
    CHECK(ribcheck("clean.rib", t.path).status == 0);
    CHECK(ribcheck("warn.rib", t.path).status == 0);             // warnings allowed
    CHECK(ribcheck("--werror warn.rib", t.path).status == 1);
    CHECK(ribcheck("bad.rib", t.path).status == 1);
    CHECK(ribcheck("missing.rib", t.path).status == 2);          // I/O error
    CHECK(ribcheck("clean.rib missing.rib", t.path).status == 2);
    CHECK(ribcheck("--no-such-option clean.rib", t.path).status == 2);
    CHECK(ribcheck("", t.path).status == 2);                     // no input
    CHECK(ribcheck("--select no-such-rule clean.rib", t.path).status == 2);
    CHECK(ribcheck("--ignore nesting bad.rib", t.path).status == 0);
    CHECK(ribcheck("- < bad.rib", t.path).status == 1);          // stdin
    const Run help = ribcheck("--help", t.path);
    CHECK(help.status == 0);
    CHECK(help.out.find("2  usage error") != std::string::npos);
}

TEST_CASE("ribcheck text output: location, caret, notes, summary", "[tool]") {
    const Run r = ribcheck("201_bad_mismatched-end.rib", checkCorpus());
    CHECK(r.status == 1);
    CHECK(r.out ==
          "201_bad_mismatched-end.rib:7:3: error: AttributeEnd closes AttributeBegin but TransformBegin is still open [mismatched-end]\n"
          "    AttributeEnd\n"
          "    ^~~~~~~~~~~~\n"
          "201_bad_mismatched-end.rib:5:5: note: TransformBegin opened here\n"
          "      TransformBegin\n"
          "      ^~~~~~~~~~~~~~\n"
          "201_bad_mismatched-end.rib:4:3: note: AttributeBegin opened here\n"
          "    AttributeBegin\n"
          "    ^~~~~~~~~~~~~~\n"
          "1 error and 0 warnings in 1 file\n");
}

TEST_CASE("ribcheck --format json", "[tool]") {
    const Run r = ribcheck("--format json 283_bad_index-out-of-range.rib 341_bad_unsafe-procedural.rib", checkCorpus());
    CHECK(r.status == 1);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j["diagnostics"].size() == 2);
    CHECK(j["diagnostics"][0]["rule"] == "index-out-of-range");
    CHECK(j["diagnostics"][0]["severity"] == "error");
    CHECK(j["diagnostics"][0]["category"] == "RIE_CONSISTENCY");
    CHECK(j["diagnostics"][0]["location"]["line"] == 4);
    CHECK(j["diagnostics"][0]["location"]["column"] == 22);
    CHECK(j["diagnostics"][1]["rule"] == "unsafe-procedural");
    CHECK(j["summary"]["files"] == 2);
    CHECK(j["summary"]["errors"] == 1);
    CHECK(j["summary"]["warnings"] == 1);
}

TEST_CASE("ribcheck --format sarif is structurally valid SARIF 2.1.0", "[tool][sarif]") {
    const Run r = ribcheck("--format sarif 201_bad_mismatched-end.rib 202_bad_unclosed-block.rib 380_bad_unused-suppression.rib",
                           checkCorpus());
    CHECK(r.status == 1);
    const auto log = nlohmann::json::parse(r.out);
    CHECK(log["version"] == "2.1.0");
    CHECK(log["$schema"].get<std::string>().find("sarif-2.1.0") != std::string::npos);
    REQUIRE(log["runs"].is_array());
    REQUIRE(log["runs"].size() == 1);
    const auto& run = log["runs"][0];
    const auto& driver = run["tool"]["driver"];
    CHECK(driver["name"] == "ribcheck");
    REQUIRE(driver["rules"].is_array());
    std::set<std::string> ruleIds;
    for (const auto& rule : driver["rules"]) {
        REQUIRE(rule["id"].is_string());
        CHECK(ruleIds.insert(rule["id"].get<std::string>()).second);   // unique
        CHECK(rule["shortDescription"]["text"].is_string());
        const std::string level = rule["defaultConfiguration"]["level"];
        CHECK((level == "error" || level == "warning" || level == "note"));
    }
    CHECK(ruleIds.count("mismatched-end") == 1);
    REQUIRE(run["results"].is_array());
    REQUIRE(run["results"].size() == 3);
    std::set<std::string> fingerprints;
    for (const auto& res : run["results"]) {
        const std::string id = res["ruleId"];
        REQUIRE(res["ruleIndex"].is_number_unsigned());
        CHECK(driver["rules"][res["ruleIndex"].get<std::size_t>()]["id"] == id);
        const std::string level = res["level"];
        CHECK((level == "error" || level == "warning" || level == "note" || level == "none"));
        CHECK(res["message"]["text"].is_string());
        REQUIRE(res["locations"].size() == 1);
        const auto& pl = res["locations"][0]["physicalLocation"];
        const std::string uri = pl["artifactLocation"]["uri"];
        CHECK(uri.find('\\') == std::string::npos);
        CHECK(uri.find(' ') == std::string::npos);
        CHECK(pl["region"]["startLine"].get<int>() >= 1);
        CHECK(pl["region"]["startColumn"].get<int>() >= 1);
        if (res.contains("relatedLocations"))
            for (const auto& rl : res["relatedLocations"]) {
                CHECK(rl["id"].is_number_unsigned());
                CHECK(rl["message"]["text"].is_string());
            }
        const std::string fp = res["partialFingerprints"]["ribcheck/v1"];
        CHECK(std::regex_match(fp, std::regex("[0-9a-f]{16}")));
        CHECK(fingerprints.insert(fp).second);
    }
    CHECK(run["results"][0]["ruleId"] == "mismatched-end");
    CHECK(run["results"][0]["relatedLocations"].size() == 2);
}

TEST_CASE("SARIF fingerprints do not depend on line numbers", "[tool][sarif]") {
    TempDir t("ribcheck_fp");
    t.write("a.rib", "WorldBegin\nSides 3\nWorldEnd\n");
    t.write("b.rib", "\n\n# moved down\nWorldBegin\nSides 3\nWorldEnd\n");
    auto fp = [&](const std::string& f) {
        const auto log = nlohmann::json::parse(ribcheck("--format sarif " + f, t.path).out);
        return log["runs"][0]["results"][0]["partialFingerprints"]["ribcheck/v1"].get<std::string>();
    };
    // Same rule and source line in a file of the same name: same fingerprint.
    t.write("c.rib", "WorldBegin\nSides 3\nWorldEnd\n");
    const std::string before = fp("c.rib");
    t.write("c.rib", "\n\n# moved down\nWorldBegin\nSides 3\nWorldEnd\n");
    CHECK(fp("c.rib") == before);
    CHECK(fp("a.rib") != fp("b.rib"));   // the file is part of the identity
}

TEST_CASE("every ribcheck format escapes control bytes and invalid UTF-8 from the input", "[tool]") {
    TempDir t("ribcheck-escapes");
    // ESC ] ... BEL retitles a terminal, ESC [2J clears it; \303( is not UTF-8.
    // The file name holds an ESC too.
    std::ofstream(t.path / "e\x1b.rib", std::ios::binary) << "WorldBegin\nShadingInterpolation \"\x1b]0;x\x07\x1b[2J\xc3(\"\nWorldEnd\n";
    const std::string shown = "'\\x1B]0;x\\x07\\x1B[2J\\xC3('";
    for (const char* format : {"text", "json", "sarif", "github"}) {
        INFO(format);
        const Run r = ribcheck(std::string("--format ") + format + " " + quote("e\x1b.rib"), t.path);
        CHECK(r.status == 1);
        CHECK(r.out.find_first_of("\x1b\x07") == std::string::npos);
        CHECK(r.out.find("\xc3(") == std::string::npos);
        if (std::string_view(format) == "json" || std::string_view(format) == "sarif") {
            const auto j = nlohmann::json::parse(r.out);   // valid JSON, so valid UTF-8
            const std::string message = std::string_view(format) == "json"
                                            ? j["diagnostics"][0]["message"].get<std::string>()
                                            : j["runs"][0]["results"][0]["message"]["text"].get<std::string>();
            CHECK(message.rfind(shown, 0) == 0);
            if (std::string_view(format) == "sarif") {
                CHECK(j["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] ==
                      "e%1B.rib");
            } else {
                CHECK(j["diagnostics"][0]["location"]["file"] == "e\\x1B.rib");
            }
        } else {
            CHECK(r.out.find(shown) != std::string::npos);
            CHECK(r.out.find("e\\x1B.rib") != std::string::npos);
        }
    }
}

TEST_CASE("ribcheck --format github", "[tool]") {
    const Run r = ribcheck("--format github 242_bad_out-of-range.rib 290_bad_motion-times.rib", checkCorpus());
    CHECK(r.status == 1);
    CHECK(r.out ==
          "::error file=242_bad_out-of-range.rib,line=3,col=13,endColumn=16,title=out-of-range::Clipping far plane (0.1) must be beyond the near plane (10) [out-of-range]\n"
          "::warning file=290_bad_motion-times.rib,line=4,col=15,endColumn=20,title=motion-times::MotionBegin times must increase: 1 then 0 [motion-times]\n");
}

TEST_CASE("ribcheck --select, --ignore, --max-errors, --profile", "[tool]") {
    TempDir t("ribcheck_select");
    t.write("s.rib", "WorldBegin\nSides 3\nOrientation \"x\"\nAttributeEnd\nSurface \"plastic\"\nWorldEnd\n");
    auto rules = [&](const std::string& args) {
        std::vector<std::string> out;
        const Run r = ribcheck("--format json " + args + " s.rib", t.path);
        const auto j = nlohmann::json::parse(r.out);
        for (const auto& d : j["diagnostics"]) out.push_back(d["rule"]);
        return out;
    };
    using V = std::vector<std::string>;
    CHECK(rules("") == V{"out-of-range", "invalid-enum", "unmatched-end"});
    CHECK(rules("--select nesting") == V{"unmatched-end"});
    CHECK(rules("--select out-of-range,invalid-enum") == V{"out-of-range", "invalid-enum"});
    CHECK(rules("--ignore arguments") == V{"unmatched-end"});
    CHECK(rules("--max-errors 2") == V{"out-of-range", "invalid-enum"});
    CHECK(rules("--profile prman --select profile") == V{"removed-request"});
    CHECK(ribcheck("--max-errors 1 s.rib", t.path).out.find("stopped after 1 errors") != std::string::npos);
}

TEST_CASE("ribcheck reads .ribcheck.toml walking up from each file", "[tool][config]") {
    TempDir t("ribcheck_config");
    fs::create_directories(t.path / "shots" / "sh010");
    t.write(".ribcheck.toml", "ignore = [\"out-of-range\"]\n[rules]\nsingular-transform = \"error\"\n");
    t.write("shots/sh010/a.rib", "WorldBegin\nSides 3\nScale 0 1 1\nWorldEnd\n");
    const std::string cmd = quote(RIBCHECK_EXE) + " --color never --format json shots/sh010/a.rib";
    const Run run = runShell("cd " + quote(t.path.string()) + " && " + cmd);
    const auto j = nlohmann::json::parse(run.out);
    REQUIRE(j["diagnostics"].size() == 1);
    CHECK(j["diagnostics"][0]["rule"] == "singular-transform");
    CHECK(j["diagnostics"][0]["severity"] == "error");
    CHECK(run.status == 1);
    // A broken config is a usage error.
    t.write("bad.toml", "ignore = 3\n");
    const Run bad = ribcheck("--config bad.toml shots/sh010/a.rib", t.path);
    CHECK(bad.status == 2);
}

TEST_CASE("ribcheck --list-rules and --explain", "[tool]") {
    const Run list = ribcheck("--list-rules");
    CHECK(list.status == 0);
    CHECK(list.out.find("mismatched-end") != std::string::npos);
    CHECK(ribcheck("--list-rules --format markdown").out == readFile(fs::path(LIBRIB_SOURCE_DIR) / "docs" / "rules.md"));
    const Run ex = ribcheck("--explain index-out-of-range");
    CHECK(ex.status == 0);
    CHECK(ex.out.find("What it catches:") != std::string::npos);
    CHECK(ex.out.find("PointsPolygons [3] [0 1 3]") != std::string::npos);
    CHECK(ribcheck("--explain nonsense").status == 2);
}

TEST_CASE("ribcheck -j gives the same output as one job", "[tool]") {
    std::string files;
    for (const auto& e : fs::directory_iterator(checkCorpus())) files += " " + quote(e.path().filename().string());
    const Run one = ribcheck("-j 1" + files, checkCorpus());
    const Run two = ribcheck("-j 2" + files, checkCorpus());
    CHECK(one.status == 1);
    CHECK(one.out == two.out);
    CHECK(one.out.size() > 1000);
}

TEST_CASE("ribcheck over the shared corpus matches the approved transcript", "[tool][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    const fs::path dir = rib::test::sharedCorpus() / "rib";
    std::vector<std::string> rel;
    for (const fs::path& p : rib::test::sharedRibFiles()) rel.push_back(fs::relative(p, dir).generic_string());
    std::sort(rel.begin(), rel.end());
    std::string args = "-j 2";
    for (const std::string& r : rel) args += " " + quote(r);
    const Run r = ribcheck(args, dir);
    const std::string actual = r.out + "# exit status: " + std::to_string(r.status) + "\n";
    const fs::path expected = fs::path(LIBRIB_SOURCE_DIR) / "corpus" / "expected" / "shared-corpus.ribcheck.txt";
    if (actual != readFile(expected)) {
        const fs::path out = fs::path(LIBRIB_BINARY_DIR) / "shared-corpus.ribcheck.txt.actual";
        std::ofstream(out, std::ios::binary) << actual;
        FAIL("ribcheck output differs from " << expected.string() << "; see " << out.string()
                                             << " and run tests/check/approve.sh to accept it");
    }
    // The transcript never contains an error for a file the manifest calls valid: errors
    // only appear in files with known problems (reviewed in the transcript).
    CHECK(r.status == 1);
}

#endif  // RIBCHECK_EXE
