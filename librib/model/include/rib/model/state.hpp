// SPDX-License-Identifier: Apache-2.0
// The RenderMan graphics state fed by Calls: options, attribute and transform stacks, CTM.
//
// Entry point: GraphicsState::apply(const Call&) (or use it as a RequestHandler). It keeps
// the state a renderer keeps (§4, §7, §8 of the facts) and never reports anything: the
// validator (librib::check) judges requests, this class only records their effect, and is
// lenient about malformed input (an End with nothing open is ignored, bad arguments leave
// the state unchanged).
//
// Conventions (§8.4): points are row vectors, p' = p · M; every transformation request
// pre-multiplies, CTM = T · CTM (rib/model/matrix.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "rib/declare.hpp"
#include "rib/handler.hpp"
#include "rib/model/matrix.hpp"

namespace rib {

enum class Orientation : std::uint8_t { Outside, Inside, LeftHanded, RightHanded };
std::string_view toString(Orientation);

/// Option state (§7.1 defaults).
struct OptionState {
    std::int32_t xResolution = 640, yResolution = 480;
    float pixelAspect = 1.f;
    std::optional<float> frameAspect;                 ///< unset: derived at WorldBegin
    std::optional<std::array<float, 4>> screenWindow; ///< unset: derived at WorldBegin
    std::array<float, 4> cropWindow{0, 1, 0, 1};
    std::string projection = "orthographic";
    float fov = 90.f;
    float nearClip = 1e-10f, farClip = 1e38f;          ///< RI_EPSILON, RI_INFINITY
    float pixelSamplesX = 2, pixelSamplesY = 2;
    std::string pixelFilter = "gaussian";
    float filterWidthX = 2, filterWidthY = 2;
    float exposureGain = 1, exposureGamma = 1;
    float shutterOpen = 0, shutterClose = 0;
    float fStop = 1e38f, focalLength = 1, focalDistance = 1;
    float relativeDetail = 1;
    std::string hider = "hidden";
    std::uint32_t colorSamples = 3;
    std::string displayName, displayType, displayMode;

    /// FrameAspectRatio as set, or xres · pixelaspect / yres.
    float effectiveFrameAspect() const;
    /// ScreenWindow as set, or (-a, a, -1, 1) for a >= 1, (-1, 1, -1/a, 1/a) otherwise.
    std::array<float, 4> effectiveScreenWindow() const;
};

/// Attribute state (§7.2 defaults), without the transform (kept on its own stack).
struct AttributeState {
    std::vector<float> color{1, 1, 1};
    std::vector<float> opacity{1, 1, 1};
    std::string surface, displacement, atmosphere;
    float shadingRate = 1;
    std::string shadingInterpolation = "constant";
    bool matte = false;
    Orientation orientation = Orientation::Outside;
    std::int32_t sides = 2;
    std::string uBasis = "bezier", vBasis = "bezier";
    std::int32_t uStep = 3, vStep = 3;
    std::array<float, 8> textureCoordinates{0, 0, 1, 0, 0, 1, 1, 1};
    std::set<std::string> lightsOn;   ///< handle keys (see handleKey)
};

/// The key under which a handle (int or string Value) is stored: "7" or "\"name\"", so
/// the integer 7 and the string "7" stay different handles, as in RIB.
std::string handleKey(const Value& v);

/// What the graphics state knows about a defined object or light.
struct HandleInfo {
    SourceRange definedAt;
    std::uint32_t scope = 0;   ///< serial of the World (or top level) that defined it
};

class GraphicsState : public RequestHandler {
public:
    GraphicsState();

    /// Applies one request's effect on the state.
    void apply(const Call& c);
    void request(const Call& c) override { apply(c); }

    const OptionState& options() const { return m_options; }
    const AttributeState& attributes() const { return *m_attributes.back(); }
    /// Current transformation: world->camera before WorldBegin, object->world inside.
    const Matrix4& ctm() const { return m_transforms.back(); }
    /// World-to-camera transform saved at WorldBegin (identity before).
    const Matrix4& worldToCamera() const { return m_worldToCamera; }
    /// Its inverse (camera-to-world), nullopt if the camera transform is singular.
    const std::optional<Matrix4>& cameraToWorld() const { return m_cameraToWorld; }
    /// Object->camera: CTM · world->camera inside World; the CTM outside.
    Matrix4 objectToCamera() const;

    bool inWorld() const { return m_worldDepth > 0; }
    bool inFrame() const { return m_frameDepth > 0; }
    std::uint32_t worldCount() const { return m_worldSerial; }
    std::uint32_t colorSamples() const { return m_options.colorSamples; }
    std::size_t attributeDepth() const { return m_attributes.size() - 1; }
    std::size_t transformDepth() const { return m_transforms.size() - 1; }

    /// Declare'd names over the predefined declarations (global, never popped; §5.1).
    const DeclarationTable& declarations() const { return m_declarations; }

    /// Named coordinate systems (CoordinateSystem, plus "world" and "camera" at WorldBegin).
    const Matrix4* coordinateSystem(std::string_view name) const;
    const HandleInfo* object(const std::string& key) const;
    const HandleInfo* light(const std::string& key) const;
    /// Inline archives defined with ArchiveBegin.
    bool hasInlineArchive(std::string_view name) const;
    /// The current handle scope: a serial per Frame and World block, 0 at top level.
    std::uint32_t handleScope() const { return m_scopes.empty() ? 0 : m_scopes.back(); }

private:
    struct Saved {
        enum Kind : std::uint8_t { Attributes, TransformOnly, OptionsAndAttributes } kind;
        Block block;
        std::optional<OptionState> options;
    };
    void push(Saved::Kind, Block);
    /// The current attributes, copied first if an enclosing block shares them: a push
    /// shares the state (10^6 nested AttributeBegin cost no copies), a write copies once.
    AttributeState& writableAttributes();
    /// Pops down to and including the innermost saved `block`; nothing if none is open.
    void pop(Block);
    void transform(const Matrix4& t) { m_transforms.back() = t * m_transforms.back(); }

    OptionState m_options;
    std::vector<std::shared_ptr<AttributeState>> m_attributes{std::make_shared<AttributeState>()};
    std::vector<Matrix4> m_transforms{Matrix4{}};
    std::vector<Saved> m_saved;
    std::array<std::uint32_t, kBlockKinds> m_openSaved{};   ///< entries of m_saved per Block
    Matrix4 m_worldToCamera;
    std::optional<Matrix4> m_cameraToWorld = Matrix4{};
    std::map<std::string, Matrix4, std::less<>> m_coordinateSystems;
    std::map<std::string, HandleInfo, std::less<>> m_objects, m_lights;
    std::set<std::string, std::less<>> m_inlineArchives;
    DeclarationTable m_declarations;
    int m_worldDepth = 0, m_frameDepth = 0, m_archiveDepth = 0, m_objectDepth = 0;
    std::uint32_t m_worldSerial = 0;
    std::uint32_t m_scopeSerial = 0;
    std::vector<std::uint32_t> m_scopes;
};

}  // namespace rib
