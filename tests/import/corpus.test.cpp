// SPDX-License-Identifier: Apache-2.0
// Every glTF and OBJ file of the shared corpus converts; the valid ones without errors, with
// the vertex, face, line, point and instance counts an independent reader finds (tinygltf
// and tinyobjloader used directly), and - when librib::check is built - with zero validator
// errors; the invalid samples fail with their specific codes.
#include <catch2/catch.hpp>

#include <tiny_obj_loader.h>

#include <map>
#include <set>

#include "import_util.hpp"
#include "reference_gltf.hpp"
#if LIBRIB_TEST_HAVE_CHECK
#include "rib/check/validator.hpp"
#endif

namespace fs = std::filesystem;
using rib::DiagCode;

namespace {

// Importer -> (validator) -> recorder; validator findings collected separately.
template <class Import>
rib::test::ImportRun convertChecked(Import&& import, std::size_t& checkErrors, std::vector<std::string>& checkMessages) {
    return rib::test::runImport([&](rib::RequestHandler& rec, rib::SourceManager& s, rib::DiagnosticEngine& d,
                                    rib::import::ImportStats& st) {
#if LIBRIB_TEST_HAVE_CHECK
        rib::CollectingSink checkSink;
        rib::DiagnosticEngine checkDiags(checkSink, s);
        rib::Validator validator(rec, checkDiags);
        bool ok = import(validator, s, d, st);
        validator.finish();
        checkErrors = checkDiags.errorCount();
        for (const auto& x : checkSink.diagnostics)
            if (x.severity >= rib::Severity::Error) checkMessages.push_back(std::string(rib::diagInfo(x.code).id) + ": " + x.message);
        return ok;
#else
        checkErrors = 0;
        (void)checkMessages;
        return import(rec, s, d, st);
#endif
    });
}

struct GltfCounts {
    std::size_t vertices = 0, faces = 0, curves = 0, points = 0, instances = 0, objects = 0;
};

// What the RIB must contain, counted from tinygltf's model with the rules of the glTF spec:
// a mesh placed by several (unskinned) nodes is defined once and instanced per node.
GltfCounts expectedCounts(const tinygltf::Model& m) {
    GltfCounts c;
    std::map<int, int> uses;
    std::vector<int> inline_;
    for (const auto& u : rib::test::sceneNodes(m)) {
        const auto& n = m.nodes[static_cast<std::size_t>(u.node)];
        if (n.mesh < 0) continue;
        if (n.skin >= 0) inline_.push_back(n.mesh);
        else ++uses[n.mesh];
    }
    auto addMesh = [&](int mesh) {
        for (const auto& p : m.meshes[static_cast<std::size_t>(mesh)].primitives) {
            int mode = p.mode < 0 ? 4 : p.mode;
            std::size_t n = p.indices >= 0 ? m.accessors[static_cast<std::size_t>(p.indices)].count
                                           : m.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))].count;
            if (mode >= 4) {
                auto tris = rib::test::triangles(m, p);
                c.faces += tris.size();
                std::uint32_t mx = 0;
                for (const auto& t : tris) mx = std::max({mx, t[0], t[1], t[2]});
                c.vertices += tris.empty() ? 0 : mx + 1;
            } else if (mode == 0) {
                c.points += n;
            } else if (mode == 1) {
                c.curves += n / 2;
            } else {
                c.curves += n >= 2 ? 1 : 0;
            }
        }
    };
    for (const auto& [mesh, k] : uses) {
        addMesh(mesh);
        if (k > 1) {
            c.objects += m.meshes[static_cast<std::size_t>(mesh)].primitives.size();
            c.instances += static_cast<std::size_t>(k) * m.meshes[static_cast<std::size_t>(mesh)].primitives.size();
        }
    }
    for (int mesh : inline_) addMesh(mesh);
    return c;
}

// The invalid samples and what each must report.
const std::map<std::string, DiagCode> kInvalidGltf = {
    {"IndexOutOfRange.gltf", DiagCode::GltfIndexOutOfRange},
    {"AllIndicesOutOfRange.gltf", DiagCode::GltfIndexOutOfRange},
    {"RecursiveNodes.gltf", DiagCode::GltfNodeCycle},
    {"WrongJsonLength.glb", DiagCode::GltfLoadFailed},
};

}  // namespace

TEST_CASE("every shared-corpus glTF converts with the source's counts", "[import][gltf][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    auto files = rib::test::sharedCorpusFiles("gltf", {".gltf", ".glb"});
    REQUIRE(files.size() >= 40);
    for (const auto& f : files) {
        INFO(f.string());
        std::size_t checkErrors = 0;
        std::vector<std::string> checkMessages;
        auto r = convertChecked([&](rib::RequestHandler& h, rib::SourceManager& s, rib::DiagnosticEngine& d,
                                    rib::import::ImportStats& st) {
            rib::import::GltfOptions opt;
            opt.stats = &st;
            return rib::import::importGltf(f, h, s, d, opt);
        }, checkErrors, checkMessages);
        for (const auto& msg : checkMessages) UNSCOPED_INFO(msg);
        // Whatever is emitted is valid RIB, even for broken inputs.
        CHECK(checkErrors == 0);
        std::string name = f.filename().string();
        bool missingBin = f.parent_path().filename() == "Invalid_MissingBin";
        if (missingBin) {
            CHECK_FALSE(r.ok);
            CHECK(r.count(DiagCode::GltfLoadFailed) == 1);
            CHECK(r.diagnostics.at(0).message.find("BoxTextured0.bin") != std::string::npos);
            continue;
        }
        if (auto it = kInvalidGltf.find(name); it != kInvalidGltf.end()) {
            CHECK_FALSE(r.ok);
            CHECK(r.count(it->second) >= 1);
            continue;
        }
        CHECK(r.ok);
        CHECK(r.errors() == 0);
        tinygltf::Model m;
        REQUIRE(rib::test::loadReference(rib::test::uncompressedTwin(f), m));
        auto want = expectedCounts(m);
        CHECK(r.stats.faces == want.faces);
        CHECK(r.stats.vertices == want.vertices);
        CHECK(r.stats.curves == want.curves);
        CHECK(r.stats.points == want.points);
        CHECK(r.stats.objects == want.objects);
        CHECK(r.stats.instances == want.instances);
        CHECK(r.lines.back() == "WorldEnd");
    }
}

TEST_CASE("every shared-corpus OBJ converts with the source's counts", "[import][obj][corpus]") {
    LIBRIB_REQUIRE_SHARED_CORPUS();
    auto files = rib::test::sharedCorpusFiles("obj", {".obj"});
    REQUIRE(files.size() >= 40);
    // Files with real errors in them (reported with their lines; the rest converts).
    const std::map<std::string, DiagCode> invalid = {
        {"test-nan.obj", DiagCode::ObjMalformed},
        {"tinyobj_invalid-relative-vertex-index.obj", DiagCode::ObjIndexOutOfRange},
        {"tinyobj_catmark_torus_creases0.obj", DiagCode::ObjIndexOutOfRange},
        {"tinyobj_smoothing-group-two-squares.obj", DiagCode::ObjIndexOutOfRange},
        {"issue-140-zero-face-idx.obj", DiagCode::ObjMalformed},
    };
    for (const auto& f : files) {
        INFO(f.string());
        std::size_t checkErrors = 0;
        std::vector<std::string> checkMessages;
        auto r = convertChecked([&](rib::RequestHandler& h, rib::SourceManager& s, rib::DiagnosticEngine& d,
                                    rib::import::ImportStats& st) {
            rib::import::ObjOptions opt;
            opt.stats = &st;
            return rib::import::importObj(f, h, s, d, opt);
        }, checkErrors, checkMessages);
        for (const auto& msg : checkMessages) UNSCOPED_INFO(msg);
        CHECK(checkErrors == 0);
        CHECK(r.lines.back() == "WorldEnd");
        std::string name = f.filename().string();
        if (auto it = invalid.find(name); it != invalid.end()) {
            CHECK_FALSE(r.ok);
            CHECK(r.count(it->second) >= 1);
            // Each error names a line of the file.
            for (std::size_t i = 0; i < r.diagnostics.size(); ++i)
                if (r.diagnostics[i].severity >= rib::Severity::Error) CHECK(r.diagnostics[i].range.line > 0);
            continue;
        }
        CHECK(r.errors() == 0);
        if (name == "assimp_box_UTF16BE.obj") continue;   // tinyobjloader cannot read UTF-16
        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, f.string().c_str(),
                         f.parent_path().string().c_str(), false);
        if (name == "assimp_point_cloud.obj") {
            // Only v lines: converted as a point cloud of every vertex (tinyobjloader has no
            // element to count).
            CHECK(r.stats.points == attrib.vertices.size() / 3);
            CHECK(r.stats.points == 3);
            continue;
        }
        if (name == "assimp_box_longline.obj") {
            // tinyobjloader 2.0rc10 keeps only 168 corners of the 936-corner face and then
            // repeats its first four indices for the next faces; the file's own text says
            // 6 faces over 8 vertices, with 936 corners in the first.
            CHECK(r.stats.faces == 6);
            CHECK(r.stats.vertices == 8);
            // That face winds 234 times around the square: not simple, so general polygons.
            CHECK(r.starting("PointsGeneralPolygons i[1 1 1 1 1 1] i[936 4 4 4 4 4] ").size() == 1);
            continue;
        }
        std::size_t faces = 0, lines = 0, points = 0;
        std::set<int> used;
        for (const auto& s : shapes) {
            std::size_t off = 0;
            for (auto nv : s.mesh.num_face_vertices) {
                // tinyobjloader keeps faces of fewer than 3 corners; RIB cannot.
                if (nv >= 3) {
                    ++faces;
                    for (std::size_t k = 0; k < nv; ++k) used.insert(s.mesh.indices[off + k].vertex_index);
                }
                off += nv;
            }
            lines += s.lines.num_line_vertices.size();
            points += s.points.indices.size();
        }
        CHECK(r.stats.faces == faces);
        CHECK(r.stats.vertices == used.size());
        CHECK(r.stats.curves == lines);
        CHECK(r.stats.points == points);
    }
}
