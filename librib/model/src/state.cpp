// SPDX-License-Identifier: Apache-2.0
// GraphicsState: the effect of each request on options, attributes and transforms.
#include "rib/model/state.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <ostream>

namespace rib {

// ---- Matrix4 ---------------------------------------------------------------------------

Matrix4 Matrix4::fromFloats(const float* v) {
    Matrix4 r;
    for (std::size_t i = 0; i < 16; ++i) r.m[i] = static_cast<double>(v[i]);
    return r;
}

Matrix4 Matrix4::translate(double dx, double dy, double dz) {
    Matrix4 r;
    r(3, 0) = dx;
    r(3, 1) = dy;
    r(3, 2) = dz;
    return r;
}

Matrix4 Matrix4::scale(double sx, double sy, double sz) {
    Matrix4 r;
    r(0, 0) = sx;
    r(1, 1) = sy;
    r(2, 2) = sz;
    return r;
}

Matrix4 Matrix4::rotate(double degrees, double ax, double ay, double az) {
    const double len = std::sqrt(ax * ax + ay * ay + az * az);
    if (!(len > 0)) return {};
    ax /= len;
    ay /= len;
    az /= len;
    const double a = degrees * std::numbers::pi / 180.0;
    const double c = std::cos(a), s = std::sin(a), t = 1 - c;
    Matrix4 r;
    r(0, 0) = t * ax * ax + c;
    r(0, 1) = t * ax * ay + s * az;
    r(0, 2) = t * ax * az - s * ay;
    r(1, 0) = t * ax * ay - s * az;
    r(1, 1) = t * ay * ay + c;
    r(1, 2) = t * ay * az + s * ax;
    r(2, 0) = t * ax * az + s * ay;
    r(2, 1) = t * ay * az - s * ax;
    r(2, 2) = t * az * az + c;
    return r;
}

Matrix4 Matrix4::skew(double degrees, double d1x, double d1y, double d1z, double d2x, double d2y,
                      double d2z) {
    // Shear p' = p + k (p.b) a, with a = unit d2 and b = unit part of d1 orthogonal to a;
    // k turns d1 (at angle alpha from a) to alpha - theta.
    const double l2 = std::sqrt(d2x * d2x + d2y * d2y + d2z * d2z);
    const double l1 = std::sqrt(d1x * d1x + d1y * d1y + d1z * d1z);
    if (!(l1 > 0) || !(l2 > 0)) return {};
    const double a[3] = {d2x / l2, d2y / l2, d2z / l2};
    const double u[3] = {d1x / l1, d1y / l1, d1z / l1};
    const double par = u[0] * a[0] + u[1] * a[1] + u[2] * a[2];
    double b[3] = {u[0] - par * a[0], u[1] - par * a[1], u[2] - par * a[2]};
    const double perp = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    if (!(perp > 1e-12)) return {};
    for (double& x : b) x /= perp;
    const double alpha = std::atan2(perp, par);
    const double target = alpha - degrees * std::numbers::pi / 180.0;
    if (!(target > 0) || !(target < std::numbers::pi)) return {};
    const double k = std::cos(target) / std::sin(target) - par / perp;
    Matrix4 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) += k * b[i] * a[j];
    return r;
}

Matrix4 Matrix4::perspective(double fovDegrees) {
    const double f = std::tan(fovDegrees * std::numbers::pi / 360.0);
    Matrix4 r;
    r(2, 2) = f;
    r(2, 3) = f;
    r(3, 2) = -f;
    r(3, 3) = 0;
    return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += (*this)(i, k) * o(k, j);
            r(i, j) = s;
        }
    return r;
}

double Matrix4::determinant() const {
    const auto& a = m;
    const double s0 = a[0] * a[5] - a[4] * a[1], s1 = a[0] * a[6] - a[4] * a[2];
    const double s2 = a[0] * a[7] - a[4] * a[3], s3 = a[1] * a[6] - a[5] * a[2];
    const double s4 = a[1] * a[7] - a[5] * a[3], s5 = a[2] * a[7] - a[6] * a[3];
    const double c5 = a[10] * a[15] - a[14] * a[11], c4 = a[9] * a[15] - a[13] * a[11];
    const double c3 = a[9] * a[14] - a[13] * a[10], c2 = a[8] * a[15] - a[12] * a[11];
    const double c1 = a[8] * a[14] - a[12] * a[10], c0 = a[8] * a[13] - a[12] * a[9];
    return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

std::optional<Matrix4> Matrix4::inverse() const {
    // Gauss-Jordan with partial pivoting.
    double a[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            a[i][j] = (*this)(i, j);
            a[i][j + 4] = i == j ? 1 : 0;
        }
    for (int col = 0; col < 4; ++col) {
        int pivot = col;
        for (int r = col + 1; r < 4; ++r)
            if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
        if (!(std::fabs(a[pivot][col]) > 1e-300)) return std::nullopt;
        if (pivot != col)
            for (int j = 0; j < 8; ++j) std::swap(a[pivot][j], a[col][j]);
        const double p = a[col][col];
        for (int j = 0; j < 8; ++j) a[col][j] /= p;
        for (int r = 0; r < 4; ++r) {
            if (r == col) continue;
            const double f = a[r][col];
            if (f == 0) continue;
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[col][j];
        }
    }
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r(i, j) = a[i][j + 4];
    if (!r.isFinite()) return std::nullopt;
    return r;
}

bool Matrix4::isFinite() const {
    for (double v : m)
        if (!std::isfinite(v)) return false;
    return true;
}

bool Matrix4::isAffine() const {
    return m[3] == 0 && m[7] == 0 && m[11] == 0 && m[15] == 1;
}

double Matrix4::conditionRatio() const {
    const int n = isAffine() ? 3 : 4;
    double bound = 1;
    for (int i = 0; i < n; ++i) {
        double s = 0;
        for (int j = 0; j < n; ++j) s += (*this)(i, j) * (*this)(i, j);
        bound *= std::sqrt(s);
    }
    if (!(bound > 0)) return 0;
    double det;
    if (n == 3) {
        const auto& a = *this;
        det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
              a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
              a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    } else {
        det = determinant();
    }
    return std::fabs(det) / bound;
}

std::array<double, 3> Matrix4::transformPoint(double x, double y, double z) const {
    const auto& a = *this;
    const double rx = x * a(0, 0) + y * a(1, 0) + z * a(2, 0) + a(3, 0);
    const double ry = x * a(0, 1) + y * a(1, 1) + z * a(2, 1) + a(3, 1);
    const double rz = x * a(0, 2) + y * a(1, 2) + z * a(2, 2) + a(3, 2);
    const double rw = x * a(0, 3) + y * a(1, 3) + z * a(2, 3) + a(3, 3);
    if (rw != 1 && rw != 0) return {rx / rw, ry / rw, rz / rw};
    return {rx, ry, rz};
}

std::ostream& operator<<(std::ostream& os, const Matrix4& mat) {
    os << '[';
    for (std::size_t i = 0; i < 16; ++i) {
        char buf[32];
        auto res = std::to_chars(buf, buf + sizeof buf, mat.m[i]);
        if (i) os << ' ';
        os << std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
    }
    return os << ']';
}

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
        m_cameraToWorld = m_worldToCamera.inverse();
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
        if (!s(c, 0).empty() || !c.args.empty()) {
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
        if (!c.args.empty() && c.args[0].size() >= 3 && c.args[0].size() % 3 == 0) {
            m_options.colorSamples = static_cast<std::uint32_t>(c.args[0].size() / 3);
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
        if (c.args.size() >= 2) {
            const std::string key = handleKey(c.args[1]);
            m_lights[key] = HandleInfo{c.range, handleScope()};
            attr().lightsOn.insert(key);
        }
        break;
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
        if (has(c, 0, 16)) m_transforms.back() = Matrix4::fromFloats(c.args[0].floats.data());
        break;
    case RequestId::ConcatTransform:
        if (has(c, 0, 16) && c.args[0].floats.size() >= 16) transform(Matrix4::fromFloats(c.args[0].floats.data()));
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
            transform(Matrix4::skew(f(c, 0, 0), f(c, 0, 1), f(c, 0, 2), f(c, 0, 3), f(c, 0, 4),
                                    f(c, 0, 5), f(c, 0, 6)));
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
