// SPDX-License-Identifier: Apache-2.0
// The shared corpus: every file parses with exactly the expected diagnostics, twins give
// identical request streams, and no prefix of any file crashes the reader.
#include <catch2/catch.hpp>

#include <map>

#include "corpus.hpp"
#include "reader_helpers.hpp"
#include "rib/document.hpp"

using namespace rib;
using V = std::vector<std::string>;

namespace {

std::string corpusName(const std::filesystem::path& p) {
    return std::filesystem::relative(p, test::sharedCorpus() / "rib").generic_string();
}

struct FileResult {
    std::vector<std::string> lines;
    std::vector<std::string> errors;   // "code line:col" / "code @offset"
    std::map<std::string, int> warnings;
};

FileResult parseCorpusFile(const std::filesystem::path& p, bool follow,
                           FileStreaming streaming = FileStreaming::Read) {
    SourceManager sm;
    sm.setFileStreaming(streaming);
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    auto id = sm.open(p);
    REQUIRE(id);
    ParseOptions o;
    o.followArchives = follow;
    test::RecordingHandler h;
    parse(sm, *id, h, de, o);
    FileResult r;
    r.lines = h.lines;
    for (const auto& d : sink.diagnostics) {
        std::string s(diagInfo(d.code).id);
        if (d.severity == Severity::Warning) {
            ++r.warnings[s];
            continue;
        }
        s += d.range.isBinary() ? " @" + std::to_string(d.range.begin)
                                : " " + std::to_string(d.range.line) + ":" + std::to_string(d.range.column);
        if (d.range.file != *id) s = corpusName(sm.path(d.range.file)) + " " + s;
        r.errors.push_back(s);
    }
    return r;
}

// The files known to be broken (MANIFEST.tsv notes) and what the reader must say.
const std::map<std::string, V>& expectedErrors() {
    static const std::map<std::string, V> m = {
        {"affine_readrib_1st.rib", {"unknown-request 1:1"}},            // not RIB at all
        {"affine_readrib_binerr.rib", {"binary-reserved-code @23"}},    // 0377 after "version"
        {"ribtools_uteapot.rib", {"unknown-request 1:1"}},              // "set -x" shell line
        {"rmr_terran.rib", {"not-a-number 1573:8"}},                    // "Rotate NaN 0 1 0"
    };
    return m;
}

}  // namespace

TEST_CASE("shared corpus: every RIB file parses with exactly the expected errors", "[corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    const auto files = test::sharedRibFiles();
    REQUIRE(files.size() > 100);
    for (const auto& f : files) {
        const std::string rel = corpusName(f);
        INFO(rel);
        FileResult r = parseCorpusFile(f, false);
        auto it = expectedErrors().find(rel);
        CHECK(r.errors == (it == expectedErrors().end() ? V{} : it->second));
        if (rel == "cgkit_riout_ref.rib") {
            // cgkit writes every integer as a real ("Format 800.0 600.0 1.0"): accepted.
            CHECK(r.warnings == std::map<std::string, int>{{"real-for-integer", 47}});
        } else {
            CHECK(r.warnings.empty());
        }
    }
}

TEST_CASE("shared corpus: streaming the mapping gives what the read window gives", "[corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    for (const auto& f : test::sharedRibFiles()) {
        INFO(corpusName(f));
        const FileResult read = parseCorpusFile(f, true);
        const FileResult mapped = parseCorpusFile(f, true, FileStreaming::Map);
        CHECK(read.lines == mapped.lines);
        CHECK(read.errors == mapped.errors);
        CHECK(read.warnings == mapped.warnings);
    }
}

TEST_CASE("shared corpus: files known to be broken keep their good requests", "[corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    // "Rotate NaN 0 1 0" is dropped; the other 3122 of the 3123 requests are delivered.
    FileResult terran = parseCorpusFile(test::sharedRib("rmr_terran.rib"), false);
    CHECK(terran.lines.size() == 3122);
    FileResult binerr = parseCorpusFile(test::sharedRib("affine_readrib_binerr.rib"), false);
    CHECK(binerr.lines.empty());   // `version` lost its argument to the 0377 byte
    // "set -x" is skipped as one unknown request; the 73 requests after it are read.
    FileResult teapot = parseCorpusFile(test::sharedRib("ribtools_uteapot.rib"), false);
    CHECK(teapot.lines.size() == 73);
    CHECK(teapot.lines.front().rfind("Display ", 0) == 0);
}

TEST_CASE("shared corpus: ReadArchive followed through the corpus directories", "[corpus][archive]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    // Archives that do not exist in the corpus are reported where they are named (the same
    // positions as in ribcheck's transcript), and no other file has an archive error.
    const std::map<std::string, V> missing = {
        // `${MATDIR}/m_shading.rib` (line 108) needs renderer variables: passed on, silently.
        {"rfm21_materialSample/materialSample_v1.rib", {"archive-not-found 8:13"}},
        // `buddha.zip!buddha.rib`: the zip itself is missing.
        {"ncca_lighting/rgb.rib", {"archive-not-found 36:16"}},
        {"aqsis_Bug1471457.rib", {"archive-not-found 35:17"}},   // `pointlight`
        // The search-path test names `target`, which is in none of its search paths.
        {"affine_readrib_searchtest.rib", {"archive-not-found 13:13"}},
        // `include.rib` is missing; `mymodel.rib` (162:33) is a DelayedReadArchive, which
        // the parser does not follow (ribcheck reports it).
        {"cgkit_riout_ref.rib", {"archive-not-found 119:13"}},
    };
    for (const auto& f : test::sharedRibFiles()) {
        const std::string rel = corpusName(f);
        if (expectedErrors().count(rel)) continue;
        INFO(rel);
        FileResult r = parseCorpusFile(f, true);
        std::vector<std::string> archiveErrors, other;
        for (const auto& e : r.errors) (e.find("archive-") != std::string::npos ? archiveErrors : other).push_back(e);
        CHECK(other.empty());
        // Every file: exactly the listed archive errors, none for a file not listed.
        const auto it = missing.find(rel);
        CHECK(archiveErrors == (it == missing.end() ? V{} : it->second));
    }
    // The gzip chain gzr.rib -> gzr1.rib -> ... -> gzr14.rib, each gzip named .rib: the
    // "# LINE n" comments count up 0..28 when the archives are followed in place.
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    auto id = sm.open(test::sharedRib("affine_gzr_chain/gzr.rib"));
    REQUIRE(id);
    ParseOptions o;
    o.followArchives = true;
    test::RecordingOptions rec;
    rec.comments = true;
    test::RecordingHandler h(rec);
    CHECK(parse(sm, *id, h, de, o));
    std::vector<int> numbers;
    for (const auto& l : h.lines)
        if (l.rfind("# LINE ", 0) == 0) numbers.push_back(std::stoi(l.substr(7)));
    std::vector<int> expected(29);
    for (int k = 0; k < 29; ++k) expected[static_cast<std::size_t>(k)] = k;
    CHECK(numbers == expected);
    CHECK(sm.size() == 15);
}

namespace {

/// Transcripts of both files without `version` (catrib/Aqsis binary writers encode 3.03 as
/// fixed point 0212 3 7 256 = 3.0299988, ASCII writes 3.03), and every differing line pair.
std::vector<std::pair<std::string, std::string>> twinDiff(const std::string& a, const std::string& b) {
    auto load = [](const std::string& rel) {
        FileResult r = parseCorpusFile(test::sharedRib(rel), false);
        CHECK(r.errors.empty());
        V out;
        for (auto& l : r.lines)
            if (l.rfind("version ", 0) != 0) out.push_back(l);
        return out;
    };
    V la = load(a), lb = load(b);
    REQUIRE(la.size() == lb.size());
    REQUIRE(!la.empty());
    std::vector<std::pair<std::string, std::string>> d;
    for (std::size_t k = 0; k < la.size(); ++k)
        if (la[k] != lb[k]) d.emplace_back(la[k], lb[k]);
    return d;
}

using Diffs = std::vector<std::pair<std::string, std::string>>;

}  // namespace

TEST_CASE("shared corpus: binary / ASCII / gzip twins give identical request streams", "[corpus][twins]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    CHECK(twinDiff("affine_ribdump_bin.rib", "affine_ribdump_ascii.rib").empty());
    CHECK(twinDiff("affine_readrib_binstr.rib", "affine_readrib_string.rib").empty());
    CHECK(twinDiff("affine_readrib_gzip.rib", "affine_readrib_gunzip.rib").empty());
    CHECK(twinDiff("aqsis2003_torus_bin.rib", "aqsis2003_torus_bin_gzip.rib.gz").empty());
    // The files themselves differ in the output name ...
    CHECK(twinDiff("aqsis_RIBProcessing_binary.rib", "aqsis_RIBProcessing_ascii_gzip.rib") ==
          Diffs{{"Display s:\"binary.tif\" s:\"file\" s:\"rgba\" \"string compression\"{string}=s[\"lzw\"]",
                 "Display s:\"ascii_gzip.tif\" s:\"file\" s:\"rgba\" \"string compression\"{string}=s[\"lzw\"]"}});
    // ... and in the light handles the two exports numbered differently.
    CHECK(twinDiff("aqsis2003_torus_bin.rib", "aqsis2003_torus_gzip.rib.gz") ==
          Diffs{{"LightSource s:\"pointlight\" i:0 \"intensity\"{uniform float}=f[150000]",
                 "LightSource s:\"pointlight\" i:2 \"intensity\"{uniform float}=f[150000]"},
                {"LightSource s:\"pointlight\" i:1 \"intensity\"{uniform float}=f[1e+05]",
                 "LightSource s:\"pointlight\" i:3 \"intensity\"{uniform float}=f[1e+05]"},
                {"LightSource s:\"pointlight\" i:2 \"intensity\"{uniform float}=f[1e+05]",
                 "LightSource s:\"pointlight\" i:4 \"intensity\"{uniform float}=f[1e+05]"}});
}

namespace {

struct Null : RequestHandler {
    std::size_t n = 0;
    void request(const Call& c) override { n += c.args.size() + c.params.size(); }
};

void parsePrefix(std::string_view bytes, std::size_t len, bool document) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    FileId id = sm.addMemory("prefix.rib", std::string(bytes.substr(0, len)));
    Null h;
    parse(sm, id, h, de);
    if (document) {
        Document d = parseDocument(sm, id, de);
        CHECK(d.file == id);
    }
}

}  // namespace

TEST_CASE("shared corpus: every prefix terminates without a crash", "[corpus][prefix]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    std::size_t runs = 0;
    for (const auto& f : test::sharedRibFiles()) {
        INFO(corpusName(f));
        SourceManager sm;
        auto id = sm.open(f);
        REQUIRE(id);
        const std::string raw = test::readFile(f);
        std::string_view decoded = *sm.contents(*id);
        // All prefixes of small files; for big ones a stride bounded by ~2 MB of parsing per
        // file, plus every prefix near the start and the last few.
        const std::size_t n = decoded.size();
        const std::size_t budget = std::size_t{2} << 20;
        const std::size_t stride = n <= 2048 ? 1 : std::max<std::size_t>(1, n * n / 2 / budget);
        for (std::size_t len = 0; len <= n; ++len) {
            if (len % stride != 0 && len > 256 && len + 8 < n) continue;
            parsePrefix(decoded, len, runs % 8 == 0);
            ++runs;
        }
        if (sm.compression(*id) == Compression::Gzip) {
            // Truncated gzip: reported, never a crash.
            for (std::size_t len = 0; len < raw.size(); len += std::max<std::size_t>(1, raw.size() / 64)) {
                parsePrefix(raw, len, true);
                ++runs;
            }
        }
    }
    CHECK(runs > 5000);
}

TEST_CASE("shared corpus: the document keeps every byte of ASCII files", "[corpus][document]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    for (const auto& f : test::sharedRibFiles()) {
        SourceManager sm;
        CollectingSink sink;
        DiagnosticEngine de(sink, sm);
        auto id = sm.open(f);
        REQUIRE(id);
        Document d = parseDocument(sm, *id, de);
        std::string_view all = *sm.contents(*id);
        bool binary = false;
        for (const auto& t : d.tokens) binary |= t.binary;
        if (binary) continue;
        INFO(corpusName(f));
        // Non-whitespace bytes of the input are exactly the tokens' texts, in order.
        std::string fromTokens, fromInput;
        for (const auto& t : d.tokens) fromTokens += t.text;
        for (char c : all)
            if (c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') fromInput += c;
        std::string squeezed;
        for (char c : fromTokens)
            if (c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') squeezed += c;
        CHECK(squeezed == fromInput);
        std::size_t newlines = d.trailingNewlines;
        for (const auto& t : d.tokens) newlines += t.newlinesBefore;
        std::size_t inputNewlines = 0;
        for (std::size_t k = 0; k < all.size(); ++k)
            if (all[k] == '\n' || (all[k] == '\r' && (k + 1 == all.size() || all[k + 1] != '\n'))) ++inputNewlines;
        // Line breaks inside strings belong to the string token, not to newlinesBefore.
        std::size_t inStrings = 0;
        for (const auto& t : d.tokens)
            if (t.kind == SyntaxKind::String)
                for (std::size_t k = 0; k < t.text.size(); ++k)
                    if (t.text[k] == '\n' || (t.text[k] == '\r' && (k + 1 == t.text.size() || t.text[k + 1] != '\n')))
                        ++inStrings;
        CHECK(newlines + inStrings == inputNewlines);
    }
}
