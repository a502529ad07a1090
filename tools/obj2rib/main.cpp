// SPDX-License-Identifier: Apache-2.0
// obj2rib: converts a Wavefront OBJ model (with its MTL libraries) to RIB. See docs/import.md.
#include <iostream>

#include "rib/import/obj.hpp"
#include "rib/tools/import_tool.hpp"

int main(int argc, char** argv) {
    CLI::App app{"obj2rib: convert a Wavefront OBJ model (and its mtllib files) to RIB.\n"
                 "Diagnostics go to stderr as file:line:col: severity: message [id].\n"
                 "Exit status: 0 converted, 1 errors in the input (what could be converted is written),\n"
                 "2 usage or I/O error.",
                 "obj2rib"};
    rib::tools::ImportToolOptions o;
    bool subdiv = false, triangulate = false, noCamera = false;
    rib::tools::addImportOptions(app, o, "OBJ file, or - for standard input (mtllib then resolves in the current directory)",
                                 "image height (default: width * 3 / 4)");
    app.add_flag("--subdiv", subdiv, "write polygon meshes as SubdivisionMesh \"catmull-clark\"");
    app.add_flag("--triangulate-concave", triangulate,
                 "triangulate concave faces (default: write them as PointsGeneralPolygons)");
    app.add_flag("--no-camera", noCamera, "write no camera options (Format, Projection, ...), only the world block");
    if (int rc = rib::tools::parseImportCommandLine(app, argc, argv); rc >= 0) return rc;
    if (triangulate && !rib::import::objCanTriangulate()) {
        std::cerr << "obj2rib: error: --triangulate-concave needs librib built with rib_geom\n";
        return rib::tools::toInt(rib::tools::ExitCode::UsageOrIo);
    }

    return rib::tools::runImportTool(
        "obj2rib", o,
        [&](rib::FileId file, const std::filesystem::path& dir, rib::RequestHandler& out, rib::SourceManager& sources,
            rib::DiagnosticEngine& diags, rib::import::ImportStats& stats) {
            rib::import::ObjOptions opt;
            opt.subdivision = subdiv;
            opt.triangulateConcave = triangulate;
            opt.target = o.shadingTarget();
            opt.image = o.image();
            opt.camera = !noCamera;
            opt.defaultLights = !o.noLights;
            opt.stats = &stats;
            return rib::import::importObj(file, dir, out, sources, diags, opt);
        });
}
