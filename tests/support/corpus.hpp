// SPDX-License-Identifier: Apache-2.0
// Test helpers for the shared corpus (../shared/corpus) and the project's own corpus/.
//
// The shared corpus is optional: tests that need it call LIBRIB_REQUIRE_SHARED_CORPUS(),
// which WARNs and returns from the test case when it is absent.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace rib::test {

/// The shared corpus root (`LIBRIB_SHARED_CORPUS`, overridable by the environment variable
/// of the same name).
std::filesystem::path sharedCorpus();
bool hasSharedCorpus();
/// The project's own corpus/ directory.
std::filesystem::path projectCorpus();

/// Every regular file under `sharedCorpus()/<dir>` (recursively) whose extension is one of
/// `extensions` (all files when empty), sorted, as absolute paths; empty without the corpus.
std::vector<std::filesystem::path> sharedCorpusFiles(const std::string& dir,
                                                     std::initializer_list<const char*> extensions = {});
/// sharedCorpusFiles("rib"): every file of the RIB corpus.
std::vector<std::filesystem::path> sharedRibFiles();
/// `sharedCorpus()/rib/<relative>`.
std::filesystem::path sharedRib(const std::string& relative);
/// The whole content of a file (binary-safe); empty if unreadable.
std::string readFile(const std::filesystem::path& p);

}  // namespace rib::test

/// Catch2 2: skip the current TEST_CASE (with a warning) when the shared corpus is absent.
#define LIBRIB_REQUIRE_SHARED_CORPUS()                                                   \
    do {                                                                                 \
        if (!::rib::test::hasSharedCorpus()) {                                           \
            WARN("shared corpus not found at " << ::rib::test::sharedCorpus().string()   \
                                               << "; skipping");                         \
            return;                                                                      \
        }                                                                                \
    } while (false)
