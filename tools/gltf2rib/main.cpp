// SPDX-License-Identifier: Apache-2.0
// gltf2rib: converts a glTF 2.0 asset (.gltf or .glb) to RIB. See docs/import.md.
#include "rib/import/gltf.hpp"
#include "rib/tools/import_tool.hpp"

int main(int argc, char** argv) {
    CLI::App app{"gltf2rib: convert a glTF 2.0 asset (.gltf or .glb) to RIB.\n"
                 "Diagnostics go to stderr as file:line:col: severity: message [id].\n"
                 "Exit status: 0 converted, 1 errors in the input (what could be converted is written),\n"
                 "2 usage or I/O error.",
                 "gltf2rib"};
    rib::tools::ImportToolOptions o;
    int scene = -1, camera = -1;
    rib::tools::addImportOptions(app, o, "glTF file (.gltf or .glb), or - for standard input",
                                 "image height (default: from the camera's aspect ratio)");
    app.add_option("--scene", scene, "convert only scene N (default: every scene, one frame each)");
    app.add_option("--camera", camera, "use camera N (default: the first camera in the scene, else one framing the scene)");
    if (int rc = rib::tools::parseImportCommandLine(app, argc, argv); rc >= 0) return rc;

    return rib::tools::runImportTool(
        "gltf2rib", o,
        [&](rib::FileId file, const std::filesystem::path& dir, rib::RequestHandler& out, rib::SourceManager& sources,
            rib::DiagnosticEngine& diags, rib::import::ImportStats& stats) {
            rib::import::GltfOptions opt;
            opt.scene = scene;
            opt.camera = camera;
            opt.target = o.shadingTarget();
            opt.image = o.image();
            opt.defaultLights = !o.noLights;
            opt.stats = &stats;
            return rib::import::importGltf(file, dir, out, sources, diags, opt);
        });
}
