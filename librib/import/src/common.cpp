// SPDX-License-Identifier: Apache-2.0
// Camera block, default lights, shading and matrix helpers shared by the importers.
#include "common.hpp"

#include <algorithm>
#include <cmath>

namespace rib::import::detail {

void Bound::add(const Vec3& p) {
    if (!finite(p)) return;
    for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
    }
}

void Bound::addTransformed(const Bound& b, const Matrix4& m) {
    if (b.empty()) return;
    for (int c = 0; c < 8; ++c)
        add(xformPoint({(c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z}, m));
}

int planarAxis(const Bound& bound) {
    if (bound.empty()) return -1;
    const double e[3] = {bound.hi.x - bound.lo.x, bound.hi.y - bound.lo.y, bound.hi.z - bound.lo.z};
    const double largest = std::max({e[0], e[1], e[2]});
    if (!(largest > 0) || e[2] <= 0.01 * largest) return -1;   // flat in Z (or a point): the default view faces it
    if (e[1] <= 0.01 * largest) return 1;
    if (e[0] <= 0.01 * largest) return 0;
    return -1;
}

namespace {
Matrix4 rowsOf(const Vec3& x, const Vec3& y, const Vec3& z) {
    Matrix4 m;
    const Vec3* rows[3] = {&x, &y, &z};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m.m[static_cast<std::size_t>(i * 4 + j)] = (*rows[i])[j];
    return m;
}
}  // namespace

CameraDesc framingCamera(const Bound& bound, double aspect) {
    CameraDesc cam;
    cam.name = "default";
    cam.aspect = aspect > 0 ? aspect : 4.0 / 3.0;
    std::array<double, 3> c{0, 0, 0};
    double r = 1;
    if (!bound.empty()) {
        double d2 = 0;
        for (int i = 0; i < 3; ++i) {
            c[i] = 0.5 * (bound.lo[i] + bound.hi[i]);
            double h = 0.5 * (bound.hi[i] - bound.lo[i]);
            d2 += h * h;
        }
        r = std::sqrt(d2);
        if (!(r > 0)) r = std::max(1.0, std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2])) * 1e-3;
    }
    // The bounding sphere fits the narrower of the two fields of view, with 5% margin.
    double half = cam.yfov / 2;
    if (cam.aspect < 1) half = std::atan(std::tan(half) * cam.aspect);
    double dist = 1.05 * r / std::sin(half);
    // The camera looks down -Z, except at an asset that is flat across X or Y (a ground plane
    // in XZ), which would be seen edge-on: it looks down that thin axis instead, from its
    // positive side, keeping a right-handed frame with the image's x along a world axis.
    const int thin = planarAxis(bound);
    Matrix4 view;   // rows: the camera's x, y and z axes in world space
    if (thin == 1) view = rowsOf({1, 0, 0}, {0, 0, -1}, {0, 1, 0});   // from +Y, -Z up in the image
    if (thin == 0) view = rowsOf({0, 0, -1}, {0, 1, 0}, {1, 0, 0});   // from +X, +Y up
    std::array<double, 3> eye = c;
    eye[static_cast<std::size_t>(thin < 0 ? 2 : thin)] += dist;
    cam.cameraToWorld = view * Matrix4::translate(eye[0], eye[1], eye[2]);
    cam.znear = std::max(dist - r * 1.1, dist * 1e-3);
    cam.zfar = (dist + r) * 2;
    return cam;
}

namespace {
float f(double v) { return static_cast<float>(v); }
std::array<float, 16> toFloats(const Matrix4& m) {
    std::array<float, 16> a{};
    for (std::size_t i = 0; i < 16; ++i) a[i] = m.m[i] == 0 ? 0.f : f(m.m[i]);   // no "-0" in the output
    return a;
}
}  // namespace

void emitSimple(RequestHandler& out, RequestId id) { CallBuilder(id).emit(out); }

void emitIdentifier(RequestHandler& out, std::string_view name) {
    if (name.empty()) return;
    CallBuilder b(RequestId::Attribute);
    b.string("identifier").param("name", name);
    b.emit(out);
}

void emitConcat(RequestHandler& out, const Matrix4& m) {
    auto a = toFloats(m);
    CallBuilder b(RequestId::ConcatTransform);
    b.floats(std::span<const float>(a));
    b.emit(out);
}

void emitHeader(RequestHandler& out, const ImageOptions& image) {
    if (!image.header) return;
    Comment c;
    c.text = "RenderMan RIB-Structure 1.1";
    c.structure = true;
    out.comment(c);
    CallBuilder b(RequestId::version);
    b.real(3.04f);
    b.emit(out);
}

void emitCamera(RequestHandler& out, const CameraDesc& cam, const ImageOptions& image) {
    int w = image.width > 0 ? image.width : 640;
    double aspect = cam.aspect;
    if (cam.orthographic) aspect = cam.ymag != 0 ? std::abs(cam.xmag / cam.ymag) : 1;
    int h = image.height;
    if (h <= 0) {
        if (!(aspect > 0)) aspect = 4.0 / 3.0;
        h = std::max(1, static_cast<int>(std::lround(w / aspect)));
    }
    double screenAspect = static_cast<double>(w) / h;
    {
        CallBuilder b(RequestId::Format);
        b.integer(w).integer(h).real(1.f);
        b.emit(out);
    }
    if (cam.orthographic) {
        CallBuilder b(RequestId::Projection);
        b.string("orthographic");
        b.emit(out);
        CallBuilder s(RequestId::ScreenWindow);
        s.floats({f(-std::abs(cam.xmag)), f(std::abs(cam.xmag)), f(-std::abs(cam.ymag)), f(std::abs(cam.ymag))});
        s.emit(out);
    } else {
        // An explicit ScreenWindow makes "fov" the vertical angle whatever the aspect ratio
        // (the default window would make it the shorter side's angle).
        CallBuilder b(RequestId::Projection);
        b.string("perspective").param("fov", {f(cam.yfov * 180.0 / 3.14159265358979323846)});
        b.emit(out);
        CallBuilder s(RequestId::ScreenWindow);
        s.floats({f(-screenAspect), f(screenAspect), -1.f, 1.f});
        s.emit(out);
    }
    {
        CallBuilder b(RequestId::Clipping);
        double znear = cam.znear > 0 ? cam.znear : 1e-3;
        double zfar = cam.zfar > znear ? cam.zfar : 1e30;
        b.real(f(znear)).real(f(zfar));
        b.emit(out);
    }
    if (!image.display.empty()) {
        CallBuilder b(RequestId::Display);
        b.string(image.display).string(image.displayDriver).string(image.displayMode);
        b.emit(out);
    }
    {
        CallBuilder b(RequestId::Scale);
        b.real(1.f).real(1.f).real(-1.f);
        b.emit(out);
    }
    Matrix4 worldToCamera;   // the identity when the camera matrix has no inverse
    invert(cam.cameraToWorld, worldToCamera);
    emitConcat(out, worldToCamera);
}

void emitWorldBegin(RequestHandler& out) {
    emitSimple(out, RequestId::WorldBegin);
    CallBuilder b(RequestId::Orientation);
    b.string("rh");
    b.emit(out);
}

void emitShading(RequestHandler& out, const Shading& s, ShadingTarget target) {
    {
        CallBuilder b(RequestId::Color);
        b.floats({s.base[0], s.base[1], s.base[2]});
        b.emit(out);
    }
    if (s.opacity < 1.f) {
        CallBuilder b(RequestId::Opacity);
        b.floats({s.opacity, s.opacity, s.opacity});
        b.emit(out);
    }
    if (s.sides == 1 || s.sides == 2) {
        CallBuilder b(RequestId::Sides);
        b.integer(s.sides);
        b.emit(out);
    }
    // RSL roughness is 1 / specular exponent; glTF's perceptual roughness squared is the
    // usual GGX alpha, which serves as that reciprocal exponent.
    float rslRough = std::clamp(s.roughness * s.roughness, 0.001f, 1.f);
    if (target == ShadingTarget::Standard) {
        CallBuilder b(RequestId::Surface);
        if (s.unlit) {
            b.string("constant");
        } else if (s.metallic >= 0.5f && !s.hasSpecular) {
            b.string("metal").param("Ks", {1.f}).param("roughness", {rslRough});
        } else {
            b.string(s.texture.empty() ? "plastic" : "paintedplastic");
            b.param("Kd", {1.f});
            if (s.hasSpecular) {
                b.param("Ks", {1.f})
                    .param("specularcolor", {s.specular[0], s.specular[1], s.specular[2]})
                    .param("roughness", {std::clamp(s.specularRoughness, 0.001f, 1.f)});
            } else {
                b.param("Ks", {0.5f * (1.f - s.roughness)}).param("roughness", {rslRough});
            }
            if (!s.texture.empty()) b.param("texturename", s.texture);
        }
        b.emit(out);
        return;
    }
    // Pixar RenderMan (RIS): PxrSurface with its diffuse and specular lobes fed from the
    // same numbers; textures and vertex colours through Pattern nodes.
    std::string name = s.name.empty() ? std::string("material") : s.name;
    std::string colorRef;
    if (!s.texture.empty()) {
        std::string tex = name + "_baseColor";
        CallBuilder p(RequestId::Pattern);
        // glTF and OBJ st are written in RenderMan's convention (t = 0 at the top row), so
        // PxrTexture must not flip t again.
        p.string("PxrTexture").string(tex).param("string filename", s.texture)
            .param("int invertT", {std::int32_t{0}}).param("int linearize", {std::int32_t{1}});
        p.emit(out);
        colorRef = tex + ":resultRGB";
    } else if (s.vertexColor) {
        std::string pv = name + "_Cs";
        CallBuilder p(RequestId::Pattern);
        p.string("PxrPrimvar").string(pv).param("string varname", "Cs").param("string type", "color");
        p.emit(out);
        colorRef = pv + ":resultRGB";
    }
    CallBuilder b(RequestId::Bxdf);
    if (s.unlit) {
        b.string("PxrConstant").string(name);
        if (colorRef.empty()) b.param("color emitColor", {s.base[0], s.base[1], s.base[2]});
        else b.param("reference color emitColor", colorRef);
        b.emit(out);
        return;
    }
    b.string("PxrSurface").string(name);
    float metal = s.hasSpecular ? 0.f : s.metallic;
    if (colorRef.empty())
        b.param("color diffuseColor", {s.base[0] * (1 - metal), s.base[1] * (1 - metal), s.base[2] * (1 - metal)});
    else
        b.param("reference color diffuseColor", colorRef);
    b.param("float diffuseGain", {1.f});
    if (s.hasSpecular) {
        b.param("color specularFaceColor", {s.specular[0], s.specular[1], s.specular[2]});
        b.param("float specularRoughness", {std::clamp(std::sqrt(s.specularRoughness), 0.f, 1.f)});
    } else {
        // Dielectric F0 = 0.04; metals take their base colour as F0 (glTF's BRDF).
        float fc[3];
        for (int i = 0; i < 3; ++i) fc[i] = 0.04f * (1 - metal) + s.base[i] * metal;
        b.param("color specularFaceColor", {fc[0], fc[1], fc[2]});
        b.param("float specularRoughness", {std::clamp(s.roughness, 0.f, 1.f)});
    }
    if (s.opacity < 1.f) b.param("float presence", {s.opacity});
    b.emit(out);
}

void emitLight(RequestHandler& out, const LightDesc& light, ShadingTarget target, int handle) {
    emitSimple(out, RequestId::AttributeBegin);
    emitIdentifier(out, light.name);
    emitConcat(out, light.lightToWorld);
    if (target == ShadingTarget::Standard) {
        // Standard lights have no photometric units: pointlight and spotlight fall off as
        // intensity / d^2, which is exactly how glTF's candela give lux, and distantlight's
        // intensity is glTF's lux. So the numbers are carried unchanged.
        CallBuilder b(RequestId::LightSource);
        switch (light.kind) {
        case LightKind::Point: b.string("pointlight"); break;
        case LightKind::Spot: b.string("spotlight"); break;
        case LightKind::Directional: b.string("distantlight"); break;
        }
        b.integer(handle);
        b.param("intensity", {light.intensity})
            .param("lightcolor", {light.color[0], light.color[1], light.color[2]})
            .param("from", {0.f, 0.f, 0.f});
        if (light.kind != LightKind::Point) b.param("to", {0.f, 0.f, -1.f});
        if (light.kind == LightKind::Spot) {
            // glTF's spot has no cos^n falloff inside the cone: beamdistribution 0.
            b.param("coneangle", {light.outerCone})
                .param("conedeltaangle", {std::max(0.f, light.outerCone - light.innerCone)})
                .param("beamdistribution", {0.f});
        }
        b.emit(out);
    } else {
        // RIS lights are area emitters in their local space; a point/spot light becomes a
        // small PxrSphereLight aimed down -Z (prman lights emit along +Z of their space, so
        // the sphere is turned around), a directional one a PxrDistantLight.
        std::string name = light.name.empty() ? "light" + std::to_string(handle) : light.name;
        CallBuilder b(RequestId::Light);
        if (light.kind == LightKind::Directional) {
            b.string("PxrDistantLight").string(name);
        } else {
            b.string("PxrSphereLight").string(name);
        }
        b.param("float intensity", {light.intensity})
            .param("color lightColor", {light.color[0], light.color[1], light.color[2]});
        if (light.kind == LightKind::Spot) {
            b.param("float coneAngle", {light.outerCone * 57.29578f})
                .param("float coneSoftness",
                       {light.outerCone > 0 ? std::clamp(1.f - light.innerCone / light.outerCone, 0.f, 1.f) : 0.f});
        }
        CallBuilder flip(RequestId::Scale);
        flip.real(1.f).real(1.f).real(-1.f);
        flip.emit(out);
        b.emit(out);
    }
    emitSimple(out, RequestId::AttributeEnd);
    if (target == ShadingTarget::Standard) {
        CallBuilder il(RequestId::Illuminate);
        il.integer(handle).integer(1);
        il.emit(out);
    }
}

std::size_t emitDefaultLights(RequestHandler& out, const CameraDesc& cam, ShadingTarget target,
                              int& nextLightHandle) {
    LightDesc head;
    head.kind = LightKind::Directional;
    head.name = "headlight";
    head.intensity = 1.f;
    head.lightToWorld = cam.cameraToWorld;
    emitLight(out, head, target, nextLightHandle++);
    if (target == ShadingTarget::Standard) {
        CallBuilder b(RequestId::LightSource);
        b.string("ambientlight").integer(nextLightHandle).param("intensity", {0.1f});
        b.emit(out);
        ++nextLightHandle;
        return 2;
    }
    return 1;
}

SourceRange lineRange(FileId file, std::uint32_t line, std::uint32_t column, std::uint64_t begin,
                      std::uint64_t end) {
    SourceRange r;
    r.file = file;
    r.line = line;
    r.column = column;
    r.begin = begin;
    r.end = end;
    return r;
}

}  // namespace rib::import::detail
