// SPDX-License-Identifier: Apache-2.0
// Locating the shared and project corpora for tests.
#include "corpus.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string_view>

namespace rib::test {

std::filesystem::path sharedCorpus() {
    if (const char* env = std::getenv("LIBRIB_SHARED_CORPUS"); env && *env) return env;
    return LIBRIB_SHARED_CORPUS;
}

bool hasSharedCorpus() {
    std::error_code ec;
    return std::filesystem::is_directory(sharedCorpus() / "rib", ec);
}

bool sharedCorpusExpected() {
    const char* ci = std::getenv("CI");
    return ci && std::string_view(ci) == "true";
}

void exitSkippedUnderCTest(const std::string& why) {
    if (!std::getenv("LIBRIB_SOURCE_DIR")) return;
    std::cout << "SKIPPED: " << why << std::endl;
    std::exit(kSkipReturnCode);
}

std::filesystem::path projectCorpus() { return std::filesystem::path(LIBRIB_SOURCE_DIR) / "corpus"; }

std::vector<std::filesystem::path> sharedCorpusFiles(const std::string& dir,
                                                     std::initializer_list<const char*> extensions) {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    const auto root = sharedCorpus() / dir;
    if (!std::filesystem::is_directory(root, ec)) return out;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        const auto ext = it->path().extension();
        if (extensions.size() == 0 || std::any_of(extensions.begin(), extensions.end(),
                                                  [&](const char* x) { return ext == x; }))
            out.push_back(it->path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::filesystem::path> sharedRibFiles() { return sharedCorpusFiles("rib"); }

std::filesystem::path sharedRib(const std::string& relative) { return sharedCorpus() / "rib" / relative; }

std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace rib::test
