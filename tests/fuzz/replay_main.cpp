// SPDX-License-Identifier: Apache-2.0
// Replays fuzz inputs (files, or every file of the directories given) through
// LLVMFuzzerTestOneInput, so the seed corpus runs as an ordinary test under g++.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
    std::vector<std::filesystem::path> inputs;
    // --whole: each input as it is, without its prefixes (coverage of a corpus as it is).
    bool prefixes = true;
    for (int i = 1; i < argc; ++i) {
        if (std::string_view(argv[i]) == "--whole") {
            prefixes = false;
            continue;
        }
        std::filesystem::path p(argv[i]);
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec)) {
            for (const auto& e : std::filesystem::recursive_directory_iterator(p))
                if (e.is_regular_file()) inputs.push_back(e.path());
        } else {
            inputs.push_back(p);
        }
    }
    if (inputs.empty()) {
        std::fprintf(stderr, "usage: %s [--whole] <input file or directory>...\n", argv[0]);
        return 2;
    }
    for (const auto& p : inputs) {
        std::FILE* f = std::fopen(p.c_str(), "rb");
        if (!f) {
            std::fprintf(stderr, "cannot read %s\n", p.c_str());
            return 2;
        }
        std::string bytes;
        char buf[65536];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.append(buf, n);
        std::fclose(f);
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        // Every prefix too: truncation is where decoders break.
        for (std::size_t n = 0; prefixes && n < bytes.size() && bytes.size() <= 4096; ++n)
            LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), n);
    }
    std::printf("replayed %zu inputs\n", inputs.size());
    return 0;
}
