// SPDX-License-Identifier: Apache-2.0
// corpus/realworld: the forms production exporters write that renderers accept (issue 13).
// Every file listed in its MANIFEST.tsv checks with zero errors and exactly the quirk
// warnings the manifest names; every .rib there is listed (so none is checked by nobody).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "check_support.hpp"
#include "corpus.hpp"

namespace fs = std::filesystem;
using rib::test::check;
using rib::test::show;

namespace {

struct Row {
    std::string file;
    std::vector<std::string> warnings;
};

std::vector<std::string> splitTabs(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, '\t')) out.push_back(cell);
    return out;
}

std::vector<Row> manifest(const fs::path& dir) {
    std::vector<Row> rows;
    std::istringstream in(rib::test::readFile(dir / "MANIFEST.tsv"));
    std::string line;
    std::getline(in, line);   // header
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto cells = splitTabs(line);
        REQUIRE(cells.size() >= 5);
        Row r{cells[0], {}};
        std::istringstream w(cells[4]);
        for (std::string id; w >> id;) r.warnings.push_back(id);
        rows.push_back(std::move(r));
    }
    return rows;
}

}  // namespace

TEST_CASE("real-world exporter forms check without errors, with exactly their quirk warnings", "[check][realworld]") {
    const fs::path dir = rib::test::projectCorpus() / "realworld";
    const auto rows = manifest(dir);
    REQUIRE(rows.size() >= 5);
    std::set<std::string> listed;
    for (const Row& r : rows) {
        INFO(r.file);
        listed.insert(r.file);
        const auto f = check(rib::test::readFile(dir / r.file), {}, r.file);
        INFO(show(f));
        std::vector<std::string> errors, warnings;
        for (const auto& x : f) (x.severity >= rib::Severity::Error ? errors : warnings).push_back(x.id);
        CHECK(errors.empty());
        std::sort(warnings.begin(), warnings.end());
        auto want = r.warnings;
        std::sort(want.begin(), want.end());
        CHECK(warnings == want);
    }
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".rib") CHECK(listed.count(e.path().filename().string()) == 1);
}
