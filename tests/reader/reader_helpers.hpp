// SPDX-License-Identifier: Apache-2.0
// Helpers for the reader tests: parse bytes to a transcript plus the diagnostics.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "recording_handler.hpp"
#include "rib/diagnostics.hpp"
#include "rib/lexer.hpp"
#include "rib/parser.hpp"

namespace rib::test {

struct Parsed {
    std::vector<std::string> lines;
    std::vector<Diagnostic> diags;
    bool ok = false;

    /// "code line:col" (or "code @offset") of every diagnostic, e.g. "unknown-request 3:1".
    std::vector<std::string> where() const {
        std::vector<std::string> out;
        for (const auto& d : diags) {
            std::string s(diagInfo(d.code).id);
            if (d.range.isBinary()) s += " @" + std::to_string(d.range.begin);
            else s += " " + std::to_string(d.range.line) + ":" + std::to_string(d.range.column);
            out.push_back(s);
        }
        return out;
    }
};

inline Parsed parseText(const std::string& bytes, ParseOptions options = {}, RecordingOptions rec = {}) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    FileId id = sm.addMemory("test.rib", bytes);
    RecordingHandler h(rec);
    Parsed p;
    p.ok = parse(sm, id, h, de, options);
    p.lines = h.lines;
    p.diags = sink.diagnostics;
    return p;
}

/// A directory of its own under the system's temporary directory, removed at the end.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() /
               ("librib_reader_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    static int& counter() {
        static int c = 0;
        return c;
    }
    void write(const std::string& name, const std::string& text) const {
        std::filesystem::create_directories((path / name).parent_path());
        std::ofstream(path / name, std::ios::binary) << text;
    }
};

/// Parses `file` following archives, as a renderer started in `cwd` (default: the file's
/// directory) would, recording inputs as well as calls.
inline Parsed parseFollowingArchives(const std::filesystem::path& file, ParseOptions o = {},
                                     const std::filesystem::path& cwd = {}) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine de(sink, sm);
    o.followArchives = true;
    o.search.currentDirectory = cwd.empty() ? file.parent_path() : cwd;
    RecordingOptions rec;
    rec.inputs = true;
    RecordingHandler h(rec);
    Parsed p;
    auto id = sm.open(file);
    REQUIRE(id);
    p.ok = parse(sm, *id, h, de, o);
    p.lines = h.lines;
    p.diags = sink.diagnostics;
    return p;
}

inline std::vector<std::string> linesOf(std::initializer_list<const char*> l) { return {l.begin(), l.end()}; }

/// Every token of `bytes`, as "kind:text" (text = source bytes; for binary tokens a
/// decoded spelling).
inline std::vector<Token> lexAll(const std::string& bytes, LexOptions options = {}) {
    SourceManager sm;
    FileId id = sm.addMemory("lex.rib", bytes);
    auto s = sm.stream(id);
    Lexer lx(*s, id, options);
    std::vector<Token> out;
    for (;;) {
        const Token& t = lx.next();
        out.push_back(t);
        if (t.kind == TokenKind::End) break;
    }
    return out;
}

}  // namespace rib::test
