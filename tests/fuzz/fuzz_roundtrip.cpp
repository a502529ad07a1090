// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the ASCII <-> binary writers (ribconv). For an input that parses
// without error, its canonical ASCII and its binary encoding parse to the same calls as the
// input, and binary -> ASCII -> binary gives back the same bytes (writer.hpp's promise).
// The first byte picks whether the reader hands over number spellings, as ribconv does.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "write_test_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string x = rib::fuzz::bytesOf(data, size);
    const bool keepSpellings = size > 0 && (data[0] & 1);
    const rib::test::Transcript input = rib::test::transcribe(x, false);
    if (input.errors > 0) return 0;

    std::size_t asciiErrors = 0, binaryErrors = 0;
    const std::string ascii = rib::test::convert(x, false, &asciiErrors, keepSpellings);
    const std::string binary = rib::test::convert(x, true, &binaryErrors, keepSpellings);
    rib::fuzz::require(binaryErrors == 0, "binary writing reports no error on a clean input");
    const rib::test::Transcript fromBinary = rib::test::transcribe(binary, false);
    rib::fuzz::require(fromBinary.errors == 0, "the binary encoding parses without error", input.text, fromBinary.firstError);
    rib::fuzz::require(fromBinary.text == input.text, "binary(x) parses to the same calls as x", input.text, fromBinary.text);
    // ASCII cannot hold a NaN: the writer refuses it with an error, and the output is not a
    // faithful copy then.
    if (asciiErrors == 0) {
        const rib::test::Transcript fromAscii = rib::test::transcribe(ascii, false);
        rib::fuzz::require(fromAscii.errors == 0, "the ASCII encoding parses without error", input.text, fromAscii.firstError);
        rib::fuzz::require(fromAscii.text == input.text, "ascii(x) parses to the same calls as x", input.text, fromAscii.text);
        std::size_t errors = 0;
        const std::string binaryAgain = rib::test::convert(rib::test::convert(binary, false, &errors, keepSpellings), true,
                                                           &errors, keepSpellings);
        rib::fuzz::require(errors == 0 && binaryAgain == binary, "binary -> ASCII -> binary gives the same bytes");
    }
    return 0;
}
