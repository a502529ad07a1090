// SPDX-License-Identifier: Apache-2.0
// The graphics-state model: matrices, defaults, stacks, camera, handles.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "rib/handler.hpp"
#include "rib/model/state.hpp"

using namespace rib;

namespace {
void near(const std::array<double, 3>& a, double x, double y, double z) {
    CHECK(a[0] == Approx(x).margin(1e-12));
    CHECK(a[1] == Approx(y).margin(1e-12));
    CHECK(a[2] == Approx(z).margin(1e-12));
}
}  // namespace

TEST_CASE("Matrix4 follows the row-vector convention", "[model]") {
    near(Matrix4::translate(1, 2, 3).transformPoint(0, 0, 0), 1, 2, 3);
    // Rotate 90 about z maps +x to +y and +y to -x (facts §8.4).
    near(Matrix4::rotate(90, 0, 0, 1).transformPoint(1, 0, 0), 0, 1, 0);
    near(Matrix4::rotate(90, 0, 0, 1).transformPoint(0, 1, 0), -1, 0, 0);
    // T * S applies T first to a row vector: (1,0,0) -> (2,0,0) -> (4,0,0).
    near((Matrix4::translate(1, 0, 0) * Matrix4::scale(2, 2, 2)).transformPoint(1, 0, 0), 4, 0, 0);
    CHECK(Matrix4::scale(2, 3, 4).determinant() == 24);
    CHECK(Matrix4::scale(1, 0, 1).conditionRatio() == 0);
    CHECK(Matrix4::rotate(33, 1, 2, 3).conditionRatio() == Approx(1));
    const Matrix4 m = Matrix4::translate(1, 2, 3) * Matrix4::rotate(30, 0, 1, 0);
    const auto inv = m.inverse();
    REQUIRE(inv);
    const auto p = m.transformPoint(0.5, -2, 4);
    near(inv->transformPoint(p[0], p[1], p[2]), 0.5, -2, 4);
    CHECK_FALSE(Matrix4::scale(1, 0, 1).inverse());
    // Perspective 90: f = tan(45) = 1; (x, y, z) -> (x/z, y/z, (z-1)/z).
    near(Matrix4::perspective(90).transformPoint(2, 4, 2), 1, 2, 0.5);
    // Skew 45 of +y towards +x on the plane: (0,1,0) -> (1,1,0).
    near(Matrix4::skew(45, 0, 1, 0, 1, 0, 0).transformPoint(0, 1, 0), 1, 1, 0);
    std::ostringstream os;
    os << Matrix4::translate(0.5, 0, 0);
    CHECK(os.str() == "[1 0 0 0 0 1 0 0 0 0 1 0 0.5 0 0 1]");
}

TEST_CASE("GraphicsState starts with the RISpec defaults", "[model]") {
    GraphicsState s;
    CHECK(s.options().xResolution == 640);
    CHECK(s.options().yResolution == 480);
    CHECK(s.options().projection == "orthographic");
    CHECK(s.options().pixelSamplesX == 2);
    CHECK(s.options().colorSamples == 3);
    CHECK(s.options().effectiveFrameAspect() == Approx(4.0 / 3.0));
    CHECK(s.options().effectiveScreenWindow()[0] == Approx(-4.0 / 3.0));
    CHECK(s.attributes().sides == 2);
    CHECK(s.attributes().orientation == Orientation::Outside);
    CHECK(s.attributes().uStep == 3);
    CHECK(s.attributes().shadingRate == 1);
    CHECK(s.ctm() == Matrix4::identity());
}

TEST_CASE("WorldBegin saves the camera transform and resets the CTM", "[model]") {
    GraphicsState s;
    CallBuilder(RequestId::Format).integer(100).integer(50).real(1).emit(s);
    CallBuilder(RequestId::Translate).real(0).real(0).real(5).emit(s);
    CallBuilder(RequestId::WorldBegin).emit(s);
    CHECK(s.inWorld());
    CHECK(s.ctm() == Matrix4::identity());
    near(s.worldToCamera().transformPoint(0, 0, 0), 0, 0, 5);
    REQUIRE(s.cameraToWorld());
    near(s.cameraToWorld()->transformPoint(0, 0, 0), 0, 0, -5);
    REQUIRE(s.coordinateSystem("camera"));
    CHECK(s.options().effectiveScreenWindow()[1] == 2);
    CallBuilder(RequestId::Translate).real(1).real(0).real(0).emit(s);
    near(s.objectToCamera().transformPoint(0, 0, 0), 1, 0, 5);
    CallBuilder(RequestId::WorldEnd).emit(s);
    CHECK_FALSE(s.inWorld());
}

TEST_CASE("Attribute and transform stacks push and pop what RISpec says", "[model]") {
    GraphicsState s;
    CallBuilder(RequestId::WorldBegin).emit(s);
    CallBuilder(RequestId::AttributeBegin).emit(s);
    CallBuilder(RequestId::Sides).integer(1).emit(s);
    CallBuilder(RequestId::TransformBegin).emit(s);
    CallBuilder(RequestId::Translate).real(1).real(2).real(3).emit(s);
    CallBuilder(RequestId::Orientation).string("inside").emit(s);
    CHECK(s.transformDepth() == 3);
    CallBuilder(RequestId::TransformEnd).emit(s);
    // TransformEnd restores the transform only.
    CHECK(s.ctm() == Matrix4::identity());
    CHECK(s.attributes().orientation == Orientation::Inside);
    CHECK(s.attributes().sides == 1);
    CallBuilder(RequestId::ReverseOrientation).emit(s);
    CHECK(s.attributes().orientation == Orientation::Outside);
    CallBuilder(RequestId::AttributeEnd).emit(s);
    CHECK(s.attributes().sides == 2);
    CHECK(s.attributeDepth() == 1);
    // An End with nothing of its kind open is ignored.
    CallBuilder(RequestId::TransformEnd).emit(s);
    CHECK(s.attributeDepth() == 1);
}

TEST_CASE("FrameEnd restores options, ColorSamples and Basis are tracked", "[model]") {
    GraphicsState s;
    CallBuilder(RequestId::FrameBegin).integer(1).emit(s);
    const float rgb[6] = {1, 0, 0, 0, 1, 0};
    CallBuilder(RequestId::ColorSamples).floats(std::span<const float>(rgb, 6)).floats(std::span<const float>(rgb, 6)).emit(s);
    CHECK(s.colorSamples() == 2);
    CHECK(s.attributes().color.size() == 2);
    CallBuilder(RequestId::Basis).string("b-spline").integer(1).string("catmull-rom").integer(1).emit(s);
    CHECK(s.attributes().uBasis == "b-spline");
    CHECK(s.attributes().vStep == 1);
    CallBuilder(RequestId::FrameEnd).emit(s);
    CHECK(s.colorSamples() == 3);
    CHECK(s.attributes().vStep == 3);
}

TEST_CASE("Handles: objects, lights and their scopes", "[model]") {
    GraphicsState s;
    CallBuilder(RequestId::ObjectBegin).integer(7).emit(s);
    CallBuilder(RequestId::ObjectEnd).emit(s);
    CallBuilder(RequestId::WorldBegin).emit(s);
    CallBuilder(RequestId::LightSource).string("pointlight").string("key").emit(s);
    CHECK(s.object("7"));
    CHECK_FALSE(s.object("\"7\""));
    REQUIRE(s.light("\"key\""));
    CHECK(s.light("\"key\"")->scope == s.handleScope());
    CHECK(s.attributes().lightsOn.count("\"key\"") == 1);
    CallBuilder(RequestId::Illuminate).string("key").integer(0).emit(s);
    CHECK(s.attributes().lightsOn.count("\"key\"") == 0);
    CallBuilder(RequestId::CoordinateSystem).string("here").emit(s);
    CHECK(s.coordinateSystem("here"));
    CallBuilder(RequestId::WorldEnd).emit(s);
    CHECK_FALSE(s.light("\"key\""));   // lights end with their world
    CHECK(s.object("7"));
}

TEST_CASE("Declare updates the model's declaration table", "[model]") {
    GraphicsState s;
    CHECK(s.declarations().find("Kd"));
    CHECK_FALSE(s.declarations().find("mix"));
    CallBuilder(RequestId::Declare).string("mix").string("varying color").emit(s);
    REQUIRE(s.declarations().find("mix"));
    CHECK(s.declarations().find("mix")->spec.storage == StorageClass::Varying);
    CHECK(s.declarations().find("mix")->spec.type == BaseType::Color);
    CallBuilder(RequestId::Declare).string("broken").string("uniform").emit(s);
    CHECK_FALSE(s.declarations().find("broken"));
    // Not attribute state: AttributeEnd does not pop it.
    CallBuilder(RequestId::AttributeBegin).emit(s);
    CallBuilder(RequestId::Declare).string("inner").string("float").emit(s);
    CallBuilder(RequestId::AttributeEnd).emit(s);
    CHECK(s.declarations().find("inner"));
}
