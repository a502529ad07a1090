// SPDX-License-Identifier: Apache-2.0
// ribconv: converts RIB between ASCII, binary and gzip losslessly (catrib's interface).
// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string helpers.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rib/diagnostics.hpp"
#include "rib/parser.hpp"
#include "rib/source.hpp"
#include "rib/tools/archive_options.hpp"
#include "rib/tools/common.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/split.hpp"
#include "rib/write/writer.hpp"

namespace {

using rib::tools::ExitCode;
const int kExitOk = rib::tools::toInt(ExitCode::Ok);
const int kExitFindings = rib::tools::toInt(ExitCode::Findings);
const int kExitUsage = rib::tools::toInt(ExitCode::UsageOrIo);

const char* kFooter = R"(Exit status:
  0  converted without problems
  1  the input had errors: they are reported on stderr; the readable requests were
     converted to standard output or --split-frames files, but an -o file is not
     replaced by a partial result
  2  usage error, or an input/output error (nothing is replaced)

Examples:
  ribconv --binary -o scene.ribb scene.rib      compact binary for the farm
  ribconv scene.ribb | less                     binary (or gzip) back to readable ASCII
  ribconv --binary --gzip --level 9 - < a.rib > a.rib.gz
  ribconv --split-frames frames/ shot.rib       frames/shot.0001.rib, frames/shot.0002.rib ...)";

/// A sink for a file or stdout, optionally gzip-compressed.
struct Output {
    std::unique_ptr<rib::ByteSink> base;
    std::unique_ptr<rib::ByteSink> gzip;
    rib::ByteSink& sink() { return gzip ? *gzip : *base; }
};

std::unique_ptr<rib::ByteSink> openFile(const std::filesystem::path& path, bool gzip, int level) {
    auto file = std::make_unique<rib::AtomicFileSink>(path);
    if (!gzip) return file;
    return std::make_unique<rib::GzipSink>(std::unique_ptr<rib::ByteSink>(std::move(file)), level);
}

std::string frameStem(const std::string& input) {
    if (input.empty() || input == "-") return "frame";
    std::filesystem::path p(input);
    std::string name = p.filename().string();
    for (const char* ext : {".gz", ".ribz", ".ribb", ".rib"}) {
        std::string e(ext);
        if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
            name.resize(name.size() - e.size());
    }
    return name.empty() ? "frame" : name;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Convert RIB between ASCII, binary and gzip without losing anything.\n"
                 "Reads IN (or standard input) and writes standard output unless -o is given.",
                 "ribconv"};
    app.footer(kFooter);
    bool ascii = false, binary = false, gzip = false, inlineArchives = false, rawBackslashes = false;
    bool floatsOnly = false, unsignedInts = false;
    int level = -1;
    unsigned indent = 2;
    std::string output, splitDir, input = "-";
    std::vector<std::string> archivePaths;
    rib::tools::ArchiveCliOptions archiveOptions;
    auto* asciiOpt = app.add_flag("--ascii", ascii, "write canonical ASCII RIB (the default)");
    auto* binaryOpt = app.add_flag("--binary", binary, "write portable binary RIB");
    asciiOpt->excludes(binaryOpt);
    auto* gzipOpt = app.add_flag("--gzip", gzip, "gzip-compress the output");
    app.add_option("--level", level, "gzip level 0-9 (default 6)")->check(CLI::Range(0, 9))->needs(gzipOpt);
    app.add_option("-o,--output", output, "output file (written to a temporary file, then renamed)");
    app.add_flag("--inline-archives", inlineArchives, "replace ReadArchive by the archive's requests");
    app.add_option("-I,--archive-path", archivePaths, "extra directory searched for archives (repeatable)")
        ->type_name("DIR")
        ->allow_extra_args(false);
    archiveOptions.add(app);
    app.add_option("--split-frames", splitDir,
                   "write one self-contained file per frame into DIR (global options repeated)")
        ->type_name("DIR");
    app.add_flag("--no-integer-floats", floatsOnly,
                 "binary: write every float as 0244/0310, never as a compact integer");
    std::uint32_t maxDepth = rib::kDefaultMaxBlockDepth;
    app.add_option("--max-depth", maxDepth, "nesting budget: stop at a Begin this many blocks deep (default " +
                                                std::to_string(rib::kDefaultMaxBlockDepth) + ")")
        ->check(CLI::Range(1u, 100000000u));
    app.add_option("--indent", indent, "ASCII: spaces per block level (default 2)")->check(CLI::Range(0, 16));
    app.add_flag("--raw-backslashes", rawBackslashes,
                 "keep backslashes in ASCII strings verbatim (Windows paths, as Aqsis does)");
    app.add_flag("--unsigned-binary-integers", unsignedInts,
                 "read 1-3 byte binary integers as unsigned, as Aqsis 1.8 writes and reads them");
    app.add_option("input", input, "input RIB file, or - for standard input")->type_name("IN|-");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int rc = app.exit(e);
        return rc == 0 ? kExitOk : kExitUsage;
    }
    if (!output.empty() && !splitDir.empty()) {
        std::cerr << "ribconv: error: -o and --split-frames exclude each other\n";
        return kExitUsage;
    }

    rib::SourceManager sources;
    rib::TextSink textSink(std::cerr, sources, rib::TextSinkOptions{static_cast<bool>(::isatty(2)), true});
    rib::DiagnosticEngine diags(textSink, sources);
    rib::FileId file;
    if (input == "-") {
        file = sources.openStdin();   // streamed: the request being written stays resident
    } else {
        rib::OpenError err;
        std::optional<rib::FileId> id = sources.open(input, &err);
        if (!id) {
            std::cerr << "ribconv: error: " << err.message << "\n";
            return kExitUsage;
        }
        file = *id;
    }

    rib::ParseOptions options;
    options.followArchives = inlineArchives;
    options.maxBlockDepth = maxDepth;
    options.rawBackslashes = rawBackslashes;
    options.unsignedBinaryIntegers = unsignedInts;
    options.keepNumberSpellings = true;   // the encoders' float-or-double choice without re-reading
    for (const auto& p : archivePaths) options.search.extraPaths.emplace_back(p);
    options.archiveBudget = archiveOptions.budget;
    if (std::string error; !archiveOptions.apply(options.search, error)) {
        std::cerr << "ribconv: error: " << error << "\n";
        return kExitUsage;
    }

    rib::SourceText text(sources);
    Output out;
    std::string discard;
    rib::StringSink discardSink(discard);
    std::unique_ptr<rib::Encoder> encoder;
    auto makeEncoder = [&](rib::ByteSink& sink) -> std::unique_ptr<rib::Encoder> {
        std::unique_ptr<rib::Encoder> e;
        if (binary)
            e = std::make_unique<rib::BinaryEncoder>(sink, rib::BinaryStyle{!floatsOnly});
        else
            e = std::make_unique<rib::AsciiEncoder>(sink, rib::AsciiStyle{indent});
        e->setSourceText(&text);
        e->setDiagnostics(&diags);
        return e;
    };

    if (!splitDir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(splitDir, ec);
        if (ec) {
            std::cerr << "ribconv: error: cannot create directory '" << splitDir << "': " << ec.message() << "\n";
            return kExitUsage;
        }
        const std::string stem = frameStem(input);
        std::map<std::string, int> used;
        auto prototype = makeEncoder(discardSink);
        rib::FrameSplitter splitter(*prototype, [&](std::int32_t frame, std::size_t, std::string*) {
            char num[32];
            std::snprintf(num, sizeof num, "%04d", static_cast<int>(frame));
            std::string name = stem + "." + num;
            int n = used[name]++;
            if (n > 0) name += "_" + std::to_string(n + 1);   // repeated frame numbers
            name += gzip ? ".rib.gz" : ".rib";
            return openFile(std::filesystem::path(splitDir) / name, gzip, level);
        });
        rib::parse(sources, file, splitter, diags, options);
        bool ok = splitter.finish();
        if (!ok) {
            std::cerr << "ribconv: error: " << splitter.error() << "\n";
            return kExitUsage;
        }
        if (splitter.framesWritten() == 0 && diags.errorCount() == 0) {
            std::cerr << "ribconv: error: the input has no FrameBegin/FrameEnd block to split\n";
            return kExitUsage;
        }
        return diags.errorCount() ? kExitFindings : kExitOk;
    }

    if (output.empty())
        out.base = std::make_unique<rib::FdSink>(1, "standard output");
    else
        out.base = std::make_unique<rib::AtomicFileSink>(output);
    if (gzip) out.gzip = std::make_unique<rib::GzipSink>(*out.base, level);
    encoder = makeEncoder(out.sink());
    rib::Writer writer(*encoder);
    rib::parse(sources, file, writer, diags, options);
    if (!output.empty() && diags.errorCount() > 0) {
        encoder->flush();
        static_cast<rib::AtomicFileSink&>(*out.base).abandon();
        std::cerr << "ribconv: '" << output << "' not written: the input has errors\n";
        return kExitFindings;
    }
    if (!encoder->finish()) {
        std::cerr << "ribconv: error: " << out.sink().error() << "\n";
        return kExitUsage;
    }
    if (out.gzip && !out.base->close()) {
        std::cerr << "ribconv: error: " << out.base->error() << "\n";
        return kExitUsage;
    }
    return diags.errorCount() ? kExitFindings : kExitOk;
}
