// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the lossless document and the formatter (ribfmt). For every input the
// streamed and the whole-document formatter must agree; for an input that parses without
// error, format(x) must parse to the same calls as x, and format(format(x)) == format(x).
// The first byte picks the style (narrow width, normalised numbers, no grouping).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "write_test_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string x = rib::fuzz::bytesOf(data, size);
    rib::FormatStyle style;
    const std::uint8_t pick = size > 0 ? data[0] : 0;
    if (pick & 1) style.width = 24;
    if (pick & 2) style.normaliseNumbers = true;
    if (pick & 4) style.groupArrays = false;
    if (pick & 8) style.maxBlankLines = 0;

    bool streamedErrors = false, wholeErrors = false;
    const std::string once = rib::test::format(x, style, &streamedErrors);
    const std::string whole = rib::test::formatWhole(x, style, &wholeErrors);
    rib::fuzz::require(streamedErrors == wholeErrors, "formatStream and formatDocument see the same syntax errors");
    if (streamedErrors) return 0;
    rib::fuzz::require(once == whole, "formatStream(x) == formatDocument(x)", whole, once);

    const rib::test::Transcript before = rib::test::transcribe(x, false);
    if (before.errors > 0) return 0;
    const rib::test::Transcript after = rib::test::transcribe(once, false);
    rib::fuzz::require(after.errors == 0, "format(x) parses without error", x, once);
    rib::fuzz::require(after.text == before.text, "format(x) parses to the same calls as x", before.text, after.text);
    bool againErrors = false;
    const std::string twice = rib::test::format(once, style, &againErrors);
    rib::fuzz::require(!againErrors && twice == once, "format(format(x)) == format(x)", once, twice);
    return 0;
}
