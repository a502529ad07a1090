// SPDX-License-Identifier: Apache-2.0
// glTF files whose sizes and offsets lie (corpus/hostile/gltf-*): each used to abort, or to
// read outside its buffer, and is now one clear diagnostic at the lying member.
#include <catch2/catch.hpp>

#include <filesystem>

#include "import_util.hpp"

using rib::DiagCode;
using rib::test::runGltf;

namespace {

std::filesystem::path hostile(const std::string& name) {
    const auto p = rib::test::projectCorpus() / "hostile" / name;
    REQUIRE(std::filesystem::is_regular_file(p));
    return p;
}

const rib::Diagnostic* first(const rib::test::ImportRun& r, DiagCode code) {
    for (const auto& d : r.diagnostics)
        if (d.code == code) return &d;
    return nullptr;
}

}  // namespace

TEST_CASE("an accessor count of 2^62 is out of bounds, not an allocation", "[import][gltf][hostile]") {
    const auto r = runGltf(hostile("gltf-accessor-count-2e62.gltf"));
    CHECK_FALSE(r.ok);
    const rib::Diagnostic* d = first(r, DiagCode::GltfAccessorBounds);
    REQUIRE(d != nullptr);
    CHECK(d->message ==
          "accessor 0 (4611686018427387904 elements, stride 12) reads past the end of bufferView 0 (36 bytes)");
    CHECK(r.starting("PointsPolygons ").empty());
}

TEST_CASE("an accessor byteOffset near 2^64 does not wrap the bounds check", "[import][gltf][hostile]") {
    const auto r = runGltf(hostile("gltf-accessor-offset-wrap.gltf"));
    CHECK_FALSE(r.ok);
    const rib::Diagnostic* d = first(r, DiagCode::GltfAccessorBounds);
    REQUIRE(d != nullptr);
    CHECK(d->message == "accessor 0 (1 elements, stride 12) reads past the end of bufferView 0 (36 bytes)");
    CHECK(r.starting("PointsPolygons ").empty());
}

TEST_CASE("a bufferView byteOffset near 2^64 does not wrap the bounds check", "[import][gltf][hostile]") {
    const auto r = runGltf(hostile("gltf-bufferview-offset-wrap.gltf"));
    CHECK_FALSE(r.ok);
    const rib::Diagnostic* d = first(r, DiagCode::GltfAccessorBounds);
    REQUIRE(d != nullptr);
    CHECK(d->message == "bufferView 0 spans bytes 18446744073709551600 + 36 of a buffer of 36 bytes");
    CHECK(r.starting("PointsPolygons ").empty());
}

TEST_CASE("an accessor without a bufferView may not claim more bytes than the buffers hold",
          "[import][gltf][hostile]") {
    const auto r = runGltf(hostile("gltf-zero-accessor-huge.gltf"));
    CHECK_FALSE(r.ok);
    const rib::Diagnostic* d = first(r, DiagCode::GltfAccessorBounds);
    REQUIRE(d != nullptr);
    CHECK(d->message ==
          "accessor 0 has no bufferView and 1099511627776 elements of 12 bytes, more than the 36 bytes of the "
          "file's buffers");
}

TEST_CASE("a GLB BIN chunk that claims its own header's bytes is refused before tinygltf reads it",
          "[import][gltf][hostile]") {
    const auto r = runGltf(hostile("gltf-glb-bin-chunk-overrun.glb"));
    CHECK_FALSE(r.ok);
    REQUIRE(r.diagnostics.size() == 1);
    const rib::Diagnostic& d = r.diagnostics[0];
    CHECK(d.code == DiagCode::GltfLoadFailed);
    CHECK(d.range.isBinary());
    CHECK(d.message.find("GLB chunk of 44 bytes at byte ") == 0);
    CHECK(d.message.find(", past the declared length 388") != std::string::npos);
    CHECK(r.lines.empty());
}

TEST_CASE("OBJ indices at the edges of 64-bit arithmetic are refused, none wraps into range", "[import][obj][hostile]") {
    const auto r = rib::test::runObj(hostile("obj-index-extremes.obj"));
    CHECK_FALSE(r.ok);
    REQUIRE(r.diagnostics.size() == 4);
    CHECK(r.diagnostics[0].message ==
          "vertex index -9223372036854775808 is out of range (3 defined so far); the element is skipped");
    CHECK(r.locations[0].ends_with("/obj-index-extremes.obj:5:7"));
    CHECK(r.diagnostics[1].code == DiagCode::ObjIndexOutOfRange);
    CHECK(r.diagnostics[2].code == DiagCode::ObjMalformed);
    CHECK(r.diagnostics[3].message == "vertex index -4294967295 is out of range (3 defined so far); the element is skipped");
    CHECK(r.stats.faces == 1);   // only "f 1 2 3"
}
