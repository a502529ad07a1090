// SPDX-License-Identifier: Apache-2.0
// Test helpers for the shared corpus (../shared/corpus) and the project's own corpus/.
//
// The shared corpus is optional locally and required in CI: tests that need it start with
// LIBRIB_REQUIRE_SHARED_CORPUS(), which makes them skipped (CTest) or failed (CI) without it.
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

/// Exit status of a test that cannot run; CTest's SKIP_RETURN_CODE on every discovered test
/// (cmake/LibribHelpers.cmake), so such a test shows as skipped, never as passed.
inline constexpr int kSkipReturnCode = 77;
/// Whether CI=true: there the shared corpus is expected, and a test missing it fails.
bool sharedCorpusExpected();
/// Run by CTest (one test case per process, LIBRIB_SOURCE_DIR in the environment), prints
/// `SKIPPED: why` and exits with kSkipReturnCode; run by hand, returns (the caller warns and
/// returns, since other test cases of the run must still run).
void exitSkippedUnderCTest(const std::string& why);
}  // namespace rib::test

/// Catch2 2 has no skip: a TEST_CASE that cannot run starts with this (`why` a string).
#define LIBRIB_SKIP_TEST(why)                                \
    do {                                                     \
        const std::string why_ = (why);                      \
        ::rib::test::exitSkippedUnderCTest(why_);            \
        WARN(why_ << "; not run");                           \
        return;                                              \
    } while (false)

/// A TEST_CASE that needs the shared corpus starts with this. Absent the corpus it fails
/// under CI and is skipped otherwise.
#define LIBRIB_REQUIRE_SHARED_CORPUS()                                                              \
    do {                                                                                            \
        if (!::rib::test::hasSharedCorpus()) {                                                      \
            if (::rib::test::sharedCorpusExpected())                                                \
                FAIL("the shared corpus is expected under CI (CI=true) but is not at "              \
                     << ::rib::test::sharedCorpus().string());                                      \
            LIBRIB_SKIP_TEST("the shared corpus is not at " + ::rib::test::sharedCorpus().string()); \
        }                                                                                           \
    } while (false)
