// SPDX-License-Identifier: Apache-2.0
// Properties over every file of the shared corpus: ribfmt keeps meaning and is idempotent;
// ASCII <-> binary conversions keep the request stream bit-exact; binary is deterministic.
#include <catch2/catch.hpp>

#include <algorithm>

#include <sstream>
#include <vector>

#include "corpus.hpp"
#include "write_test_util.hpp"

using namespace rib;
using namespace rib::test;

namespace {

std::vector<FormatStyle> styles() {
    std::vector<FormatStyle> s(6);
    s[1].width = 40;
    s[2].width = 200;
    s[2].indent = 4;
    s[2].continuationIndent = 2;
    s[3].indent = 0;
    s[3].continuationIndent = 0;
    s[3].maxBlankLines = 0;
    s[4].normaliseNumbers = true;
    s[5].groupArrays = false;
    s[5].maxBlankLines = 3;
    s[5].width = 20;
    return s;
}

std::string describe(const FormatStyle& s) {
    std::ostringstream os;
    os << "width=" << s.width << " indent=" << s.indent << " cont=" << s.continuationIndent
       << " blanks=" << s.maxBlankLines << " normalise=" << s.normaliseNumbers << " group=" << s.groupArrays;
    return os.str();
}

/// Request lines only, without `version` (twins differ in their headers).
std::string requestsOnly(const std::string& transcript) {
    std::istringstream in(transcript);
    std::string line, out;
    while (std::getline(in, line))
        if (line.rfind("version ", 0) != 0) out += line + "\n";
    return out;
}

}  // namespace

TEST_CASE("corpus: ribfmt keeps every request and comment and is idempotent for every style",
          "[write][format][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    const auto files = sharedRibFiles();
    REQUIRE(!files.empty());
    std::size_t formatted = 0;
    for (const auto& path : files) {
        const std::string bytes = readFile(path);
        const Transcript original = transcribe(bytes);
        for (const FormatStyle& style : styles()) {
            CAPTURE(path.string(), describe(style));
            bool hasErrors = false;
            const std::string once = format(bytes, style, &hasErrors);
            if (hasErrors) continue;   // ribfmt refuses such files
            ++formatted;
            const Transcript after = transcribe(once);
            CHECK(after.errors == original.errors);
            CHECK(after.text == original.text);
            bool again = false;
            CHECK(format(once, style, &again) == once);
            CHECK_FALSE(again);
        }
    }
    CHECK(formatted > files.size() * 4);   // most of the corpus is formattable
}

TEST_CASE("corpus: ascii -> binary -> ascii -> binary keeps the request stream bit-exact",
          "[write][binary][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    std::size_t converted = 0;
    for (const auto& path : sharedRibFiles()) {
        CAPTURE(path.string());
        const std::string bytes = readFile(path);
        const Transcript original = transcribe(bytes);
        if (original.errors) continue;   // the stream of a broken file is not well defined
        ++converted;
        const std::string b1 = convert(bytes, true);
        CHECK(transcribe(b1).text == original.text);
        CHECK(convert(bytes, true) == b1);   // deterministic
        const std::string a1 = convert(b1, false);
        CHECK(transcribe(a1).text == original.text);
        const std::string b2 = convert(a1, true);
        CHECK(transcribe(b2).text == original.text);
        CHECK(b2 == b1);   // nothing is lost on the way through ASCII, not even doubles
        const std::string a0 = convert(bytes, false);
        CHECK(transcribe(a0).text == original.text);
        // The reader's number spellings lead to exactly the choices the text leads to.
        CHECK(convert(bytes, true, nullptr, false) == b1);
        CHECK(convert(bytes, false, nullptr, false) == a0);
        CHECK(convert(b1, false, nullptr, false) == a1);
    }
    CHECK(converted > 100);
}

TEST_CASE("corpus: binary files written by other tools convert to the requests of their ascii twins",
          "[write][binary][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    const std::pair<const char*, const char*> twins[] = {
        {"affine_readrib_binstr.rib", "affine_readrib_string.rib"},
        {"affine_ribdump_bin.rib", "affine_ribdump_ascii.rib"},
        {"aqsis2003_torus_bin.rib", "aqsis2003_torus_bin_gzip.rib.gz"},
    };
    for (const auto& [bin, ascii] : twins) {
        CAPTURE(bin, ascii);
        const std::string binary = readFile(sharedRib(bin));
        REQUIRE(!binary.empty());
        const Transcript fromBinary = transcribe(binary, false);
        CHECK(fromBinary.errors == 0);
        const std::string asText = convert(binary, false);
        // Plain ASCII: no byte a reader could take for a binary token (0200-0377), and
        // no control byte but line breaks and tabs (strings are escaped).
        const auto binaryOrControl = std::count_if(asText.begin(), asText.end(), [](char ch) {
            const auto c = static_cast<unsigned char>(ch);
            return c >= 0x7F || (c < 0x20 && c != '\n' && c != '\t');
        });
        CHECK(binaryOrControl == 0);
        const Transcript converted = transcribe(asText, false);
        CHECK(converted.errors == 0);
        CHECK(converted.text == fromBinary.text);
        CHECK(requestsOnly(converted.text) == requestsOnly(transcribe(readFile(sharedRib(ascii)), false).text));
    }
}

TEST_CASE("corpus: binary output is at most half the size of canonical ascii", "[write][binary][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    // Size is a benchmark target (bench/); here only a sanity bound on the larger files,
    // where string definitions and float arrays pay off.
    for (const char* name : {"ncca_CaveTroll2.rib", "aqsis_many_teapots.rib"}) {
        CAPTURE(name);
        const std::string bytes = readFile(sharedRib(name));
        REQUIRE(!bytes.empty());
        const std::string binary = convert(bytes, true);
        const std::string ascii = convert(bytes, false);
        CHECK(binary.size() * 2 < ascii.size());
    }
}
