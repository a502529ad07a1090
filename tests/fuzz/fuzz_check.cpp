// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: ribcheck's whole pipeline on arbitrary bytes: parse, inline
// suppressions, the validator and its end-of-input checks, every finding printed as text
// with its snippet (as ribcheck prints it). The first byte picks the profile.
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "fuzz_support.hpp"
#include "rib/check/validator.hpp"
#include "rib/diagnostics.hpp"
#include "rib/source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    rib::SourceManager sm;
    const rib::FileId id = sm.addMemory("fuzz.rib", rib::fuzz::bytesOf(data, size));
    std::ostringstream printed;
    rib::TextSink sink(printed, sm);
    rib::CheckOptions options;
    const int pick = size > 0 ? data[0] % 3 : 0;
    options.validator.profile = pick == 1 ? rib::Profile::RiSpec : pick == 2 ? rib::Profile::Prman : rib::Profile::Default;
    // No file system: archive references are names only (the archive target follows none).
    options.validator.checkReferences = false;
    rib::checkInput(sm, id, sink, options);
    return 0;
}
