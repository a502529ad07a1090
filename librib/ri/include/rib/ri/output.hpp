// SPDX-License-Identifier: Apache-2.0
// Writing RIB through the typed API (rib::api): an output (standard output, a file written to a temp
// file and renamed into place at close(), gzip, memory), the ASCII or binary encoder, and
// the validator as an optional filter before the writer.
//
//   std::string error;
//   auto out = rib::ri::RibOutput::open("scene.rib.gz", {.encoding = rib::ri::Encoding::Binary}, nullptr, &error);
//   out->WorldBegin();
//   out->Sphere(1, -1, 1, 360);
//   out->WorldEnd();
//   if (!out->close(&error)) ...
//
// With validation on, each request is judged (ribcheck's rules) before it is written and
// the findings go to the caller's sink. A request with an error finding is not written,
// unless it opens or closes a block (dropping one would unbalance the file the validator
// judged); the caller learns of every one through the findings.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "rib/api/emitter.hpp"
#include "rib/check/validator.hpp"
#include "rib/diagnostics.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/writer.hpp"

namespace rib::ri {

enum class Encoding : std::uint8_t { Ascii, Binary };

struct OutputOptions {
    Encoding encoding = Encoding::Ascii;
    bool gzip = false;            ///< open() turns it on for a name ending in ".gz"
    int gzipLevel = -1;           ///< zlib 0-9, -1 = zlib's default
    AsciiStyle ascii;             ///< indentation per block level
    BinaryStyle binary;
    bool validate = false;        ///< run the validator before the writer
    ValidatorOptions validator;
};

class RibOutput : public api::TypedRequests<RibOutput> {
public:
    /// Writes into `sink` (not owned; its close() is called by close()). `findings` receives
    /// the validator's diagnostics (may be null: they are only counted).
    explicit RibOutput(ByteSink& sink, OutputOptions options = {}, DiagnosticSink* findings = nullptr);
    /// "" or "-": standard output. Otherwise a file, written through a temporary file that
    /// close() renames over it; a name ending in ".gz" is gzip-compressed. nullptr and
    /// `error` set when the file cannot be created.
    static std::unique_ptr<RibOutput> open(const std::filesystem::path& path, OutputOptions options,
                                           DiagnosticSink* findings = nullptr, std::string* error = nullptr);
    ~RibOutput();   // an output never closed leaves the target untouched
    RibOutput(const RibOutput&) = delete;
    RibOutput& operator=(const RibOutput&) = delete;

    void emitRequest(RequestId id, std::span<const Value> args, api::Params params);
    void comment(std::string_view text, bool structure = false) { m_emitter.comment(text, structure); }
    /// Ends the validation (open blocks, unused declarations), flushes, completes the file
    /// (gzip trailer, rename into place). False and `error` set on an I/O failure. Idempotent.
    bool close(std::string* error = nullptr);
    /// Drops everything: a file being written is removed and its target left as it was.
    void abandon();

    api::Emitter& emitter() { return m_emitter; }
    /// Errors and warnings the validator reported so far (0 without validation).
    std::size_t errorCount() const { return m_engine.errorCount(); }
    std::size_t warningCount() const { return m_engine.warningCount(); }
    /// Requests not written because of an error finding.
    std::size_t droppedCount() const { return m_dropped; }
    /// The encoder, for writing Calls that need no validation straight through (conversion).
    Encoder& encoder() { return *m_encoder; }
    /// Requests passed to emitRequest() so far (written or held back).
    std::uint64_t requestCount() const { return m_requests; }
    /// Bytes written verbatim into the output, between requests (RiArchiveRecord "verbatim").
    void verbatim(std::string_view bytes) { m_encoder->raw(bytes); }
    /// The validator (null without validation): its graphics state knows the basis steps
    /// and ColorSamples that size values.
    const Validator* validator() const { return m_validator.get(); }

private:
    class Gate;
    struct NullSink final : DiagnosticSink {
        void report(const Diagnostic&) override {}
    };
    RibOutput(std::unique_ptr<ByteSink> owned, ByteSink& sink, OutputOptions options, DiagnosticSink* findings);

    std::unique_ptr<ByteSink> m_ownedSink;   // the file (or stdout) sink
    std::unique_ptr<ByteSink> m_gzip;        // over it, when compressing
    ByteSink* m_sink;
    AtomicFileSink* m_file = nullptr;        // m_ownedSink when it is a file
    std::unique_ptr<Encoder> m_encoder;
    Writer m_writer;
    NullSink m_nullSink;
    SourceManager m_sources;                 // empty: written requests have no source text
    DiagnosticEngine m_engine;
    std::unique_ptr<Gate> m_gate;
    std::unique_ptr<Validator> m_validator;
    api::Emitter m_emitter;
    std::size_t m_errorsBefore = 0;
    std::size_t m_dropped = 0;
    std::uint64_t m_requests = 0;
    bool m_closed = false;
    bool m_result = false;
    std::string m_error;
};

}  // namespace rib::ri
