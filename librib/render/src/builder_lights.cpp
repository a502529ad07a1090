// SPDX-License-Identifier: Apache-2.0
// SceneBuilder lights and shaders: LightSource, Illuminate, Surface and Bxdf (the shaders the
// renderer models, the stand-ins for the rest) and their textures.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "builder.hpp"
#include "rib/model/state.hpp"

namespace rib::render::detail {

// ---- Lights and shaders ----------------------------------------------------------------

namespace {

float paramFloat(const Call& c, std::string_view name, float def) {
    const Param* p = c.param(name);
    if (p && !p->value.floats.empty() && std::isfinite(p->value.floats[0])) return p->value.floats[0];
    if (p && !p->value.ints.empty()) return static_cast<float>(p->value.ints[0]);
    return def;
}

Vec3 paramColor(const Call& c, std::string_view name, Vec3 def, bool* found = nullptr) {
    const Param* p = c.param(name);
    if (found) *found = false;
    if (!p) return def;
    const auto& f = p->value.floats;
    if (f.size() >= 3 && std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2])) {
        if (found) *found = true;
        return {f[0], f[1], f[2]};
    }
    if (f.size() == 1 && std::isfinite(f[0])) {
        if (found) *found = true;
        return {f[0], f[0], f[0]};
    }
    return def;
}

std::string paramString(const Call& c, std::string_view name) {
    const Param* p = c.param(name);
    if (p && !p->value.strings.empty()) return std::string(p->value.strings[0]);
    return {};
}

bool startsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }
bool contains(std::string_view s, std::string_view p) { return s.find(p) != std::string_view::npos; }

std::string lower(std::string_view s) {
    std::string r(s);
    for (char& ch : r) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return r;
}

}  // namespace

void Impl::lightSource(const Call& c) {
    if (c.args.empty()) return;
    const std::string name(c.args[0].strings.empty() ? std::string_view{} : c.args[0].strings[0]);
    if (!allFinite(c)) return;
    if (!data) {
        // Before WorldBegin (camera-space lights): kept and defined when the world starts.
        auto sc = std::make_unique<StoredCall>();
        sc->copyFrom(c);
        pendingLights.push_back({std::move(sc), ctm});
        return;
    }
    Light l;
    LightKind kind = LightKind::Point;
    std::string ln = lower(name);
    bool standard = true;
    if (name == "ambientlight") kind = LightKind::Ambient;
    else if (name == "distantlight") kind = LightKind::Distant;
    else if (name == "pointlight") kind = LightKind::Point;
    else if (name == "spotlight") kind = LightKind::Spot;
    else {
        standard = false;
        if (contains(ln, "dome") || contains(ln, "env") || contains(ln, "ambient") || contains(ln, "sky") || contains(ln, "occlusion"))
            kind = LightKind::Ambient;
        else if (contains(ln, "distant") || contains(ln, "sun") || contains(ln, "direct")) kind = LightKind::Distant;
        else if (contains(ln, "spot")) kind = LightKind::Spot;
        else kind = LightKind::Point;
    }
    l.kind = kind;
    double intensity = paramFloat(c, "intensity", 1);
    Vec3 color = paramColor(c, "lightcolor", {1, 1, 1});
    if (!standard) {
        // RIS lights: "color lightColor", "float exposure" (intensity * 2^exposure).
        color = paramColor(c, "lightColor", color);
        intensity *= std::exp2(paramFloat(c, "exposure", 0));
        static const char* kKind[] = {"ambientlight", "distantlight", "pointlight", "spotlight"};
        note("light " + name, c.range, DiagCode::RenderUnsupportedShader,
             "light shader \"" + name + "\" is not modelled; rendered as a " + kKind[static_cast<int>(kind)],
             std::string("as ") + kKind[static_cast<int>(kind)]);
    }
    l.color = color * intensity;
    Vec3 from{0, 0, 0}, to{0, 0, 1};
    if (const Param* p = c.param("from"); p && p->value.floats.size() >= 3)
        from = {p->value.floats[0], p->value.floats[1], p->value.floats[2]};
    if (const Param* p = c.param("to"); p && p->value.floats.size() >= 3)
        to = {p->value.floats[0], p->value.floats[1], p->value.floats[2]};
    if (!standard && kind == LightKind::Distant && !c.param("to")) to = {0, 0, 1};
    l.from = xformPoint(from, ctm);
    // Directions as vectors: the difference of two transformed points loses a unit offset
    // next to a 1e30 translation.
    l.axis = normalize(ctm.isAffine() ? xformVector(to - from, ctm) : xformPoint(to, ctm) - l.from);
    if (length(l.axis) == 0) l.axis = {0, 0, 1};
    const double cone = paramFloat(c, "coneangle", static_cast<float>(30 * std::numbers::pi / 180));
    const double delta = paramFloat(c, "conedeltaangle", static_cast<float>(5 * std::numbers::pi / 180));
    l.cosOuter = std::cos(cone);
    l.cosInner = std::cos(std::max(0.0, cone - delta));
    l.beam = paramFloat(c, "beamdistribution", 2);
    data->lights.push_back(l);
    const auto id = static_cast<std::uint32_t>(data->lights.size() - 1);
    const std::size_t handleArg = 1;
    if (c.args.size() > handleArg) lightHandles[handleKey(c.args[handleArg])] = id;
    auto it = std::lower_bound(attr.lightsOn.begin(), attr.lightsOn.end(), id);
    attr.lightsOn.insert(it, id);
    attr.materialId = -1;
}

void Impl::illuminate(const Call& c) {
    if (c.args.size() < 2) return;
    const std::string key = handleKey(c.args[0]);
    auto h = lightHandles.find(key);
    if (h == lightHandles.end()) {
        diags.report(DiagCode::RenderUnknownLight, c.range, "Illuminate: no light with handle " + key);
        return;
    }
    const bool on = (!c.args[1].ints.empty() ? c.args[1].ints[0] : 0) != 0;
    auto it = std::lower_bound(attr.lightsOn.begin(), attr.lightsOn.end(), h->second);
    const bool present = it != attr.lightsOn.end() && *it == h->second;
    if (on && !present) attr.lightsOn.insert(it, h->second);
    if (!on && present) attr.lightsOn.erase(it);
    attr.materialId = -1;
}

void Impl::surface(const Call& c, bool bxdf) {
    if (c.args.empty() || c.args[0].strings.empty()) return;
    const std::string name(c.args[0].strings[0]);
    Material m;
    m.Ka = paramFloat(c, "Ka", 1);
    m.roughness = paramFloat(c, "roughness", 0.1f);
    m.specularColor = paramColor(c, "specularcolor", {1, 1, 1});
    if (name == "defaultsurface") {
        m.kind = SurfaceKind::Default;
    } else if (name == "constant") {
        m.kind = SurfaceKind::Constant;
    } else if (name == "matte") {
        m.kind = SurfaceKind::Matte;
        m.Kd = paramFloat(c, "Kd", 1);
    } else if (name == "metal" || name == "shinymetal") {
        m.kind = name == "metal" ? SurfaceKind::Metal : SurfaceKind::ShinyMetal;
        m.Ks = paramFloat(c, "Ks", 1);
        m.Kr = paramFloat(c, "Kr", 1);
        if (name == "shinymetal" && !paramString(c, "texturename").empty())
            note("shinymetal environment", c.range, DiagCode::RenderUnsupportedFeature,
                 "shinymetal's environment map is not modelled; its reflection term is 0", "reflection term 0");
    } else if (name == "plastic" || name == "paintedplastic") {
        m.kind = name == "plastic" ? SurfaceKind::Plastic : SurfaceKind::PaintedPlastic;
        m.Kd = paramFloat(c, "Kd", 0.5f);
        m.Ks = paramFloat(c, "Ks", 0.5f);
        if (name == "paintedplastic") {
            const std::string tex = paramString(c, "texturename");
            if (!tex.empty()) m.texture = texture(tex, c);
        }
    } else {
        // Stand-in: plastic, with the shader's base colour when it names one (RIS Bxdfs).
        m.kind = SurfaceKind::Plastic;
        m.Kd = paramFloat(c, "Kd", 0.5f);
        m.Ks = paramFloat(c, "Ks", 0.5f);
        bool found = false;
        Vec3 base{1, 1, 1};
        for (const char* key : {"baseColor", "diffuseColor", "color", "Cs", "surfaceColor"}) {
            base = paramColor(c, key, base, &found);
            if (found) break;
        }
        if (startsWith(name, "PxrConstant")) {
            m.kind = SurfaceKind::Constant;
            base = paramColor(c, "emitColor", base, &found);
        }
        m.tint = found ? std::optional<Vec3>(base) : std::nullopt;
        note(std::string(bxdf ? "Bxdf " : "surface ") + name, c.range, DiagCode::RenderUnsupportedShader,
             std::string(bxdf ? "Bxdf" : "surface shader") + " \"" + name + "\" is not modelled; rendered as " +
                 (m.kind == SurfaceKind::Constant ? "constant" : "plastic") + (found ? " with its base colour" : ""),
             m.kind == SurfaceKind::Constant ? "as constant" : "as plastic");
    }
    attr.surface = m;
    attr.materialId = -1;
}

int Impl::texture(const std::string& name, const Call& c) {
    if (auto it = textureIndex.find(name); it != textureIndex.end()) return it->second;
    int index = -1;
    std::optional<std::filesystem::path> path;
    if (opt.resolveTexture) path = opt.resolveTexture(name);
    Texture t;
    std::string why;
    if (path && loadTexture(*path, t, why)) {
        data->textures.push_back(std::move(t));
        index = static_cast<int>(data->textures.size() - 1);
    } else {
        note("texture " + name, c.range, DiagCode::RenderTextureNotFound,
             "texture \"" + name + "\" " + (path ? "cannot be read (" + why + ")" : std::string("not found")) +
                 "; texture() returns 1",
             "texture 1");
    }
    textureIndex[name] = index;
    return index;
}

}  // namespace rib::render::detail
