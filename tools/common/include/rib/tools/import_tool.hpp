// SPDX-License-Identifier: Apache-2.0
// What gltf2rib and obj2rib share: the output options and sink chain (ASCII/binary encoder,
// gzip, -o through a temporary file and rename, standard output), the diagnostics setup,
// standard input, the exit status and the --stats line. Header-only: only those two tools
// include it (they link librib::import and librib::write; librib::tool_common does not).
#pragma once

// CLI11's inline string helpers trip GCC 12's -Wnull-dereference (a false positive in
// std::string's move); the warning is silenced for that header only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "rib/diagnostics.hpp"
#include "rib/handler.hpp"
#include "rib/import/common.hpp"
#include "rib/source.hpp"
#include "rib/tools/common.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/writer.hpp"

namespace rib::tools {

/// Counts the requests passing through, so a failed import that emitted nothing leaves an
/// existing output file untouched.
class CountingFilter final : public Filter {
public:
    using Filter::Filter;
    void request(const Call& c) override {
        ++count;
        Filter::request(c);
    }
    std::size_t count = 0;
};

/// The sink chain for one output: file (atomic) or stdout, optionally gzip, then the encoder.
/// The encoder hands its buffer to the file in chunks (it never holds more than about a
/// MiB plus the request being written).
class RibOutput {
public:
    /// `path` "-" or empty = standard output.
    RibOutput(const std::string& path, bool binary, bool gzip) {
        if (path.empty() || path == "-") {
            m_base = std::make_unique<FdSink>(1, "<stdout>");
        } else {
            auto file = std::make_unique<AtomicFileSink>(path);
            m_file = file.get();
            m_base = std::move(file);
        }
        ByteSink* sink = m_base.get();
        if (gzip) {
            m_gzip = std::make_unique<GzipSink>(*m_base);
            sink = m_gzip.get();
        }
        if (binary) m_encoder = std::make_unique<BinaryEncoder>(*sink);
        else m_encoder = std::make_unique<AsciiEncoder>(*sink);
        m_writer = std::make_unique<Writer>(*m_encoder);
    }
    RequestHandler& handler() { return *m_writer; }

    /// Completes the file (or abandons it when `keep` is false). Returns false and prints
    /// the cause on an I/O error.
    bool finish(bool keep, const std::string& tool) {
        if (!keep) {
            if (m_file) m_file->abandon();
            return true;
        }
        bool ok = m_encoder->finish();
        if (m_gzip) ok = m_gzip->close() && ok;
        ok = m_base->close() && ok;
        if (!ok) {
            const std::string& why = !m_base->error().empty() ? m_base->error()
                                     : m_gzip && !m_gzip->error().empty() ? m_gzip->error()
                                                                          : m_encoder->sink().error();
            std::cerr << tool << ": error: cannot write output: " << why << "\n";
        }
        return ok;
    }

private:
    std::unique_ptr<ByteSink> m_base;
    AtomicFileSink* m_file = nullptr;
    std::unique_ptr<GzipSink> m_gzip;
    std::unique_ptr<Encoder> m_encoder;
    std::unique_ptr<Writer> m_writer;
};

inline void printStats(std::ostream& os, const import::ImportStats& s) {
    os << "vertices " << s.vertices << " faces " << s.faces << " curves " << s.curves << " points " << s.points
       << " objects " << s.objects << " instances " << s.instances << " lights " << s.lights << " primitives "
       << s.primitives << "\n";
}

/// The options both importers' command lines have.
struct ImportToolOptions {
    std::string input, output = "-", target = "standard", display;
    bool binary = false, gzip = false, stats = false, noLights = false, noColor = false;
    int width = 640, height = 0;

    import::ShadingTarget shadingTarget() const {
        return target == "prman" ? import::ShadingTarget::Prman : import::ShadingTarget::Standard;
    }
    import::ImageOptions image() const {
        import::ImageOptions o;
        o.width = width;
        o.height = height;
        o.display = display;
        return o;
    }
};

/// `what`: the input's description in --help; `heightHelp`: how the default height is found.
inline void addImportOptions(CLI::App& app, ImportToolOptions& o, const std::string& what, const std::string& heightHelp) {
    app.add_option("input", o.input, what)->required();
    app.add_option("-o,--output", o.output, "output RIB file (written to a temporary file, then renamed); - = stdout");
    app.add_flag("--binary", o.binary, "write binary RIB");
    app.add_flag("--gzip", o.gzip, "gzip the output");
    app.add_option("--target", o.target, "shading vocabulary: standard (Surface plastic/paintedplastic/metal) or prman (PxrSurface)")
        ->check(CLI::IsMember({"standard", "prman"}));
    app.add_option("--width", o.width, "image width in pixels (Format)")->check(CLI::PositiveNumber);
    app.add_option("--height", o.height, heightHelp)->check(CLI::NonNegativeNumber);
    app.add_option("--display", o.display, "add Display \"NAME\" \"file\" \"rgba\"");
    app.add_flag("--no-default-lights", o.noLights, "do not add the headlight and ambient light used when the file has no lights");
    app.add_flag("--stats", o.stats, "print what was converted to stderr");
    app.add_flag("--no-color", o.noColor, "no colours in diagnostics");
}

/// Parses the command line; returns the exit status to end with, or -1 to go on.
inline int parseImportCommandLine(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int rc = app.exit(e);
        return rc == 0 ? 0 : toInt(ExitCode::UsageOrIo);
    }
    return -1;
}

/// Runs one import into the output: `file` is the input's id in `sources` (the named file,
/// or standard input for "-"), `baseDir` where its external files resolve.
using ImportFn = std::function<bool(FileId file, const std::filesystem::path& baseDir, RequestHandler& out,
                                    SourceManager& sources, DiagnosticEngine& diags, import::ImportStats& stats)>;

/// Diagnostics to stderr, the output chain, the input; returns the exit status (0 converted,
/// 1 errors in the input, 2 usage or I/O error).
inline int runImportTool(const std::string& tool, const ImportToolOptions& o, const ImportFn& import) {
    SourceManager sources;
    TextSinkOptions textOptions;
    textOptions.color = !o.noColor && isatty(2);
    TextSink sink(std::cerr, sources, textOptions);
    DiagnosticEngine diags(sink, sources);

    std::optional<FileId> id;
    std::filesystem::path baseDir;
    if (o.input == "-") {
        id = sources.openStdin();
        baseDir = std::filesystem::current_path();
    } else {
        OpenError err;
        id = sources.open(o.input, &err);
        if (!id) {
            std::cerr << tool << ": error: " << err.message << "\n";
            return toInt(ExitCode::UsageOrIo);
        }
        baseDir = std::filesystem::path(o.input).parent_path();
    }
    import::ImportStats st;
    RibOutput out(o.output, o.binary, o.gzip);
    CountingFilter counter(out.handler());
    bool ok = import(*id, baseDir, counter, sources, diags, st);
    if (!out.finish(counter.count > 0, tool)) return toInt(ExitCode::UsageOrIo);
    if (o.stats) printStats(std::cerr, st);
    return toInt(ok && diags.errorCount() == 0 ? ExitCode::Ok : ExitCode::Findings);
}

}  // namespace rib::tools
