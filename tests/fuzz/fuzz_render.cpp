// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the renderer's scene builder (ribrender) on parsed input, and a render
// of each of the first frames into a tiny image (at most 8 x 8 pixels, one sample, one
// thread, coarse tessellation), so the time goes to building, not to pixels.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "rib/diagnostics.hpp"
#include "rib/parser.hpp"
#include "rib/render/render.hpp"
#include "rib/render/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    rib::SourceManager sm;
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sm);
    const rib::FileId id = sm.addMemory("fuzz.rib", rib::fuzz::bytesOf(data, size));
    rib::render::BuildOptions build;
    build.tessellationTolerance = 2;   // raster pixels: a coarse mesh, as for a thumbnail
    rib::render::SceneBuilder builder(diags, build);
    rib::render::RenderOptions options;
    options.samples = 1;
    options.threads = 1;
    int frames = 0;
    builder.setSceneCallback([&](rib::render::Scene&& scene) {
        if (++frames > 2) return;
        scene.camera.xres = std::clamp(scene.camera.xres, 1, 8);
        scene.camera.yres = std::clamp(scene.camera.yres, 1, 8);
        const rib::render::Image image = rib::render::render(scene, options);
        (void)image;
    });
    rib::ParseOptions parse;
    parse.maxRequestBytes = 1u << 20;
    rib::parse(sm, id, builder, diags, parse);
    builder.finish();
    return 0;
}
