// SPDX-License-Identifier: Apache-2.0
// Render verification: the converted scene, rendered by librib::render through the
// converted camera, covers exactly the pixels that an independent projection of the
// source triangles through the source camera covers (glm perspective/ortho on glTF's
// right-handed, -Z-looking camera; back faces of single-sided materials culled by glTF's
// counter-clockwise rule). This catches handedness, winding, camera and transform
// mistakes. Colours of unlit vertex-coloured and base-coloured surfaces are checked too.
#include <catch2/catch.hpp>

#if LIBRIB_TEST_HAVE_RENDER

#include "import_util.hpp"
#include "reference_gltf.hpp"
#include "rib/render/render.hpp"
#include "rib/render/scene.hpp"

namespace fs = std::filesystem;

namespace {

rib::render::Image renderConverted(const fs::path& file, int camera, int width, std::size_t* errors) {
    rib::SourceManager sources;
    rib::CollectingSink sink;
    rib::DiagnosticEngine diags(sink, sources);
    rib::render::SceneBuilder builder(diags);
    rib::import::GltfOptions opt;
    opt.camera = camera;
    opt.image.width = width;
    rib::import::importGltf(file, builder, sources, diags, opt);
    builder.finish();
    *errors = diags.errorCount();
    auto scenes = std::move(builder).take();
    if (scenes.empty()) return {};
    rib::render::RenderOptions ro;
    ro.samples = 2;
    ro.threads = 2;
    return rib::render::render(scenes.front(), ro);
}

// Coverage of pixel centres by the source's triangles, projected the glTF way.
std::vector<char> referenceMask(const fs::path& file, int camera, int w, int h) {
    tinygltf::Model m;
    REQUIRE(rib::test::loadReference(file, m));
    auto nodes = rib::test::sceneNodes(m);
    glm::dmat4 camWorld(1.0);
    int camIndex = camera;
    for (const auto& u : nodes) {
        int c = m.nodes[static_cast<std::size_t>(u.node)].camera;
        if (c >= 0 && (camera < 0 || c == camera)) {
            camWorld = u.world;
            camIndex = c;
            break;
        }
    }
    REQUIRE(camIndex >= 0);
    const auto& cam = m.cameras[static_cast<std::size_t>(camIndex)];
    glm::dmat4 proj;
    if (cam.type == "orthographic")
        proj = glm::ortho(-cam.orthographic.xmag, cam.orthographic.xmag, -cam.orthographic.ymag, cam.orthographic.ymag,
                          cam.orthographic.znear, cam.orthographic.zfar);
    else
        proj = glm::perspective(cam.perspective.yfov, static_cast<double>(w) / h, cam.perspective.znear,
                                cam.perspective.zfar > 0 ? cam.perspective.zfar : 1e9);
    glm::dmat4 viewProj = proj * glm::inverse(camWorld);
    std::vector<char> mask(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    for (const auto& u : nodes) {
        const auto& n = m.nodes[static_cast<std::size_t>(u.node)];
        if (n.mesh < 0) continue;
        bool mirrored = glm::determinant(glm::dmat3(u.world)) < 0;
        for (const auto& p : m.meshes[static_cast<std::size_t>(n.mesh)].primitives) {
            bool twoSided = p.material >= 0 && m.materials[static_cast<std::size_t>(p.material)].doubleSided;
            auto pos = rib::test::readPositions(m, p.attributes.at("POSITION"));
            for (const auto& t : rib::test::triangles(m, p)) {
                glm::dvec3 s[3];
                bool behind = false;
                for (int k = 0; k < 3; ++k) {
                    glm::dvec4 c = viewProj * u.world * glm::dvec4(pos[t[static_cast<std::size_t>(k)]], 1.0);
                    if (c.w <= 0) behind = true;
                    glm::dvec3 ndc = glm::dvec3(c) / c.w;
                    s[k] = {(ndc.x + 1) / 2 * w, (1 - ndc.y) / 2 * h, ndc.z};
                }
                if (behind) continue;
                // Counter-clockwise in NDC (y up) is the front; raster y runs down.
                double area = (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
                bool front = (area < 0) != mirrored;
                if (!front && !twoSided) continue;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        double px = x + 0.5, py = y + 0.5;
                        double e0 = (s[1].x - s[0].x) * (py - s[0].y) - (s[1].y - s[0].y) * (px - s[0].x);
                        double e1 = (s[2].x - s[1].x) * (py - s[1].y) - (s[2].y - s[1].y) * (px - s[1].x);
                        double e2 = (s[0].x - s[2].x) * (py - s[2].y) - (s[0].y - s[2].y) * (px - s[2].x);
                        if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0))
                            mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = 1;
                    }
            }
        }
    }
    return mask;
}

// Pixels that disagree away from the reference's edges (a pixel whose 3x3 neighbourhood
// in the reference is uniform): antialiasing only changes edge pixels.
std::size_t interiorMismatches(const std::vector<char>& ref, const rib::render::Image& img, std::size_t* covered) {
    int w = img.width, h = img.height;
    std::size_t bad = 0;
    *covered = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            // Covered = any opacity (the BLEND material of instanced_scene has alpha 0.5).
            bool mine = img.rgbaAt(x, y, 3) > 0.25f;
            char want = ref[static_cast<std::size_t>(y * w + x)];
            *covered += want;
            bool uniform = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
                    uniform &= ref[static_cast<std::size_t>(yy * w + xx)] == want;
                }
            if (uniform && mine != (want != 0)) ++bad;
        }
    return bad;
}

void checkSilhouette(const fs::path& file, int camera) {
    INFO(file.string() << " camera " << camera);
    std::size_t errors = 0;
    auto img = renderConverted(file, camera, 160, &errors);
    CHECK(errors == 0);
    REQUIRE(img.width > 0);
    REQUIRE(img.height > 0);
    auto ref = referenceMask(file, camera, img.width, img.height);
    std::size_t covered = 0;
    CHECK(interiorMismatches(ref, img, &covered) == 0);
    CHECK(covered > 20);
}

}  // namespace

TEST_CASE("rendered silhouette matches the source projection", "[import][render]") {
    checkSilhouette(rib::test::importCorpus("instanced_scene.gltf"), 0);
    checkSilhouette(rib::test::importCorpus("instanced_scene.gltf"), 1);
    checkSilhouette(rib::test::importCorpus("unlit_colors.gltf"), -1);
    // The shared corpus, every file: render_corpus.test.cpp.
}

// A mirroring node (scale -1 1 1) keeps its single-sided triangle facing the camera: glTF
// flips the front face under a negative determinant, and so does RenderMan when the
// (absolute) Orientation "rh" no longer matches the mirrored coordinate system (facts §8.7).
TEST_CASE("mirrored node keeps its front faces", "[import][render]") {
    checkSilhouette(rib::test::importCorpus("mirrored.gltf"), -1);
}

TEST_CASE("vertex colours and base colours render as the source says", "[import][render]") {
    std::size_t errors = 0;
    auto img = renderConverted(rib::test::importCorpus("unlit_colors.gltf"), -1, 150, &errors);
    REQUIRE(img.width == 150);
    REQUIRE(img.height == 100);
    CHECK(errors == 0);
    // The camera at z = 3 looks at the two unit quads centred at x = -0.75 and +0.75:
    // project their centres with the camera's own numbers (yfov 0.7, aspect 1.5).
    double f = 1 / std::tan(0.35);
    auto px = [&](double x) { return static_cast<int>((x * f / 1.5 / 3 + 1) / 2 * 150); };
    int y = 50;
    // Unlit (Surface "constant"): Ci = Cs exactly; COLOR_0 (0.2, 0.6, 0.9).
    CHECK(img.rgbaAt(px(-0.75), y, 0) == Approx(0.2).margin(1e-3));
    CHECK(img.rgbaAt(px(-0.75), y, 1) == Approx(0.6).margin(1e-3));
    CHECK(img.rgbaAt(px(-0.75), y, 2) == Approx(0.9).margin(1e-3));
    // baseColorFactor (0.9, 0.3, 0.1).
    CHECK(img.rgbaAt(px(0.75), y, 0) == Approx(0.9).margin(1e-3));
    CHECK(img.rgbaAt(px(0.75), y, 1) == Approx(0.3).margin(1e-3));
    CHECK(img.rgbaAt(px(0.75), y, 2) == Approx(0.1).margin(1e-3));
    CHECK(img.rgbaAt(75, 5, 3) == 0.f);
}

#endif
