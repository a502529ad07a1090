// SPDX-License-Identifier: Apache-2.0
// Streaming: tokens keep offsets, not pointers, so a window that moves on every fill gives
// exactly the tokens of the whole buffer; big gzip inputs parse as their plain text does.
#include <catch2/catch.hpp>

#include <zlib.h>

#include <bit>

#include "corpus.hpp"
#include "rib/spelling.hpp"
#include "reader_helpers.hpp"

using namespace rib;

namespace {

/// A hostile stream: each fill adds `chunk` bytes, drops everything before keepFrom and
/// moves the rest to a new buffer.
class TinyStream final : public SourceStream {
public:
    TinyStream(std::string all, std::size_t chunk) : m_all(std::move(all)), m_chunk(chunk) {}
    std::string_view data() const override { return *m_window; }
    std::uint64_t base() const override { return m_base; }
    bool fill(std::uint64_t keepFrom) override {
        const std::uint64_t end = m_base + m_window->size();
        if (end >= m_all.size()) return false;
        keepFrom = std::min(keepFrom, end);
        const std::uint64_t newEnd = std::min<std::uint64_t>(m_all.size(), end + m_chunk);
        auto next = std::make_unique<std::string>(m_all.substr(keepFrom, newEnd - keepFrom));
        m_window = std::move(next);   // the old bytes are gone: stale pointers would read freed memory
        m_base = keepFrom;
        return true;
    }
    const std::string& error() const override { return m_error; }

private:
    std::string m_all;
    std::size_t m_chunk;
    std::unique_ptr<std::string> m_window = std::make_unique<std::string>();
    std::uint64_t m_base = 0;
    std::string m_error;
};

std::vector<std::string> tokens(SourceStream& s, FileId id) {
    Lexer lx(s, id);
    std::vector<std::string> out;
    for (;;) {
        const Token& t = lx.next();
        std::string d = std::to_string(static_cast<int>(t.kind)) + " " + std::to_string(t.begin) + "-" +
                        std::to_string(t.end) + " " + std::to_string(t.line) + ":" + std::to_string(t.column) + " " +
                        std::to_string(t.newlinesBefore);
        switch (t.kind) {
            case TokenKind::Integer: d += " i" + std::to_string(t.i); break;
            case TokenKind::Real: d += " f" + std::to_string(std::bit_cast<std::uint32_t>(t.f)); break;
            case TokenKind::String: d += " " + test::transcriptString(lx.stringValue(t)); break;
            case TokenKind::Name: d += " " + std::string(lx.nameText(t)); break;
            case TokenKind::Comment:
            case TokenKind::StructureComment: d += " " + std::string(lx.text(t)); break;
            case TokenKind::FloatArray: {
                std::vector<float> v(t.valueSize);
                lx.floatArray(t, v.data());
                for (float f : v) d += " " + floatText(f);
                break;
            }
            case TokenKind::Invalid: d += " " + std::string(diagInfo(t.error).id); break;
            default: break;
        }
        out.push_back(d);
        lx.clearScratch();
        lx.setKeepFrom(t.begin);
        if (t.kind == TokenKind::End) break;
    }
    return out;
}

std::string gzip(const std::string& plain) {
    z_stream z{};
    REQUIRE(deflateInit2(&z, 1, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
    std::string out(deflateBound(&z, plain.size()) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(plain.data()));
    z.avail_in = static_cast<uInt>(plain.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace

TEST_CASE("a moving window gives the same tokens as the whole buffer", "[streaming]") {
    const std::string sample =
        "##RenderMan RIB\r\nversion 3.04\nSurface \"pla\\\nstic\" \"Kd\" [.5]\r"
        "Sphere 1 -1 1 360 # comment\nColor[1 0 0]1e5 -7 \"a\"\"b\"Sides 1Sides 2\n" +
        std::string("\314\001\225Color\246\001\310\003\000\000\000\000\077\200\000\000\100\000\000\000", 24) +
        std::string("\315\000\224name\317\000\212\003\007\256", 13) + "\"unterminated";
    SourceManager sm;
    FileId id = sm.addMemory("s.rib", sample);
    auto whole = sm.stream(id);
    const auto expected = tokens(*whole, id);
    REQUIRE(expected.size() > 30);
    for (std::size_t chunk : {1, 2, 3, 5, 8, 13}) {
        INFO("chunk " << chunk);
        TinyStream tiny(sample, chunk);
        CHECK(tokens(tiny, id) == expected);
    }
}

TEST_CASE("shared corpus: a moving window gives the same tokens for every file", "[streaming][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    for (const auto& f : test::sharedRibFiles()) {
        SourceManager sm;
        auto id = sm.open(f);
        REQUIRE(id);
        std::string all(*sm.contents(*id));
        if (all.size() > 300000) continue;   // the big files are covered by the gzip test below
        INFO(f.string());
        auto whole = sm.stream(*id);
        TinyStream tiny(all, 61);
        CHECK(tokens(tiny, *id) == tokens(*whole, *id));
    }
}

TEST_CASE("a big gzip input parses exactly as its plain text", "[streaming]") {
    // ~6 MB: several refills of the 1 MiB decoded window, with requests straddling them.
    std::string text = "Declare \"names\" \"uniform string[2]\"\n";
    for (int i = 0; text.size() < (6u << 20); ++i) {
        text += "AttributeBegin\nConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 " + std::to_string(i) + " 2.5 -3 1]\n";
        text += "Surface \"plastic\" \"Kd\" [0." + std::to_string(i % 10) + "] \"names\" [\"a\\tb\" \"" +
                std::string(static_cast<std::size_t>(i % 300), 'x') + "\"]\n";
        text += "PointsPolygons [3 3] [0 1 2 2 1 3] \"P\" [";
        for (int k = 0; k < 12; ++k) text += std::to_string(k * 0.25 + i) + " ";
        text += "]\nAttributeEnd # " + std::to_string(i) + "\n";
    }
    auto plain = test::parseText(text);
    auto zipped = test::parseText(gzip(text));
    CHECK(plain.diags.empty());
    CHECK(zipped.diags.empty());
    REQUIRE(plain.lines.size() > 10000);
    CHECK(zipped.lines == plain.lines);
}
