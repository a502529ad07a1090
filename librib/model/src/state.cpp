// SPDX-License-Identifier: Apache-2.0
// GraphicsState: the effect of each request on options, attributes and transforms.
#include "rib/model/state.hpp"

#include <charconv>
#include <cmath>

#include "rib/model/primitive.hpp"

namespace rib {

std::string_view toString(Orientation o) {
    switch (o) {
    case Orientation::Outside: return "outside";
    case Orientation::Inside: return "inside";
    case Orientation::LeftHanded: return "lh";
    case Orientation::RightHanded: return "rh";
    }
    return "outside";
}

// ---- options -------------------------------------------------------------------------

float OptionState::effectiveFrameAspect() const {
    if (frameAspect) return *frameAspect;
    if (yResolution == 0) return 1;
    return static_cast<float>(xResolution) * pixelAspect / static_cast<float>(yResolution);
}

std::array<float, 4> OptionState::effectiveScreenWindow() const {
    if (screenWindow) return *screenWindow;
    const float a = effectiveFrameAspect();
    if (a >= 1) return {-a, a, -1, 1};
    if (!(a > 0)) return {-1, 1, -1, 1};
    return {-1, 1, -1 / a, 1 / a};
}

std::string handleKey(const Value& v) {
    if (!v.ints.empty()) return std::to_string(v.ints[0]);
    if (!v.floats.empty()) {
        // A float written as a handle: keep integral values equal to the integer handle.
        const float f = v.floats[0];
        if (std::nearbyint(f) == f && std::fabs(f) < 2e9f)
            return std::to_string(static_cast<long long>(f));
        char buf[32];
        auto r = std::to_chars(buf, buf + sizeof buf, f);
        return std::string(buf, r.ptr);
    }
    if (!v.strings.empty()) {
        std::string s = "\"";
        s += v.strings[0];
        s += '"';
        return s;
    }
    return {};
}

// ---- GraphicsState -----------------------------------------------------------------------

GraphicsState::GraphicsState() = default;

void GraphicsState::push(Saved::Kind kind, Block block) {
    Saved s{kind, block, std::nullopt};
    if (kind == Saved::OptionsAndAttributes) s.options = m_options;
    if (kind != Saved::TransformOnly) m_attributes.push_back(m_attributes.back());
    m_transforms.push_back(m_transforms.back());
    m_saved.push_back(std::move(s));
    ++m_openSaved[static_cast<std::size_t>(block)];
}

AttributeState& GraphicsState::writableAttributes() {
    std::shared_ptr<AttributeState>& top = m_attributes.back();
    if (top.use_count() > 1) top = std::make_shared<AttributeState>(*top);
    return *top;
}

void GraphicsState::pop(Block block) {
    if (m_openSaved[static_cast<std::size_t>(block)] == 0) return;
    while (!m_saved.empty()) {
        Saved s = std::move(m_saved.back());
        m_saved.pop_back();
        --m_openSaved[static_cast<std::size_t>(s.block)];
        if (s.kind != Saved::TransformOnly && m_attributes.size() > 1) m_attributes.pop_back();
        if (m_transforms.size() > 1) m_transforms.pop_back();
        if (s.options) m_options = *s.options;
        if (s.block == block) break;
    }
}

Matrix4 GraphicsState::objectToCamera() const {
    if (m_worldDepth > 0) return ctm() * m_worldToCamera;
    return ctm();
}

const Matrix4* GraphicsState::coordinateSystem(std::string_view name) const {
    auto it = m_coordinateSystems.find(name);
    return it == m_coordinateSystems.end() ? nullptr : &it->second;
}
const HandleInfo* GraphicsState::object(const std::string& key) const {
    auto it = m_objects.find(key);
    return it == m_objects.end() ? nullptr : &it->second;
}
const HandleInfo* GraphicsState::light(const std::string& key) const {
    auto it = m_lights.find(key);
    return it == m_lights.end() ? nullptr : &it->second;
}
bool GraphicsState::hasInlineArchive(std::string_view name) const {
    return m_inlineArchives.find(name) != m_inlineArchives.end();
}

namespace {
float f(const Call& c, std::size_t arg, std::size_t i = 0) {
    if (arg >= c.args.size()) return 0;
    const Value& v = c.args[arg];
    if (i < v.floats.size()) return v.floats[i];
    if (i < v.ints.size()) return static_cast<float>(v.ints[i]);
    return 0;
}
std::int32_t n(const Call& c, std::size_t arg) {
    if (arg >= c.args.size()) return 0;
    const Value& v = c.args[arg];
    if (!v.ints.empty()) return v.ints[0];
    // A float where an integer is meant: out of range (1e30, NaN) the cast would be undefined.
    if (!v.floats.empty())
        return std::fabs(v.floats[0]) < 2e9f ? static_cast<std::int32_t>(v.floats[0]) : 0;
    return 0;
}
std::string_view s(const Call& c, std::size_t arg) {
    if (arg >= c.args.size() || c.args[arg].strings.empty()) return {};
    return c.args[arg].strings[0];
}
bool has(const Call& c, std::size_t arg, std::size_t count) {
    return arg < c.args.size() && c.args[arg].size() >= count && !c.args[arg].isString();
}
// A matrix is read from the floats themselves (has() also counts integers).
bool hasFloats(const Call& c, std::size_t arg, std::size_t count) {
    return arg < c.args.size() && c.args[arg].floats.size() >= count;
}
}  // namespace

void GraphicsState::apply(const Call& c) {
    const RequestInfo& info = c.info();
    // Inside an inline archive definition requests are recorded, not executed.
    if (m_archiveDepth > 0) {
        if (c.id == RequestId::ArchiveBegin) ++m_archiveDepth;
        if (c.id == RequestId::ArchiveEnd) --m_archiveDepth;
        return;
    }
    // Written through attr(), so a request that leaves the attributes alone copies nothing.
    const auto attr = [this]() -> AttributeState& { return writableAttributes(); };
    switch (c.id) {
    // -- structure
    case RequestId::FrameBegin:
        ++m_frameDepth;
        m_scopes.push_back(++m_scopeSerial);
        push(Saved::OptionsAndAttributes, Block::Frame);
        break;
    case RequestId::FrameEnd:
        if (m_frameDepth > 0) {
            --m_frameDepth;
            if (!m_scopes.empty()) m_scopes.pop_back();
        }
        pop(Block::Frame);
        break;
    case RequestId::WorldBegin:
        ++m_worldDepth;
        ++m_worldSerial;
        m_scopes.push_back(++m_scopeSerial);
        m_worldToCamera = ctm();
        if (Matrix4 inverse; invert(m_worldToCamera, inverse)) m_cameraToWorld = inverse;
        else m_cameraToWorld.reset();
        m_coordinateSystems["camera"] = m_cameraToWorld.value_or(Matrix4{});
        m_coordinateSystems["world"] = Matrix4{};
        push(Saved::Attributes, Block::World);
        m_transforms.back() = Matrix4{};
        break;
    case RequestId::WorldEnd:
        if (m_worldDepth > 0) {
            --m_worldDepth;
            // The world's lights end with it (objects may be instanced again later).
            const std::uint32_t scope = handleScope();
            for (auto it = m_lights.begin(); it != m_lights.end();)
                it = it->second.scope == scope ? m_lights.erase(it) : std::next(it);
            if (!m_scopes.empty()) m_scopes.pop_back();
        }
        pop(Block::World);
        break;
    case RequestId::AttributeBegin:
    case RequestId::SolidBegin:
        push(Saved::Attributes, info.block);
        break;
    case RequestId::ObjectBegin:
        ++m_objectDepth;
        if (!c.args.empty()) m_objects[handleKey(c.args[0])] = HandleInfo{c.range, handleScope()};
        push(Saved::Attributes, Block::Object);
        break;
    case RequestId::ObjectEnd:
        if (m_objectDepth > 0) --m_objectDepth;
        pop(Block::Object);
        break;
    case RequestId::TransformBegin:
        push(Saved::TransformOnly, Block::Transform);
        break;
    case RequestId::AttributeEnd:
    case RequestId::TransformEnd:
    case RequestId::SolidEnd:
        pop(info.block);
        break;
    case RequestId::ArchiveBegin:
        if (!c.args.empty() && !c.args[0].strings.empty())
            m_inlineArchives.emplace(c.args[0].strings[0]);
        m_archiveDepth = 1;
        break;
    case RequestId::Declare:
        if (c.args.size() >= 2 && !c.args[0].strings.empty() && !c.args[1].strings.empty())
            if (auto spec = parseTypeSpec(c.args[1].strings[0]))
                m_declarations.declare(c.args[0].strings[0], *spec, c.range);
        break;
    // -- options
    case RequestId::Format:
        if (c.args.size() >= 3) {
            m_options.xResolution = n(c, 0);
            m_options.yResolution = n(c, 1);
            m_options.pixelAspect = f(c, 2);
        }
        break;
    case RequestId::FrameAspectRatio:
        if (has(c, 0, 1)) m_options.frameAspect = f(c, 0);
        break;
    case RequestId::ScreenWindow:
        if (has(c, 0, 4)) m_options.screenWindow = std::array<float, 4>{f(c, 0, 0), f(c, 0, 1), f(c, 0, 2), f(c, 0, 3)};
        break;
    case RequestId::CropWindow:
        if (has(c, 0, 4)) m_options.cropWindow = {f(c, 0, 0), f(c, 0, 1), f(c, 0, 2), f(c, 0, 3)};
        break;
    case RequestId::Projection:
        if (!c.args.empty()) {
            m_options.projection = std::string(s(c, 0));
            m_options.fov = 90;
            if (const Param* p = c.param("fov"); p && !p->value.floats.empty())
                m_options.fov = p->value.floats[0];
        }
        break;
    case RequestId::Clipping:
        if (c.args.size() >= 2) {
            m_options.nearClip = f(c, 0);
            m_options.farClip = f(c, 1);
        }
        break;
    case RequestId::PixelSamples:
        if (c.args.size() >= 2) {
            m_options.pixelSamplesX = f(c, 0);
            m_options.pixelSamplesY = f(c, 1);
        }
        break;
    case RequestId::PixelFilter:
        if (c.args.size() >= 3) {
            m_options.pixelFilter = std::string(s(c, 0));
            m_options.filterWidthX = f(c, 1);
            m_options.filterWidthY = f(c, 2);
        }
        break;
    case RequestId::Exposure:
        if (c.args.size() >= 2) {
            m_options.exposureGain = f(c, 0);
            m_options.exposureGamma = f(c, 1);
        }
        break;
    case RequestId::Shutter:
        if (c.args.size() >= 2) {
            m_options.shutterOpen = f(c, 0);
            m_options.shutterClose = f(c, 1);
        }
        break;
    case RequestId::DepthOfField:
        if (c.args.size() >= 3) {
            m_options.fStop = f(c, 0);
            m_options.focalLength = f(c, 1);
            m_options.focalDistance = f(c, 2);
        } else {
            m_options.fStop = 1e38f;
        }
        break;
    case RequestId::RelativeDetail:
        if (has(c, 0, 1)) m_options.relativeDetail = f(c, 0);
        break;
    case RequestId::Hider:
        m_options.hider = std::string(s(c, 0));
        break;
    case RequestId::Display:
        if (c.args.size() >= 3) {
            m_options.displayName = std::string(s(c, 0));
            m_options.displayType = std::string(s(c, 1));
            m_options.displayMode = std::string(s(c, 2));
        }
        break;
    case RequestId::ColorSamples:
        if (const std::optional<std::uint32_t> n = colorSamplesOf(c)) {
            m_options.colorSamples = *n;
            attr().color.assign(m_options.colorSamples, 1.f);
            attr().opacity.assign(m_options.colorSamples, 1.f);
        }
        break;
    // -- attributes
    case RequestId::Color:
    case RequestId::Opacity:
        if (!c.args.empty() && !c.args[0].floats.empty()) {
            auto& dst = c.id == RequestId::Color ? attr().color : attr().opacity;
            dst.assign(c.args[0].floats.begin(), c.args[0].floats.end());
        }
        break;
    case RequestId::Surface: attr().surface = std::string(s(c, 0)); break;
    case RequestId::Displacement: attr().displacement = std::string(s(c, 0)); break;
    case RequestId::Atmosphere: attr().atmosphere = std::string(s(c, 0)); break;
    case RequestId::ShadingRate:
        if (has(c, 0, 1)) attr().shadingRate = f(c, 0);
        break;
    case RequestId::ShadingInterpolation: attr().shadingInterpolation = std::string(s(c, 0)); break;
    case RequestId::Matte: attr().matte = n(c, 0) != 0; break;
    case RequestId::Orientation: {
        const std::string_view o = s(c, 0);
        if (o == "outside") attr().orientation = Orientation::Outside;
        else if (o == "inside") attr().orientation = Orientation::Inside;
        else if (o == "lh") attr().orientation = Orientation::LeftHanded;
        else if (o == "rh") attr().orientation = Orientation::RightHanded;
        break;
    }
    case RequestId::ReverseOrientation:
        switch (attr().orientation) {
        case Orientation::Outside: attr().orientation = Orientation::Inside; break;
        case Orientation::Inside: attr().orientation = Orientation::Outside; break;
        case Orientation::LeftHanded: attr().orientation = Orientation::RightHanded; break;
        case Orientation::RightHanded: attr().orientation = Orientation::LeftHanded; break;
        }
        break;
    case RequestId::Sides: attr().sides = n(c, 0); break;
    case RequestId::Basis:
        if (c.args.size() >= 4) {
            attr().uBasis = c.args[0].isString() ? std::string(s(c, 0)) : std::string("(matrix)");
            attr().vBasis = c.args[2].isString() ? std::string(s(c, 2)) : std::string("(matrix)");
            attr().uStep = n(c, 1);
            attr().vStep = n(c, 3);
        }
        break;
    case RequestId::TextureCoordinates:
        if (has(c, 0, 8))
            for (std::size_t i = 0; i < 8; ++i) attr().textureCoordinates[i] = f(c, 0, i);
        break;
    case RequestId::LightSource:
    case RequestId::AreaLightSource:
    case RequestId::Light:
        if (c.args.size() >= 2) {
            const std::string key = handleKey(c.args[1]);
            m_lights[key] = HandleInfo{c.range, handleScope()};
            attr().lightsOn.insert(key);
        }
        break;
    case RequestId::Illuminate:
        if (c.args.size() >= 2) {
            const std::string key = handleKey(c.args[0]);
            if (n(c, 1) != 0) attr().lightsOn.insert(key);
            else attr().lightsOn.erase(key);
        }
        break;
    // -- transformations
    case RequestId::Identity:
        m_transforms.back() = Matrix4{};
        break;
    case RequestId::Transform:
        if (hasFloats(c, 0, 16)) m_transforms.back() = Matrix4::fromFloats(c.args[0].floats.data());
        break;
    case RequestId::ConcatTransform:
        if (hasFloats(c, 0, 16)) transform(Matrix4::fromFloats(c.args[0].floats.data()));
        break;
    case RequestId::Perspective:
        if (has(c, 0, 1)) transform(Matrix4::perspective(f(c, 0)));
        break;
    case RequestId::Translate:
        if (c.args.size() >= 3) transform(Matrix4::translate(f(c, 0), f(c, 1), f(c, 2)));
        break;
    case RequestId::Rotate:
        if (c.args.size() >= 4) transform(Matrix4::rotate(f(c, 0), f(c, 1), f(c, 2), f(c, 3)));
        break;
    case RequestId::Scale:
        if (c.args.size() >= 3) transform(Matrix4::scale(f(c, 0), f(c, 1), f(c, 2)));
        break;
    case RequestId::Skew:
        if (has(c, 0, 7))
            transform(Matrix4::skew(f(c, 0, 0), {f(c, 0, 1), f(c, 0, 2), f(c, 0, 3)},
                                    {f(c, 0, 4), f(c, 0, 5), f(c, 0, 6)}));
        break;
    case RequestId::CoordinateSystem:
    case RequestId::ScopedCoordinateSystem:
        if (!s(c, 0).empty()) m_coordinateSystems[std::string(s(c, 0))] = ctm();
        break;
    case RequestId::CoordSysTransform:
        if (const Matrix4* m = coordinateSystem(s(c, 0))) m_transforms.back() = *m;
        break;
    default:
        // Blocks without saved state (Motion, If, Resource, Edit*) and requests with no
        // effect on the state kept here.
        break;
    }
}

}  // namespace rib
