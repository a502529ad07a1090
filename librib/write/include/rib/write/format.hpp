// SPDX-License-Identifier: Apache-2.0
// The formatter behind ribfmt: a lossless Document -> canonical ASCII text.
//
// Entry points: formatStream() (ribfmt: reads a DocumentReader item by item and writes to a
// ByteSink as it goes, so memory is bounded by the largest request, not the file), and
// formatDocument() (a whole Document to a string). Both give the same bytes. The output depends only on the document's tokens, the
// comments' placement (own line or trailing) and where blank lines were, never on other
// whitespace, so formatting is idempotent by construction. Token spellings are kept
// (`1.0` stays `1.0`) unless FormatStyle::normaliseNumbers is set; binary input is printed
// with the document's ASCII spellings.
//
// Layout (docs/format.md): one request per line, indented by block depth; the whole
// request on one line when it fits `width` and holds no comment; otherwise the request name
// and the positional arguments that fit, then one parameter per continuation line; an
// array that does not fit opens a block (`[` at the end of the line, elements on lines
// indented one continuation step, `]` on its own line), its elements filled to the width in
// groups of the element arity when the type is known (point/normal/vector/colour by 3,
// `st` and other float[2] by 2, hpoint by 4, matrices as rows of 4).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "rib/document.hpp"
#include "rib/write/byte_sink.hpp"

namespace rib {

struct FormatStyle {
    std::uint32_t width = 100;              ///< preferred maximum line length
    std::uint32_t indent = 2;               ///< spaces per block level
    std::uint32_t continuationIndent = 4;   ///< extra spaces of continuation lines
    std::uint32_t maxBlankLines = 1;        ///< blank lines kept between requests
    bool normaliseNumbers = false;          ///< shortest exact spellings (`1.50` -> `1.5`)
    bool groupArrays = true;                ///< wrap arrays in groups of the element arity
    friend bool operator==(const FormatStyle&, const FormatStyle&) = default;
};

/// A 1-based inclusive range of source lines (ribfmt --lines A:B).
struct LineRange {
    std::uint32_t first = 1;
    std::uint32_t last = 0xFFFFFFFFu;
};

/// Formats the document. With `lines` non-empty, only the requests and comments that touch
/// one of the ranges are reformatted; everything else is copied from `source` (the bytes the
/// document was parsed from: SourceManager::contents) unchanged. Binary input has no lines,
/// so it is formatted whole. The document must have no syntax errors (Document::hasErrors);
/// for one that has, the result is unspecified but still contains every token.
std::string formatDocument(const Document& doc, const FormatStyle& style = {},
                           std::span<const LineRange> lines = {}, std::string_view source = {});

/// How formatStream() runs.
struct FormatRun {
    std::span<const LineRange> lines;   ///< as for formatDocument (the reader's source is used)
    /// Compare the output with the input bytes as both stream (FormatResult::changed).
    bool compare = false;
    /// With compare: at the first difference stop formatting and writing (the rest of the
    /// input is still read, for its diagnostics). For --check.
    bool stopAtChange = false;
};

struct FormatResult {
    bool hasErrors = false;     ///< syntax errors were reported: the output is not usable
    bool binary = false;        ///< the input had binary-encoded tokens
    bool changed = false;       ///< with FormatRun::compare: the output differs from the input
    bool writeFailed = false;   ///< the sink failed (its error() says why)
};

/// Formats the reader's items to `out` (may be null: compare only), in chunks of about
/// 1 MiB. Holds one request (and one output chunk) at a time. Does not close `out`.
FormatResult formatStream(DocumentReader& reader, ByteSink* out, const FormatStyle& style = {},
                          const FormatRun& run = {});

}  // namespace rib
