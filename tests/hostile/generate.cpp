// SPDX-License-Identifier: Apache-2.0
// Writes the big hostile inputs (too large to commit) into a directory: each is a few lines
// of code here and megabytes on disk. Usage: hostile_generate <dir>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <zlib.h>

namespace fs = std::filesystem;

namespace {

bool write(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
    return static_cast<bool>(out);
}

bool writeGzip(const fs::path& p, const std::string& text) {
    gzFile out = gzopen(p.c_str(), "wb");
    if (!out) return false;
    const bool ok = gzwrite(out, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size());
    return gzclose(out) == Z_OK && ok;
}

std::string repeat(const std::string& s, std::size_t n) {
    std::string r;
    r.reserve(s.size() * n);
    for (std::size_t i = 0; i < n; ++i) r += s;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: hostile_generate <dir>\n";
        return 2;
    }
    const fs::path dir = argv[1];
    std::error_code ec;
    fs::create_directories(dir / "fanout", ec);
    constexpr std::size_t kMillion = 1000000;
    bool ok = true;
    // 10^6 nested blocks, closed: each request used to scan every open block.
    ok &= write(dir / "gen_nested_attributes_1e6.rib", "WorldBegin\n" + repeat("AttributeBegin\n", kMillion) +
                                                           "Sphere 1 -1 1 360\n" + repeat("AttributeEnd\n", kMillion) +
                                                           "WorldEnd\n");
    // 10^6 TransformBegin left open at the end of input.
    ok &= write(dir / "gen_nested_transforms_unclosed_1e6.rib", "WorldBegin\n" + repeat("TransformBegin\n", kMillion));
    // One 10 MB mesh line with a bad token at its end: every diagnostic used to copy the line.
    {
        std::string line = "WorldBegin\nPointsPolygons [3] [0 1 2] \"P\" [";
        while (line.size() < 10 * kMillion) line += "0.25 0.5 0.75 ";
        line += "oops]\nPolygon \"P\" [0 0 0 1 0 0 0 1 0] \"Cs\" [";
        line += repeat("1 ", kMillion / 2) + "x]\nWorldEnd\n";
        ok &= write(dir / "gen_long_line_10mb.rib", line);
    }
    // 2 x 200000 parameters on one request each: duplicates used to be found pairwise.
    {
        std::string params;
        for (int i = 0; i < 200000; ++i) params += " \"float k" + std::to_string(i) + "\" 1";
        ok &= write(dir / "gen_many_parameters.rib", "WorldBegin\nSurface \"plastic\"" + params + " \"float k7\" 2\n" +
                                                         "Sphere 1 -1 1 360" + params + "\nWorldEnd\n");
    }
    // Archive fan-out: each of 40 files reads the next twice (2^40 reads if only depth is bounded).
    for (int i = 0; i < 40; ++i) {
        const std::string next = "f" + std::to_string(i + 1) + ".rib";
        ok &= write(dir / "fanout" / ("f" + std::to_string(i) + ".rib"),
                    "ReadArchive \"" + next + "\"\nReadArchive \"" + next + "\"\n");
    }
    ok &= write(dir / "fanout" / "f40.rib", "Sphere 1 -1 1 360\n");
    ok &= write(dir / "gen_archive_fanout.rib", "WorldBegin\nReadArchive \"fanout/f0.rib\"\nWorldEnd\n");
    // 70 gzip archives, each reading the next (deeper than the archive depth budget, 64): a
    // gzip stream's size is unknown, and each used to reserve a 64 MiB window, 4 GiB together.
    fs::create_directories(dir / "gzchain", ec);
    for (int i = 0; i < 70; ++i)
        ok &= writeGzip(dir / "gzchain" / ("g" + std::to_string(i) + ".rib.gz"),
                        "AttributeBegin\nReadArchive \"g" + std::to_string(i + 1) + ".rib.gz\"\nAttributeEnd\n");
    ok &= writeGzip(dir / "gzchain" / "g70.rib.gz", "Sphere 1 -1 1 360\n");
    ok &= write(dir / "gen_gzip_archive_chain.rib", "WorldBegin\nReadArchive \"gzchain/g0.rib.gz\"\nWorldEnd\n");
    if (!ok) {
        std::cerr << "hostile_generate: cannot write into " << dir.string() << "\n";
        return 2;
    }
    return 0;
}
