// SPDX-License-Identifier: Apache-2.0
// Helpers for the writer tests: parse bytes to a transcript, convert, format.
#pragma once

#include <string>
#include <string_view>

#include "recording_handler.hpp"
#include "rib/diagnostics.hpp"
#include "rib/document.hpp"
#include "rib/parser.hpp"
#include "rib/source.hpp"
#include "rib/write/byte_sink.hpp"
#include "rib/write/format.hpp"
#include "rib/write/writer.hpp"

namespace rib::test {

struct Transcript {
    std::string text;          ///< requests and comments, one line each
    std::size_t errors = 0;
    std::string firstError;    ///< for failure messages
};

/// The request stream (with comments) of in-memory RIB bytes (ASCII, binary or gzip).
inline Transcript transcribe(std::string_view bytes, bool comments = true) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sm);
    FileId id = sm.addMemory("mem.rib", std::string(bytes));
    RecordingHandler rec(RecordingOptions{comments, false});
    parse(sm, id, rec, diags);
    Transcript t{rec.text(), diags.errorCount(), {}};
    for (const auto& d : sink.diagnostics)
        if (d.severity >= Severity::Error) {
            t.firstError = d.message;
            break;
        }
    return t;
}

/// Converts in-memory RIB through parse() and an encoder (with the lossless number choice).
/// `keepSpellings`: the reader hands over each number's spelling, as in ribconv; without
/// them the encoders read the numbers' text again (and must choose the same).
inline std::string convert(std::string_view bytes, bool binary, std::size_t* errors = nullptr,
                           bool keepSpellings = true) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sm);
    FileId id = sm.addMemory("mem.rib", std::string(bytes));
    SourceText text(sm);
    std::string out;
    StringSink os(out);
    AsciiEncoder ascii(os);
    BinaryEncoder bin(os);
    Encoder& enc = binary ? static_cast<Encoder&>(bin) : static_cast<Encoder&>(ascii);
    enc.setSourceText(&text);
    Writer w(enc);
    ParseOptions options;
    options.keepNumberSpellings = keepSpellings;
    parse(sm, id, w, diags, options);
    enc.finish();
    if (errors) *errors = diags.errorCount();
    return out;
}

/// ribfmt on in-memory bytes (streamed, as ribfmt does); `hasErrors` tells whether the
/// document had syntax errors.
inline std::string format(std::string_view bytes, const FormatStyle& style, bool* hasErrors = nullptr,
                          std::span<const LineRange> lines = {}) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sm);
    FileId id = sm.addMemory("mem.rib", std::string(bytes));
    DocumentReader reader(sm, id, diags);
    std::string out;
    StringSink os(out);
    FormatRun run;
    run.lines = lines;
    FormatResult r = formatStream(reader, &os, style, run);
    if (hasErrors) *hasErrors = r.hasErrors;
    return out;
}

/// The same through the whole Document (parseDocument + formatDocument).
inline std::string formatWhole(std::string_view bytes, const FormatStyle& style, bool* hasErrors = nullptr,
                               std::span<const LineRange> lines = {}) {
    SourceManager sm;
    CollectingSink sink;
    DiagnosticEngine diags(sink, sm);
    FileId id = sm.addMemory("mem.rib", std::string(bytes));
    std::string_view source = *sm.contents(id);
    Document doc = parseDocument(sm, id, diags);
    if (hasErrors) *hasErrors = doc.hasErrors;
    return formatDocument(doc, style, lines, source);
}

}  // namespace rib::test
