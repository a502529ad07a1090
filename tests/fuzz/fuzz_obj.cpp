// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the OBJ importer (obj2rib) on arbitrary bytes, written as ASCII RIB;
// the output must parse without a syntax error. The first byte picks subdivision and
// concave-face triangulation. mtllib files resolve against a directory that does not exist.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "rib/import/obj.hpp"
#include "write_test_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    rib::SourceManager sm;
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sm);
    const rib::FileId id = sm.addMemory("fuzz.obj", rib::fuzz::bytesOf(data, size));
    std::string out;
    rib::StringSink os(out);
    rib::AsciiEncoder encoder(os);
    rib::Writer writer(encoder);
    rib::import::ObjOptions options;
    options.image.width = 32;
    const std::uint8_t pick = size > 0 ? data[0] : 0;
    options.subdivision = pick & 1;
    options.triangulateConcave = (pick & 2) && rib::import::objCanTriangulate();
    rib::import::importObj(id, "/nonexistent/librib-fuzz", writer, sm, diags, options);
    encoder.finish();
    const rib::test::Transcript emitted = rib::test::transcribe(out, false);
    rib::fuzz::require(emitted.errors == 0, "the importer's output parses without error", emitted.firstError, out);
    return 0;
}
