// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the glTF importer (gltf2rib) on arbitrary .gltf JSON or .glb bytes,
// written as ASCII RIB. The importer promises well-formed requests, so its output must
// parse without a syntax error. External files resolve against a directory that does not
// exist: only embedded (data: URI and GLB) buffers are read.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "rib/import/gltf.hpp"
#include "write_test_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    rib::SourceManager sm;
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sm);
    const rib::FileId id = sm.addMemory("fuzz.gltf", rib::fuzz::bytesOf(data, size));
    std::string out;
    rib::StringSink os(out);
    rib::AsciiEncoder encoder(os);
    rib::Writer writer(encoder);
    rib::import::GltfOptions options;
    options.image.width = 32;
    rib::import::importGltf(id, "/nonexistent/librib-fuzz", writer, sm, diags, options);
    encoder.finish();
    const rib::test::Transcript emitted = rib::test::transcribe(out, false);
    rib::fuzz::require(emitted.errors == 0, "the importer's output parses without error", emitted.firstError, out);
    return 0;
}
