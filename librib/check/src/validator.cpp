// SPDX-License-Identifier: Apache-2.0
// The validator: nesting, context, arguments, declarations, value counts, values, handles,
// references and profiles (facts §3-§6, Appendix B).
#include "rib/check/validator.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "rib/check/suppress.hpp"
#include "rib/checked.hpp"
#include "rib/model/counts.hpp"
#include "rib/declare.hpp"
#include "rib/model/matrix.hpp"

namespace rib {

std::string_view toString(Profile p) {
    switch (p) {
    case Profile::Default: return "default";
    case Profile::RiSpec: return "rispec";
    case Profile::Prman: return "prman";
    }
    return "default";
}

std::optional<Profile> parseProfile(std::string_view s) {
    if (s == "default") return Profile::Default;
    if (s == "rispec") return Profile::RiSpec;
    if (s == "prman") return Profile::Prman;
    return std::nullopt;
}

static_assert(static_cast<std::size_t>(Block::EditAttribute) + 1 == kBlockKinds);

namespace {

using Names = std::span<const std::string_view>;

constexpr std::string_view kProjections[] = {"perspective", "orthographic", "PxrPerspective", "PxrCamera",
                                "PxrOrthographic", "PxrCylinderCamera", "PxrSphereCamera",
                                "fisheye", "null"};
constexpr std::string_view kOrientations[] = {"outside", "inside", "lh", "rh"};
constexpr std::string_view kShadingInterpolation[] = {"constant", "smooth"};
constexpr std::string_view kSolidOps[] = {"primitive", "union", "intersection", "difference"};
constexpr std::string_view kPatchTypes[] = {"bilinear", "bicubic"};
constexpr std::string_view kWraps[] = {"periodic", "nonperiodic"};
constexpr std::string_view kCurveTypes[] = {"linear", "cubic"};
constexpr std::string_view kTextureWraps[] = {"periodic", "clamp", "black"};
constexpr std::string_view kErrorHandlers[] = {"ignore", "print", "abort"};
constexpr std::string_view kBases[] = {"bezier", "b-spline", "catmull-rom", "hermite", "power", "linear"};
constexpr std::string_view kFilters[] = {"box", "triangle", "catmull-rom", "gaussian", "sinc", "mitchell",
                            "bessel", "disk", "blackman-harris", "separable-catmull-rom",
                            "lanczos", "separable-gaussian", "separable-box",
                            "separable-triangle", "separable-sinc"};
constexpr std::string_view kHiders[] = {"hidden", "paint", "null", "raytrace", "stochastic", "photon",
                           "zbuffer", "depthmask", "opengl", "bake"};
constexpr std::string_view kSchemes[] = {"catmull-clark", "loop", "bilinear"};
constexpr std::string_view kSubdivTags[] = {"hole", "crease", "corner", "interpolateboundary",
                               "facevaryinginterpolateboundary", "facevaryingpropagatecorners",
                               "creasemethod", "smoothtriangles", "edit", "vertexedit",
                               "edgeedit", "faceedit", "stitch", "smoothcreasecorners",
                               "fixedtriangulation"};
constexpr std::string_view kApproximations[] = {"flatness", "motionfactor", "focusfactor", "tesselation"};
constexpr std::string_view kProcedurals[] = {"DelayedReadArchive", "RunProgram", "DynamicLoad"};

bool contains(Names set, std::string_view s) {
    return std::find(set.begin(), set.end(), s) != set.end();
}

/// The closest name of `set` within the did-you-mean distance, or empty.
std::string_view closest(Names set, std::string_view s) {
    std::string_view best;
    std::size_t bestDistance = s.size() <= 3 ? 1 : (s.size() <= 6 ? 2 : 3);
    bestDistance += 1;
    for (std::string_view c : set) {
        const std::size_t d = editDistance(s, c, 4, true);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    return best;
}

std::string q(std::string_view s) {
    std::string r = "'";
    r += s;
    r += '\'';
    return r;
}

std::string num(double v) {
    char buf[40];
    const float fv = static_cast<float>(v);
    auto r = (static_cast<double>(fv) == v) ? std::to_chars(buf, buf + sizeof buf, fv)
                                            : std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string list(Names set) {
    std::string r;
    for (std::string_view s : set) {
        if (!r.empty()) r += ", ";
        r += q(s);
    }
    return r;
}

bool isAbsolutePath(std::string_view p) {
    if (p.empty()) return false;
    if (p[0] == '/' || p[0] == '\\') return true;
    return p.size() >= 2 && p[1] == ':' &&
           ((p[0] >= 'a' && p[0] <= 'z') || (p[0] >= 'A' && p[0] <= 'Z'));
}

struct OpenBlock {
    Block block;
    RequestId id;
    SourceRange range;
    std::size_t scope = 0;          // 1 + index of the innermost state-scoping block at or below, 0 if none
    std::string op{};               // SolidBegin operation
    // Motion blocks
    std::size_t times = 0;
    std::size_t count = 0;
    std::optional<RequestId> firstId{};
    SourceRange firstRange{};
    std::vector<std::string> firstParams{};
    std::vector<std::size_t> firstArgSizes{};
    bool mixedReported = false;
};

struct Declared {
    SourceRange at;
    TypeSpec spec;
    bool used = false;
};

}  // namespace

struct Validator::Impl {
    Impl(Validator& self, DiagnosticEngine& d, ValidatorOptions o)
        : owner(self), diags(d), options(std::move(o)), search(options.search) {
        if (options.fragment) fragment = *options.fragment;
    }

    Validator& owner;
    DiagnosticEngine& diags;
    ValidatorOptions options;
    ArchiveSearch search;
    GraphicsState state;
    std::vector<OpenBlock> blocks;
    /// Indices into `blocks` per Block kind, innermost last: every question about the open
    /// blocks is O(1), however deep the nesting.
    std::array<std::vector<std::size_t>, kBlockKinds> openAt;
    struct Hash {
        using is_transparent = void;
        std::size_t operator()(std::string_view v) const noexcept { return std::hash<std::string_view>{}(v); }
    };
    std::unordered_map<std::string, Declared, Hash, std::equal_to<>> declared;
    std::set<std::pair<FileId, std::string>> reportedReferences;
    std::optional<bool> fragment;   // nullopt: not decided yet
    int inputDepth = 0;
    SourceRange lastRange;
    bool finished = false;

    // ---- helpers -----------------------------------------------------------------------
    static SourceRange at(const Value& v, const Call& c) { return v.range.valid() ? v.range : c.range; }
    static SourceRange at(const Param& p, const Call& c) {
        return p.tokenRange.valid() ? p.tokenRange : (p.value.range.valid() ? p.value.range : c.range);
    }
    void report(DiagCode code, const SourceRange& r, std::string msg, std::vector<DiagnosticNote> notes = {}) {
        diags.report(code, r, std::move(msg), std::move(notes));
    }
    static float fl(const Call& c, std::size_t arg, std::size_t i = 0) {
        if (arg >= c.args.size()) return 0;
        const Value& v = c.args[arg];
        if (i < v.floats.size()) return v.floats[i];
        if (i < v.ints.size()) return static_cast<float>(v.ints[i]);
        return 0;
    }
    static bool hasFloats(const Call& c, std::size_t arg, std::size_t n) {
        return arg < c.args.size() && c.args[arg].isNumeric() && c.args[arg].size() >= n;
    }
    static std::string_view str(const Call& c, std::size_t arg) {
        if (arg >= c.args.size() || c.args[arg].strings.empty()) return {};
        return c.args[arg].strings[0];
    }
    static std::span<const std::int32_t> ints(const Call& c, std::size_t arg) {
        if (arg >= c.args.size()) return {};
        return c.args[arg].ints;
    }

    bool inBlock(Block b) const { return !openAt[static_cast<std::size_t>(b)].empty(); }
    bool inWorld() const { return inBlock(Block::World); }
    bool worldLike() const { return inWorld() || fragment.value_or(false); }
    const OpenBlock* innermost(Block b) const {
        const auto& at = openAt[static_cast<std::size_t>(b)];
        return at.empty() ? nullptr : &blocks[at.back()];
    }
    /// The innermost block that scopes state: If, Resource and Archive blocks do not.
    const OpenBlock* innermostScope() const {
        return blocks.empty() || blocks.back().scope == 0 ? nullptr : &blocks[blocks.back().scope - 1];
    }
    void openBlock(OpenBlock o) {
        const bool scopes = o.block != Block::If && o.block != Block::Resource && o.block != Block::Archive;
        o.scope = scopes ? blocks.size() + 1 : (blocks.empty() ? 0 : blocks.back().scope);
        openAt[static_cast<std::size_t>(o.block)].push_back(blocks.size());
        blocks.push_back(std::move(o));
    }
    /// Closes the open blocks from index `keep` on.
    void closeBlocksFrom(std::size_t keep) {
        while (blocks.size() > keep) {
            openAt[static_cast<std::size_t>(blocks.back().block)].pop_back();
            blocks.pop_back();
        }
    }
    std::vector<DiagnosticNote> openedHere(const OpenBlock& o, std::string_view what = {}) const {
        std::string msg = what.empty() ? std::string(toString(o.block)) + " block opened here"
                                       : std::string(what);
        return {DiagnosticNote{o.range, msg}};
    }

    // ---- the request ---------------------------------------------------------------------
    void request(const Call& c) {
        const RequestInfo& info = c.info();
        lastRange = c.range;
        decideMode(c);
        const bool recording = inBlock(Block::Archive) && c.id != RequestId::ArchiveEnd;
        if (!recording) {
            checkContext(c, info);
            checkMotion(c, info);
        }
        checkProfile(c, info);
        checkValues(c);
        checkParams(c, info);
        if (!recording) {
            checkArguments(c);
            checkHandles(c);
            if (info.category == Category::Geometry) checkPrimitive(c);
        }
        nesting(c, info);
        state.apply(c);
    }

    void decideMode(const Call& c) {
        if (c.id == RequestId::WorldBegin || c.id == RequestId::FrameBegin) {
            fragment = false;
            return;
        }
        if (fragment) return;
        switch (c.id) {
        case RequestId::version: case RequestId::Declare: case RequestId::ErrorHandler:
        case RequestId::ReadArchive: case RequestId::ArchiveBegin: case RequestId::ArchiveEnd:
        case RequestId::IfBegin: case RequestId::ElseIf: case RequestId::Else:
        case RequestId::IfEnd: case RequestId::System: case RequestId::Option:
            return;   // says nothing about where the file will be read
        default: break;
        }
        if (inBlock(Block::Archive)) return;
        const RequestInfo& info = c.info();
        fragment = !(info.context == Context::Opt || info.category == Category::Option);
    }

    // ---- nesting ---------------------------------------------------------------------------
    void nesting(const Call& c, const RequestInfo& info) {
        if (info.block == Block::None) return;
        if (info.role == BlockRole::Begin) {
            OpenBlock o{info.block, c.id, c.range};
            if (c.id == RequestId::SolidBegin) o.op = std::string(str(c, 0));
            if (c.id == RequestId::MotionBegin && !c.args.empty()) o.times = c.args[0].size();
            openBlock(std::move(o));
            return;
        }
        if (info.role == BlockRole::Else) return;   // checked as context (InIf)
        // End: find the innermost open block of this kind.
        if (blocks.empty()) {
            // Fragments legitimately close blocks their includer opened (AQ relaxed mode).
            if (!fragment.value_or(false))
                report(DiagCode::UnmatchedEnd, c.nameRange.valid() ? c.nameRange : c.range,
                       std::string(info.name) + " without a matching " + beginName(info.block));
            return;
        }
        if (blocks.back().block == info.block) {
            finishBlock(blocks.back(), c);
            closeBlocksFrom(blocks.size() - 1);
            return;
        }
        const OpenBlock* match = innermost(info.block);
        if (!match) {
            report(DiagCode::UnmatchedEnd, c.nameRange.valid() ? c.nameRange : c.range,
                   std::string(info.name) + " without a matching " + beginName(info.block) +
                       " (innermost open block is " + std::string(requestName(blocks.back().id)) + ")",
                   openedHere(blocks.back()));
            return;
        }
        // Crossed blocks: report the blocks closed implicitly, then recover by closing them.
        const OpenBlock& inner = blocks.back();
        std::vector<DiagnosticNote> notes = openedHere(inner, std::string(requestName(inner.id)) + " opened here");
        notes.push_back(DiagnosticNote{match->range, std::string(requestName(match->id)) + " opened here"});
        report(DiagCode::MismatchedEnd, c.nameRange.valid() ? c.nameRange : c.range,
               std::string(info.name) + " closes " + std::string(requestName(match->id)) + " but " +
                   std::string(requestName(inner.id)) + " is still open",
               std::move(notes));
        const std::size_t keep = static_cast<std::size_t>(match - blocks.data());
        finishBlock(blocks[keep], c);
        closeBlocksFrom(keep);
    }

    static std::string beginName(Block b) {
        switch (b) {
        case Block::Frame: return "FrameBegin";
        case Block::World: return "WorldBegin";
        case Block::Attribute: return "AttributeBegin";
        case Block::Transform: return "TransformBegin";
        case Block::Solid: return "SolidBegin";
        case Block::Object: return "ObjectBegin";
        case Block::Motion: return "MotionBegin";
        case Block::Archive: return "ArchiveBegin";
        case Block::If: return "IfBegin";
        case Block::Resource: return "ResourceBegin";
        case Block::Edit: return "EditBegin";
        case Block::EditWorld: return "EditWorldBegin";
        case Block::EditAttribute: return "EditAttributeBegin";
        case Block::None: break;
        }
        return "Begin";
    }

    void finishBlock(const OpenBlock& o, const Call& end) {
        if (o.block != Block::Motion) return;
        if (o.times > 0 && o.count != o.times && o.count > 0)
            report(DiagCode::MotionSampleCount, o.range,
                   "MotionBegin has " + std::to_string(o.times) + " time" + (o.times == 1 ? "" : "s") +
                       " but the block holds " + std::to_string(o.count) + " request" +
                       (o.count == 1 ? "" : "s"),
                   {DiagnosticNote{end.range, "MotionEnd here"}});
        else if (o.count == 0)
            report(DiagCode::MotionSampleCount, o.range, "Motion block holds no request",
                   {DiagnosticNote{end.range, "MotionEnd here"}});
    }

    // ---- context -------------------------------------------------------------------------
    void checkContext(const Call& c, const RequestInfo& info) {
        const SourceRange where = c.nameRange.valid() ? c.nameRange : c.range;
        const std::string name(info.name);
        const OpenBlock* motion = innermost(Block::Motion);
        const OpenBlock* object = innermost(Block::Object);
        switch (info.context) {
        case Context::Opt:
            if (inWorld()) {
                report(DiagCode::OptionInWorld, where,
                       "option " + name + " inside World; options are frozen at WorldBegin",
                       openedHere(*innermost(Block::World), "WorldBegin here"));
            } else if (motion) {
                report(DiagCode::InvalidInMotion, where, name + " cannot appear inside a Motion block",
                       openedHere(*motion));
            } else if (object) {
                report(DiagCode::InvalidInObject, where, "option " + name + " inside an Object block",
                       openedHere(*object));
            }
            break;
        case Context::Any: break;
        case Context::AnyNoMotion:
            if (motion && c.id == RequestId::MotionBegin)
                report(DiagCode::NestedBlock, where, "Motion blocks cannot nest", openedHere(*motion));
            else if (object && c.id == RequestId::ObjectBegin)
                report(DiagCode::NestedBlock, where, "Object blocks cannot nest", openedHere(*object));
            else if (motion)
                report(DiagCode::InvalidInMotion, where, name + " cannot appear inside a Motion block",
                       openedHere(*motion));
            break;
        case Context::AnyNoObject:
            if (object)
                report(DiagCode::InvalidInObject, where, name + " cannot be retained in an Object block",
                       openedHere(*object));
            break;
        case Context::Geo:
        case Context::GeoNoMotion: {
            if (!worldLike() && !object && !inBlock(Block::Archive)) {
                report(DiagCode::GeometryOutsideWorld, where,
                       "geometric primitive " + name + " outside World");
                break;
            }
            if (info.context == Context::GeoNoMotion && motion) {
                report(DiagCode::InvalidInMotion, where, name + " cannot appear inside a Motion block",
                       openedHere(*motion));
                break;
            }
            if (c.id == RequestId::SolidBegin) break;
            if (const OpenBlock* solid = innermost(Block::Solid); solid && solid->op != "primitive" &&
                                                                   info.category == Category::Geometry &&
                                                                   c.id != RequestId::ObjectInstance)
                report(DiagCode::GeometryInCsgOperation, where,
                       name + " directly inside SolidBegin " + q(solid->op) +
                           "; wrap it in SolidBegin \"primitive\"",
                       openedHere(*solid, "SolidBegin " + q(solid->op) + " opened here"));
            break;
        }
        case Context::Root:
            // Archives read in place start with their own `version` line.
            if (c.id == RequestId::version && inputDepth > 1) break;
            if (innermostScope()) {
                if (c.id == RequestId::FrameBegin &&
                    (blocks.back().block == Block::Frame || inBlock(Block::World) || inBlock(Block::Frame)))
                    report(DiagCode::NestedBlock, where,
                           inWorld() ? "FrameBegin inside World" : "Frame blocks cannot nest",
                           openedHere(innermost(Block::World) ? *innermost(Block::World) : *innermost(Block::Frame)));
                else
                    report(DiagCode::MisplacedRequest, where, name + " is only legal at top level",
                           openedHere(*innermostScope()));
            }
            break;
        case Context::RootOrFrame:
            if (c.id == RequestId::WorldBegin && inWorld())
                report(DiagCode::NestedBlock, where, "World blocks cannot nest",
                       openedHere(*innermost(Block::World)));
            // Houdini's prman output wraps the camera motion and the world in TransformBegin.
            else if (const OpenBlock* b = innermostScope(); b && b->block != Block::Frame && b->block != Block::Transform)
                report(DiagCode::MisplacedRequest, where, name + " is only legal at top level or directly inside a Frame",
                       openedHere(*b));
            break;
        case Context::InIf:
            if (blocks.empty() || blocks.back().block != Block::If)
                report(DiagCode::MisplacedRequest, where, name + " outside an IfBegin block");
            break;
        case Context::Anywhere:
        case Context::End:
            break;
        }
    }

    void checkMotion(const Call& c, const RequestInfo& info) {
        if (blocks.empty() || blocks.back().block != Block::Motion) return;
        if (info.role == BlockRole::End || c.id == RequestId::Declare) return;
        OpenBlock& m = blocks.back();
        ++m.count;
        std::vector<std::string> params;
        for (const Param& p : c.params) params.emplace_back(p.name);
        std::vector<std::size_t> sizes;
        for (const Value& v : c.args) sizes.push_back(v.size());
        if (!m.firstId) {
            m.firstId = c.id;
            m.firstRange = c.range;
            m.firstParams = std::move(params);
            m.firstArgSizes = std::move(sizes);
            return;
        }
        if (m.mixedReported) return;
        std::string why;
        if (*m.firstId != c.id)
            why = std::string(info.name) + " in a Motion block that started with " +
                  std::string(requestName(*m.firstId)) + "; every sample must be the same request";
        else if (params != m.firstParams)
            why = "motion sample of " + std::string(info.name) + " has different parameters than the first sample";
        else if (sizes != m.firstArgSizes && info.category == Category::Geometry)
            why = "motion sample of " + std::string(info.name) + " has different argument sizes than the first sample";
        if (!why.empty()) {
            m.mixedReported = true;
            report(DiagCode::MotionMixedRequests, c.nameRange.valid() ? c.nameRange : c.range, why,
                   {DiagnosticNote{m.firstRange, "first sample here"}});
        }
    }

    // ---- profile -----------------------------------------------------------------------------
    void checkProfile(const Call& c, const RequestInfo& info) {
        const SourceRange where = c.nameRange.valid() ? c.nameRange : c.range;
        switch (options.profile) {
        case Profile::Default: return;
        case Profile::RiSpec:
            if (info.origin == Origin::Prman || info.origin == Origin::Aqsis || info.origin == Origin::Pixie ||
                c.id == RequestId::Shader)
                report(DiagCode::ExtensionRequest, where,
                       std::string(info.name) + " is not part of RISpec 3.2 (" +
                           std::string(toString(info.origin)) + " extension)");
            return;
        case Profile::Prman:
            if (info.origin == Origin::PrmanRsl)
                report(DiagCode::RemovedRequest, where,
                       std::string(info.name) + " belongs to the RSL era; current RenderMan ignores it");
            else if (info.origin == Origin::Aqsis || info.origin == Origin::Pixie)
                report(DiagCode::ExtensionRequest, where,
                       std::string(info.name) + " is a " + std::string(toString(info.origin)) +
                           " extension that RenderMan does not know");
            return;
        }
    }

    // ---- values ----------------------------------------------------------------------------
    void checkValues(const Call& c) {
        for (std::size_t i = 0; i < c.args.size(); ++i) {
            const Value& v = c.args[i];
            for (std::size_t k = 0; k < v.floats.size(); ++k)
                if (!std::isfinite(v.floats[k])) {
                    report(DiagCode::NonFinite, at(v, c),
                           std::string(c.name()) + " argument " + std::to_string(i + 1) + " is " +
                               (std::isnan(v.floats[k]) ? "NaN" : "infinite") +
                               (v.floats.size() > 1 ? " (element " + std::to_string(k) + ")" : ""));
                    break;
                }
        }
        for (const Param& p : c.params)
            for (std::size_t k = 0; k < p.value.floats.size(); ++k)
                if (!std::isfinite(p.value.floats[k])) {
                    report(DiagCode::NonFinite, p.value.range.valid() ? p.value.range : at(p, c),
                           "parameter " + q(p.name) + " value " + std::to_string(k) + " is " +
                               (std::isnan(p.value.floats[k]) ? "NaN" : "infinite"));
                    break;
                }
    }

    // ---- parameter lists -----------------------------------------------------------------------
    /// The index of the first parameter named like params[i], if it comes before i. Past a
    /// few parameters the names are hashed: a request may carry 10^5 of them.
    std::optional<std::size_t> earlierParam(const Call& c, std::size_t i) {
        const std::string_view name = c.params[i].name;
        const bool hashed = c.params.size() > 16;
        if (hashed && i == 0) paramIndex.clear();
        if (name.empty()) return std::nullopt;
        if (!hashed) {
            for (std::size_t j = 0; j < i; ++j)
                if (c.params[j].name == name) return j;
            return std::nullopt;
        }
        const auto [it, fresh] = paramIndex.emplace(name, i);
        return fresh ? std::nullopt : std::optional<std::size_t>(it->second);
    }
    std::unordered_map<std::string_view, std::size_t> paramIndex;   // earlierParam's, for the current request

    void checkParams(const Call& c, const RequestInfo& info) {
        for (std::size_t i = 0; i < c.params.size(); ++i) {
            const Param& p = c.params[i];
            if (const auto j = earlierParam(c, i))
                report(DiagCode::DuplicateParameter, at(p, c),
                       "parameter " + q(p.name) + " given twice; the last value wins",
                       {DiagnosticNote{at(c.params[*j], c), "first given here"}});
            switch (p.source) {
            case DeclSource::Malformed: {
                if (emptyArrayDeclaration(p)) continue;
                std::string why;
                bool malformed = false;
                parseInlineDeclaration(p.token, &malformed, &why);
                report(DiagCode::MalformedDeclaration, at(p, c),
                       "inline declaration " + q(p.token) + " does not parse" + (why.empty() ? "" : ": " + why));
                continue;
            }
            case DeclSource::Unknown: {
                // Primitives need the class and type to count values; shaders, options and
                // attributes are typed by the shader or the renderer that knows them.
                if (info.category == Category::Geometry)
                    report(DiagCode::UndeclaredParameter, at(p, c),
                           "parameter " + q(p.token) + " of " + std::string(info.name) +
                               " is not declared; Declare it or write an inline declaration");
                else
                    report(DiagCode::ImplicitParameter, at(p, c),
                           "parameter " + q(p.token) + " of " + std::string(info.name) +
                               " is not declared; renderers that do not know it will reject it");
                continue;
            }
            case DeclSource::Declared:
                if (auto it = declared.find(p.name); it != declared.end()) it->second.used = true;
                break;
            case DeclSource::Inline:
                if (auto it = declared.find(p.name); it != declared.end()) {
                    const TypeSpec& g = it->second.spec;
                    if (g.type != p.spec.type || g.arraySize != p.spec.arraySize)
                        report(DiagCode::InlineTypeMismatch, at(p, c),
                               "inline declaration " + q(p.token) + " differs from the declared type " +
                                   q(toString(g)),
                               {DiagnosticNote{it->second.at, "declared here"}});
                }
                break;
            case DeclSource::Predefined: break;
            }
            // Element type.
            const ValueType want = p.spec.valueElement();
            const Value& v = p.value;
            std::string got;
            if (v.type == ValueType::EmptyArray) continue;
            if (want == ValueType::Int && !v.floats.empty()) got = "real numbers";
            else if (want == ValueType::String && v.isNumeric()) got = "numbers";
            else if (want != ValueType::String && v.isString()) got = "strings";
            if (!got.empty()) {
                report(DiagCode::ParameterType, p.value.range.valid() ? p.value.range : at(p, c),
                       "parameter " + q(p.name) + " is declared " + q(toString(p.spec)) +
                           " but has " + got);
                continue;
            }
            if (info.category != Category::Geometry) checkPlainCount(c, p);
        }
        if (c.id == RequestId::Declare) checkDeclare(c);
        search.apply(c);
    }

    /// prman writes `"int[0] name" []` for empty connection lists; accept that form.
    static bool emptyArrayDeclaration(const Param& p) {
        if (p.value.size() != 0) return false;
        std::string token(p.token);
        const std::size_t pos = token.find("[0]");
        if (pos == std::string::npos) return false;
        token.replace(pos, 3, "[1]");
        bool malformed = false;
        return parseInlineDeclaration(token, &malformed).has_value();
    }

    /// Non-primitive requests (shaders, options, attributes): one element per parameter.
    void checkPlainCount(const Call& c, const Param& p) {
        if (p.spec.arraySize == 0 && p.spec.isArray) return;   // float[]: any length
        const std::size_t want = p.spec.componentsPerElement(state.colorSamples());
        const std::size_t have = p.value.size();
        if (want == 0 || have == want) return;
        report(have < want ? DiagCode::ValueCountShort : DiagCode::ValueCountLong,
               p.value.range.valid() ? p.value.range : at(p, c),
               "parameter " + q(p.name) + " (" + toString(p.spec) + ") needs " + std::to_string(want) +
                   " value" + (want == 1 ? "" : "s") + ", has " + std::to_string(have));
    }

    void checkDeclare(const Call& c) {
        if (c.args.size() < 2) return;
        const std::string_view name = str(c, 0), decl = str(c, 1);
        std::string why;
        const auto spec = parseTypeSpec(decl, &why);
        if (!spec) {
            report(DiagCode::MalformedDeclaration, at(c.args[1], c),
                   "declaration " + q(decl) + " of " + q(name) + " does not parse" +
                       (why.empty() ? "" : ": " + why));
            return;
        }
        if (name.empty() || name.find_first_of(" \t") != std::string_view::npos) {
            // prman uses names with spaces ("enable lerp"); AQ rejects them. Not an error.
        }
        auto it = declared.find(name);
        if (it != declared.end()) {
            if (!sameType(it->second.spec, *spec))
                report(DiagCode::RedeclaredType, at(c.args[1], c),
                       q(name) + " redeclared as " + q(toString(*spec)) + ", was " +
                           q(toString(it->second.spec)),
                       {DiagnosticNote{it->second.at, "previous declaration here"}});
            it->second.at = c.range;
            it->second.spec = *spec;
            return;
        }
        // Re-declaring a standard name with another class is common (\"vertex color Cs\");
        // only a different type or size changes how values are read.
        if (const TypeSpec* pre = DeclarationTable::predefined(name);
            pre && (pre->type != spec->type || pre->arraySize != spec->arraySize))
            report(DiagCode::RedeclaredType, at(c.args[1], c),
                   "standard parameter " + q(name) + " redeclared as " + q(toString(*spec)) +
                       ", predefined as " + q(toString(*pre)));
        declared.emplace(std::string(name), Declared{c.range, *spec, false});
    }

    static bool sameType(const TypeSpec& a, const TypeSpec& b) {
        return a.type == b.type && a.storage == b.storage && a.arraySize == b.arraySize;
    }

    // ---- arguments -------------------------------------------------------------------------
    void enumArg(const Call& c, std::size_t arg, Names allowed, bool closed, std::string_view what) {
        if (arg >= c.args.size() || c.args[arg].strings.empty()) return;
        const std::string_view v = c.args[arg].strings[0];
        if (contains(allowed, v)) return;
        const std::string_view near = closest(allowed, v);
        if (closed) {
            report(DiagCode::InvalidEnum, at(c.args[arg], c),
                   q(v) + " is not a valid " + std::string(what) +
                       (near.empty() ? "; expected one of " + list(allowed) : "; did you mean " + q(near) + "?"));
        } else if (!near.empty()) {
            report(DiagCode::UnknownName, at(c.args[arg], c),
                   "unknown " + std::string(what) + " " + q(v) + "; did you mean " + q(near) + "?");
        }
    }
    void range(const Call& c, std::size_t arg, bool ok, const std::string& msg) {
        if (!ok) report(DiagCode::OutOfRange, arg < c.args.size() ? at(c.args[arg], c) : c.range, msg);
    }

    void checkArguments(const Call& c) {
        const std::string name(c.name());
        switch (c.id) {
        case RequestId::Format:
            if (c.args.size() >= 3) {
                // -1 means "keep the default" in prman and BMRT output.
                range(c, 0, fl(c, 0) > 0 || fl(c, 0) == -1, "Format x resolution must be > 0, is " + num(fl(c, 0)));
                range(c, 1, fl(c, 1) > 0 || fl(c, 1) == -1, "Format y resolution must be > 0, is " + num(fl(c, 1)));
                range(c, 2, fl(c, 2) > 0 || fl(c, 2) == -1, "Format pixel aspect ratio must be > 0, is " + num(fl(c, 2)));
            }
            break;
        case RequestId::FrameAspectRatio:
            if (hasFloats(c, 0, 1)) range(c, 0, fl(c, 0) > 0, "FrameAspectRatio must be > 0, is " + num(fl(c, 0)));
            break;
        case RequestId::ScreenWindow:
            if (hasFloats(c, 0, 4)) {
                range(c, 0, fl(c, 0, 0) != fl(c, 0, 1), "ScreenWindow left and right are equal");
                range(c, 0, fl(c, 0, 2) != fl(c, 0, 3), "ScreenWindow bottom and top are equal");
            }
            break;
        case RequestId::CropWindow:
            if (hasFloats(c, 0, 4)) {
                const float x0 = fl(c, 0, 0), x1 = fl(c, 0, 1), y0 = fl(c, 0, 2), y1 = fl(c, 0, 3);
                range(c, 0, x0 >= 0 && x1 <= 1 && y0 >= 0 && y1 <= 1,
                      "CropWindow must lie inside [0, 1]: " + num(x0) + " " + num(x1) + " " + num(y0) + " " + num(y1));
                range(c, 0, x0 < x1 && y0 < y1, "CropWindow needs xmin < xmax and ymin < ymax");
            }
            break;
        case RequestId::Projection:
            enumArg(c, 0, kProjections, false, "projection");
            if (const Param* fov = c.param("fov"); fov && !fov->value.floats.empty()) {
                const float f = fov->value.floats[0];
                if (!(f > 0 && f < 180))
                    report(DiagCode::OutOfRange, fov->value.range.valid() ? fov->value.range : at(*fov, c),
                           "field of view must be in (0, 180) degrees, is " + num(f));
            }
            break;
        case RequestId::Clipping:
            if (c.args.size() >= 2) {
                range(c, 0, fl(c, 0) > 0, "Clipping near plane must be > 0, is " + num(fl(c, 0)));
                range(c, 1, fl(c, 1) > fl(c, 0),
                      "Clipping far plane (" + num(fl(c, 1)) + ") must be beyond the near plane (" + num(fl(c, 0)) + ")");
            }
            break;
        case RequestId::DepthOfField:
            if (c.args.size() >= 3 && fl(c, 0) < 1e30f)   // an infinite f-stop is a pinhole
                for (std::size_t i = 0; i < 3; ++i)
                    range(c, i, fl(c, i) > 0, "DepthOfField arguments must be > 0");
            break;
        case RequestId::Shutter:
            if (c.args.size() >= 2) range(c, 1, fl(c, 0) <= fl(c, 1), "Shutter closes (" + num(fl(c, 1)) + ") before it opens (" + num(fl(c, 0)) + ")");
            break;
        case RequestId::PixelVariance:
            if (hasFloats(c, 0, 1)) range(c, 0, fl(c, 0) >= 0, "PixelVariance must be >= 0");
            break;
        case RequestId::PixelSamples:
            if (c.args.size() >= 2) {
                range(c, 0, fl(c, 0) >= 1, "PixelSamples must be >= 1, x is " + num(fl(c, 0)));
                range(c, 1, fl(c, 1) >= 1, "PixelSamples must be >= 1, y is " + num(fl(c, 1)));
            }
            break;
        case RequestId::PixelFilter:
            enumArg(c, 0, kFilters, false, "pixel filter");
            if (c.args.size() >= 3) {
                range(c, 1, fl(c, 1) > 0, "PixelFilter x width must be > 0");
                range(c, 2, fl(c, 2) > 0, "PixelFilter y width must be > 0");
            }
            break;
        case RequestId::Exposure:
            if (c.args.size() >= 2) {
                range(c, 0, fl(c, 0) > 0, "Exposure gain must be > 0, is " + num(fl(c, 0)));
                range(c, 1, fl(c, 1) > 0, "Exposure gamma must be > 0, is " + num(fl(c, 1)));
            }
            break;
        case RequestId::Quantize:
            if (c.args.size() >= 5) {
                range(c, 1, fl(c, 1) >= 0, "Quantize 'one' must be >= 0");
                range(c, 3, fl(c, 2) <= fl(c, 3), "Quantize min must not exceed max");
                range(c, 4, fl(c, 4) >= 0, "Quantize dither amplitude must be >= 0");
            }
            break;
        case RequestId::Hider: enumArg(c, 0, kHiders, false, "hider"); break;
        case RequestId::ColorSamples:
            if (c.args.size() >= 2) {
                const std::size_t a = c.args[0].size(), b = c.args[1].size();
                range(c, 0, a == b && a > 0 && a % 3 == 0,
                      "ColorSamples needs two arrays of 3·N values, has " + std::to_string(a) + " and " + std::to_string(b));
            }
            break;
        case RequestId::RelativeDetail:
            if (hasFloats(c, 0, 1)) range(c, 0, fl(c, 0) >= 0, "RelativeDetail must be >= 0");
            break;
        case RequestId::MakeTexture:
        case RequestId::MakeBump:
            enumArg(c, 2, kTextureWraps, true, "wrap mode");
            enumArg(c, 3, kTextureWraps, true, "wrap mode");
            enumArg(c, 4, kFilters, false, "filter");
            if (c.args.size() >= 7) {
                range(c, 5, fl(c, 5) > 0, name + " filter width must be > 0");
                range(c, 6, fl(c, 6) > 0, name + " filter width must be > 0");
            }
            break;
        case RequestId::MakeLatLongEnvironment:
            enumArg(c, 2, kFilters, false, "filter");
            break;
        case RequestId::MakeCubeFaceEnvironment:
            enumArg(c, 8, kFilters, false, "filter");
            if (c.args.size() >= 8) range(c, 7, fl(c, 7) > 0, "MakeCubeFaceEnvironment field of view must be > 0");
            break;
        case RequestId::Color:
        case RequestId::Opacity:
            if (!c.args.empty()) {
                const std::size_t have = c.args[0].size(), want = state.colorSamples();
                if (have != want)
                    report(have < want ? DiagCode::ValueCountShort : DiagCode::ValueCountLong, at(c.args[0], c),
                           name + " needs " + std::to_string(want) + " values (ColorSamples), has " + std::to_string(have));
            }
            break;
        case RequestId::ShadingRate:
            if (hasFloats(c, 0, 1)) range(c, 0, fl(c, 0) > 0, "ShadingRate must be > 0, is " + num(fl(c, 0)));
            break;
        case RequestId::ShadingInterpolation: enumArg(c, 0, kShadingInterpolation, true, "shading interpolation"); break;
        case RequestId::Orientation: enumArg(c, 0, kOrientations, true, "orientation"); break;
        case RequestId::Sides:
            if (!c.args.empty() && !c.args[0].ints.empty())
                range(c, 0, c.args[0].ints[0] == 1 || c.args[0].ints[0] == 2,
                      "Sides must be 1 or 2, is " + std::to_string(c.args[0].ints[0]));
            break;
        case RequestId::Basis:
            for (std::size_t i : {std::size_t{0}, std::size_t{2}})
                if (i < c.args.size() && c.args[i].isString()) enumArg(c, i, kBases, true, "basis");
            if (c.args.size() >= 4) {
                range(c, 1, fl(c, 1) > 0, "Basis u step must be > 0");
                range(c, 3, fl(c, 3) > 0, "Basis v step must be > 0");
            }
            break;
        case RequestId::GeometricApproximation:
            enumArg(c, 0, kApproximations, false, "approximation");
            if (c.args.size() >= 2) range(c, 1, fl(c, 1) >= 0, "GeometricApproximation value must be >= 0");
            break;
        case RequestId::DetailRange:
            if (hasFloats(c, 0, 4))
                range(c, 0, fl(c, 0, 0) <= fl(c, 0, 1) && fl(c, 0, 1) <= fl(c, 0, 2) && fl(c, 0, 2) <= fl(c, 0, 3),
                      "DetailRange values must not decrease");
            break;
        case RequestId::SolidBegin: enumArg(c, 0, kSolidOps, true, "solid operation"); break;
        case RequestId::ErrorHandler: enumArg(c, 0, kErrorHandlers, true, "error handler"); break;
        case RequestId::MotionBegin:
            if (!c.args.empty()) {
                const Value& t = c.args[0];
                range(c, 0, t.size() >= 1, "MotionBegin needs at least one time");
                std::vector<float> times;
                for (std::size_t i = 0; i < t.size(); ++i) times.push_back(fl(c, 0, i));
                for (std::size_t i = 1; i < times.size(); ++i)
                    if (!(times[i] > times[i - 1])) {
                        report(DiagCode::MotionTimes, at(t, c),
                               "MotionBegin times must increase: " + num(times[i - 1]) + " then " + num(times[i]));
                        break;
                    }
            }
            break;
        case RequestId::TrimCurve:
            trimCurve(c);
            break;
        // transformations
        case RequestId::Transform:
        case RequestId::ConcatTransform:
            if (hasFloats(c, 0, 16) && c.args[0].floats.size() >= 16) singular(c, Matrix4::fromFloats(c.args[0].floats.data()));
            break;
        case RequestId::Scale:
            if (c.args.size() >= 3) singular(c, Matrix4::scale(fl(c, 0), fl(c, 1), fl(c, 2)));
            break;
        case RequestId::Perspective:
            if (hasFloats(c, 0, 1)) range(c, 0, fl(c, 0) > 0 && fl(c, 0) < 180, "Perspective field of view must be in (0, 180), is " + num(fl(c, 0)));
            break;
        case RequestId::Rotate:
            if (c.args.size() >= 4 && fl(c, 0) != 0 && fl(c, 1) == 0 && fl(c, 2) == 0 && fl(c, 3) == 0)
                range(c, 1, false, "Rotate axis is the zero vector");
            break;
        case RequestId::Skew:
            if (hasFloats(c, 0, 7)) {
                const Matrix4 m = Matrix4::skew(fl(c, 0, 0), {fl(c, 0, 1), fl(c, 0, 2), fl(c, 0, 3)}, {fl(c, 0, 4), fl(c, 0, 5), fl(c, 0, 6)});
                if (fl(c, 0, 0) != 0 && m == Matrix4::identity())
                    report(DiagCode::SingularTransform, at(c.args[0], c),
                           "Skew angle " + num(fl(c, 0, 0)) + " cannot turn the first direction towards the second; the request has no effect");
            }
            break;
        // references
        case RequestId::ReadArchive:
            reference(c, 0, str(c, 0));
            break;
        case RequestId::Procedural: {
            const std::string_view type = str(c, 0);
            enumArg(c, 0, kProcedurals, false, "procedural");
            if (type == "RunProgram" || type == "DynamicLoad") {
                unsafe(at(c.args[0], c), type, c.args.size() > 1 && !c.args[1].strings.empty() ? c.args[1].strings[0] : std::string_view{});
            } else if (type == "DelayedReadArchive" && c.args.size() > 1 && !c.args[1].strings.empty()) {
                reference(c, 1, c.args[1].strings[0]);
            }
            break;
        }
        case RequestId::Procedural2: {
            const std::string_view type = str(c, 0);
            if (type == "DynamicLoad" || type == "RunProgram") {
                const Param* p = c.param("dsoname");
                unsafe(at(c.args[0], c), type, p && !p->value.strings.empty() ? p->value.strings[0] : std::string_view{});
            } else if (type == "DelayedReadArchive2" || type == "DelayedReadArchive") {
                if (const Param* p = c.param("filename"); p && !p->value.strings.empty())
                    referenceAt(c, p->value.range.valid() ? p->value.range : at(*p, c), p->value.strings[0]);
            }
            break;
        }
        default: break;
        }
    }

    void singular(const Call& c, const Matrix4& m) {
        if (!m.isFinite()) return;   // non-finite is reported on the values
        if (transformValidity(m) != TransformValidity::Valid)
            report(DiagCode::SingularTransform, c.args.empty() ? c.range : at(c.args[0], c),
                   std::string(c.name()) + " is singular: it collapses space to a plane, line or point");
    }

    void unsafe(const SourceRange& r, std::string_view type, std::string_view program) {
        report(DiagCode::UnsafeProcedural, r,
               "procedural " + q(type) + (program.empty() ? "" : " runs " + q(program)) +
                   "; it executes external code when rendered (ribcheck never runs it)");
    }

    void reference(const Call& c, std::size_t arg, std::string_view name) {
        if (arg >= c.args.size()) return;
        referenceAt(c, at(c.args[arg], c), name);
    }

    void referenceAt(const Call& c, const SourceRange& r, std::string_view name) {
        if (name.empty()) return;
        if (state.hasInlineArchive(name) || search.inlineArchives.count(name)) return;
        if (isAbsolutePath(name))
            report(DiagCode::AbsolutePath, r, "absolute path " + q(name) + " will not resolve on other machines; use a search path");
        if (!options.checkReferences) return;
        const FileId file = r.file != kNoFile ? r.file : c.range.file;
        std::string once(name);   // each missing target once per file (a zip once for all its members)
        if (const std::size_t bang = once.find(".zip!"); bang != std::string::npos) once.resize(bang + 4);
        if (!reportedReferences.emplace(file, std::move(once)).second) return;
        std::filesystem::path including;
        if (file != kNoFile && file < diags.sources().size()) including = diags.sources().path(file);
        if (search.inputFile.empty()) search.inputFile = including;
        // The one archive policy (rib/archive.hpp): what the parser would say when following.
        ArchiveOpen judged = checkLocation(name, search.locate(name, including));
        if (judged.outcome == ArchiveOpen::Outcome::Failed)
            report(judged.code, r, std::move(judged.message), std::move(judged.notes));
    }

    // ---- handles ----------------------------------------------------------------------------
    /// prman-era scenes `Declare "Key" "string"` before using "Key" as a string handle;
    /// that counts as a use of the declaration.
    void handleUsesDeclaration(const Call& c, std::size_t arg) {
        if (arg >= c.args.size() || c.args[arg].strings.empty()) return;
        if (auto it = declared.find(c.args[arg].strings[0]); it != declared.end()) it->second.used = true;
    }

    void checkHandles(const Call& c) {
        switch (c.id) {
        case RequestId::ObjectBegin: case RequestId::ObjectInstance: case RequestId::Illuminate:
            handleUsesDeclaration(c, 0);
            break;
        case RequestId::LightSource: case RequestId::AreaLightSource: case RequestId::Light:
            handleUsesDeclaration(c, 1);
            break;
        default: break;
        }
        switch (c.id) {
        case RequestId::ObjectInstance:
            if (!c.args.empty() && !state.object(handleKey(c.args[0])) && !fragment.value_or(false))
                report(DiagCode::UndefinedHandle, at(c.args[0], c),
                       "ObjectInstance of undefined object " + handleKey(c.args[0]));
            break;
        case RequestId::Illuminate:
            if (!c.args.empty() && !state.light(handleKey(c.args[0])) && !fragment.value_or(false))
                report(DiagCode::UndefinedHandle, at(c.args[0], c),
                       "Illuminate of undefined light " + handleKey(c.args[0]));
            break;
        case RequestId::ObjectBegin:
            if (!c.args.empty())
                if (const HandleInfo* h = state.object(handleKey(c.args[0])); h && h->scope == state.handleScope())
                    report(DiagCode::DuplicateHandle, at(c.args[0], c),
                           "object " + handleKey(c.args[0]) + " is defined again; the new definition replaces it",
                           {DiagnosticNote{h->definedAt, "previous definition here"}});
            break;
        case RequestId::LightSource:
        case RequestId::AreaLightSource:
        case RequestId::Light:
            if (c.args.size() >= 2)
                if (const HandleInfo* h = state.light(handleKey(c.args[1])); h && h->scope == state.handleScope())
                    report(DiagCode::DuplicateHandle, at(c.args[1], c),
                           "light handle " + handleKey(c.args[1]) + " is used again; Illuminate can reach only the new light",
                           {DiagnosticNote{h->definedAt, "previous definition here"}});
            break;
        default: break;
        }
    }

    // ---- primitives ----------------------------------------------------------------------------
    struct Position {
        const Param* param = nullptr;
        std::size_t perVertex = 3;
        std::size_t count() const { return param ? param->value.size() / perVertex : 0; }
    };

    Position position(const Call& c) const {
        Position pos;
        for (const Param& p : c.params) {
            if (p.name == "P") return Position{&p, 3};
            if (p.name == "Pw") pos = Position{&p, 4};
            if (p.name == "Pz" && !pos.param) pos = Position{&p, 1};
        }
        return pos;
    }

    bool needPosition(const Call& c, const Position& pos) {
        if (pos.param) return true;
        report(DiagCode::MissingPosition, c.nameRange.valid() ? c.nameRange : c.range,
               std::string(c.name()) + " has no \"P\" (or \"Pw\") parameter");
        return false;
    }

    static std::size_t sum(std::span<const std::int32_t> a) {
        std::size_t s = 0;
        for (std::int32_t v : a) s += v > 0 ? static_cast<std::size_t>(v) : 0;
        return s;
    }

    /// Checks indices against the vertex count; returns max index + 1.
    std::size_t indices(const Call& c, std::size_t arg, std::size_t nP, bool havePositions) {
        const auto idx = ints(c, arg);
        std::int64_t maxIndex = -1;
        for (std::size_t i = 0; i < idx.size(); ++i) {
            if (idx[i] < 0) {
                report(DiagCode::IndexOutOfRange, at(c.args[arg], c),
                       "vertex index " + std::to_string(idx[i]) + " (entry " + std::to_string(i) + ") is negative");
                return 0;
            }
            maxIndex = std::max<std::int64_t>(maxIndex, idx[i]);
        }
        const std::size_t n = static_cast<std::size_t>(maxIndex + 1);
        if (havePositions && n > nP) {
            std::size_t entry = 0;
            for (std::size_t i = 0; i < idx.size(); ++i)
                if (idx[i] == maxIndex) { entry = i; break; }
            report(DiagCode::IndexOutOfRange, at(c.args[arg], c),
                   "vertex index " + std::to_string(maxIndex) + " (entry " + std::to_string(entry) +
                       ") is past the last of " + std::to_string(nP) + " vertices");
        }
        return n;
    }

    bool sumMatches(const Call& c, std::size_t countsArg, std::size_t arrayArg, const char* countsName,
                    const char* arrayName) {
        if (countsArg >= c.args.size() || arrayArg >= c.args.size()) return false;
        const std::size_t want = sum(ints(c, countsArg)), have = c.args[arrayArg].size();
        if (want == have) return true;
        report(DiagCode::VertexCountMismatch, at(c.args[arrayArg], c),
               std::string(arrayName) + " has " + std::to_string(have) + " entries but the " + countsName +
                   " add up to " + std::to_string(want),
               {DiagnosticNote{at(c.args[countsArg], c), std::string(countsName) + " here"}});
        return false;
    }

    using Point3 = std::array<double, 3>;
    static Point3 point(const Value& P, std::size_t k) {
        if (3 * k + 2 >= P.floats.size()) return {0, 0, 0};
        return {P.floats[3 * k], P.floats[3 * k + 1], P.floats[3 * k + 2]};
    }

    /// Why a polygon or loop of `n` points (its i-th point is "P" entry `index(i)`) is
    /// degenerate (fewer than three points, or no area; facts §6.5), or empty if it is not.
    template <class Index>
    static std::string degenerateWhy(const Value& P, std::size_t n, Index index, bool loop) {
        if (n < 3)
            return "has " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") + "; a " +
                   (loop ? "loop" : "polygon") + " needs 3";
        double nx = 0, ny = 0, nz = 0, perimeter = 0;
        Point3 a = point(P, index(n - 1));
        for (std::size_t i = 0; i < n; ++i) {
            const Point3 b = point(P, index(i));
            nx += (a[1] - b[1]) * (a[2] + b[2]);
            ny += (a[2] - b[2]) * (a[0] + b[0]);
            nz += (a[0] - b[0]) * (a[1] + b[1]);
            perimeter += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
            a = b;
        }
        const double area = 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
        if (!(area > 1e-12 * perimeter * perimeter)) return "has no area (its vertices are collinear or coincide)";
        return {};
    }

    /// Collects the degenerate faces or loops of one primitive and reports them once: the
    /// first in the message, the number and the next few in a note (an extruded outline can
    /// have thousands; one finding per face would bury everything else).
    class DegenerateFaces {
    public:
        DegenerateFaces(Impl& impl, std::string_view request, std::string_view unit, const SourceRange& where)
            : m_impl(impl), m_request(request), m_unit(unit), m_where(where) {}
        /// `label()` names the face or loop; it is only called for the ones reported.
        template <class Label>
        void add(std::string why, Label label) {
            if (why.empty()) return;
            if (m_count++ == 0) {
                m_first = label() + " of " + m_request + " " + why;
            } else if (m_count <= 1 + kListed) {
                m_more += (m_more.empty() ? "" : ", ") + label();
            }
        }
        ~DegenerateFaces() {
            if (m_count == 0) return;
            std::vector<DiagnosticNote> notes;
            if (m_count > 1)
                notes.push_back(DiagnosticNote{
                    SourceRange{}, std::to_string(m_count - 1) + " more degenerate " + m_unit + (m_count == 2 ? "" : "s") +
                                       " in this " + m_request + ": " + m_more + (m_count > 1 + kListed ? ", ..." : "")});
            m_impl.report(DiagCode::DegeneratePolygon, m_where, m_first, std::move(notes));
        }
        DegenerateFaces(const DegenerateFaces&) = delete;
        DegenerateFaces& operator=(const DegenerateFaces&) = delete;

    private:
        static constexpr std::size_t kListed = 4;
        Impl& m_impl;
        std::string m_request, m_unit;
        SourceRange m_where;
        std::size_t m_count = 0;
        std::string m_first, m_more;
    };

    /// True if every entry of `idx` is a valid index below nP (index-out-of-range reports the rest).
    static bool indicesWithin(std::span<const std::int32_t> idx, std::size_t nP) {
        return std::all_of(idx.begin(), idx.end(),
                           [&](std::int32_t i) { return i >= 0 && static_cast<std::size_t>(i) < nP; });
    }

    void checkPrimitive(const Call& c) {
        ClassCounts k;
        bool countable = true;
        const Position pos = position(c);
        const std::size_t nP = pos.count();
        const std::string name(c.name());
        switch (c.id) {
        case RequestId::Polygon:
            if (!needPosition(c, pos)) return;
            k.varying = k.vertex = k.faceVarying = k.faceVertex = nP;
            if (pos.perVertex == 3)
                if (std::string why = degenerateWhy(pos.param->value, nP, [](std::size_t i) { return i; }, false); !why.empty())
                    report(DiagCode::DegeneratePolygon, c.nameRange.valid() ? c.nameRange : c.range, name + " " + why);
            break;
        case RequestId::GeneralPolygon: {
            if (!needPosition(c, pos)) return;
            const std::size_t total = sum(ints(c, 0));
            if (total != nP && !c.args.empty())
                report(DiagCode::VertexCountMismatch, at(c.args[0], c),
                       "GeneralPolygon loops have " + std::to_string(total) + " vertices in total but \"" +
                           std::string(pos.param->name) + "\" has " + std::to_string(nP));
            k.varying = k.vertex = k.faceVarying = k.faceVertex = nP;
            if (total == nP && pos.perVertex == 3) {
                // Each loop (the outline, then the holes) must be a proper polygon itself.
                const auto nverts = ints(c, 0);
                DegenerateFaces faces(*this, name, "loop", at(c.args[0], c));
                std::size_t off = 0;
                for (std::size_t l = 0; l < nverts.size(); ++l) {
                    const std::size_t len = static_cast<std::size_t>(std::max(0, nverts[l]));
                    faces.add(degenerateWhy(pos.param->value, len, [&](std::size_t i) { return off + i; }, true),
                              [&] { return "loop " + std::to_string(l); });
                    off += len;
                }
            }
            break;
        }
        case RequestId::PointsPolygons: {
            if (!needPosition(c, pos)) return;
            const auto nverts = ints(c, 0);
            const bool ok = sumMatches(c, 0, 1, "nvertices", "vertices");
            const std::size_t n = indices(c, 1, nP, true);
            k.uniform = nverts.size();
            k.varying = k.vertex = n;
            k.faceVarying = k.faceVertex = c.args.size() > 1 ? c.args[1].size() : 0;
            if (ok && pos.perVertex == 3 && indicesWithin(ints(c, 1), nP)) {
                std::size_t off = 0;
                const auto verts = ints(c, 1);
                DegenerateFaces faces(*this, name, "face", at(c.args[0], c));
                for (std::size_t f = 0; f < nverts.size(); ++f) {
                    const std::size_t len = static_cast<std::size_t>(std::max(0, nverts[f]));
                    faces.add(degenerateWhy(pos.param->value, len,
                                            [&](std::size_t i) { return static_cast<std::size_t>(verts[off + i]); }, false),
                              [&] { return "face " + std::to_string(f); });
                    off += len;
                }
            }
            break;
        }
        case RequestId::PointsGeneralPolygons: {
            if (!needPosition(c, pos)) return;
            const bool loopsOk = sumMatches(c, 0, 1, "nloops", "nvertices");
            const bool vertsOk = sumMatches(c, 1, 2, "nvertices", "vertices");
            const std::size_t n = indices(c, 2, nP, true);
            k.uniform = ints(c, 0).size();
            k.varying = k.vertex = n;
            k.faceVarying = k.faceVertex = c.args.size() > 2 ? c.args[2].size() : 0;
            if (loopsOk && vertsOk && pos.perVertex == 3 && indicesWithin(ints(c, 2), nP)) {
                const auto nloops = ints(c, 0), nverts = ints(c, 1), verts = ints(c, 2);
                DegenerateFaces faces(*this, name, "loop", at(c.args[1], c));
                std::size_t loop = 0, off = 0;
                for (std::size_t f = 0; f < nloops.size(); ++f)
                    for (std::int32_t l = 0; l < nloops[f]; ++l, ++loop) {
                        const std::size_t len = static_cast<std::size_t>(std::max(0, nverts[loop]));
                        faces.add(degenerateWhy(pos.param->value, len,
                                                [&](std::size_t i) { return static_cast<std::size_t>(verts[off + i]); }, true),
                                  [&] { return "loop " + std::to_string(l) + " of face " + std::to_string(f); });
                        off += len;
                    }
            }
            break;
        }
        case RequestId::Patch: {
            enumArg(c, 0, kPatchTypes, true, "patch type");
            if (!needPosition(c, pos)) return;
            const bool bicubic = str(c, 0) == "bicubic";
            k.varying = k.faceVarying = k.faceVertex = 4;
            k.vertex = bicubic ? 16 : 4;
            break;
        }
        case RequestId::PatchMesh: {
            enumArg(c, 0, kPatchTypes, true, "patch type");
            enumArg(c, 2, kWraps, true, "wrap mode");
            enumArg(c, 4, kWraps, true, "wrap mode");
            if (c.args.size() < 5) return;
            if (!needPosition(c, pos)) return;
            const bool bicubic = str(c, 0) == "bicubic";
            const std::int32_t nu = ints(c, 1).empty() ? 0 : ints(c, 1)[0];
            const std::int32_t nv = ints(c, 3).empty() ? 0 : ints(c, 3)[0];
            const bool uper = str(c, 2) == "periodic", vper = str(c, 4) == "periodic";
            if (nu <= 0 || nv <= 0) {
                range(c, nu <= 0 ? 1 : 3, false, "PatchMesh nu and nv must be > 0");
                return;
            }
            // The rule is model's (segmentsAlong); this only explains why n does not fit it.
            auto segments = [&](std::int32_t n, bool periodic, std::int32_t step, std::size_t arg, char dir) -> std::optional<std::uint64_t> {
                const auto found = segmentsAlong(n, bicubic, periodic, step);
                if (found || (bicubic && step <= 0)) return found;
                if (!bicubic)
                    range(c, arg, false, std::string("bilinear PatchMesh n") + dir + " must be >= 2");
                else if (periodic)
                    report(DiagCode::BasisStepMismatch, at(c.args[arg], c),
                           std::string("periodic bicubic PatchMesh n") + dir + " = " + std::to_string(n) +
                               " is not a multiple of the " + dir + " basis step " + std::to_string(step));
                else
                    report(DiagCode::BasisStepMismatch, at(c.args[arg], c),
                           std::string("bicubic PatchMesh n") + dir + " = " + std::to_string(n) + " does not fit the " + dir +
                               " basis step " + std::to_string(step) + " (needs 4 + k·" + std::to_string(step) + ")");
                return std::nullopt;
            };
            const auto su = segments(nu, uper, state.attributes().uStep, 1, 'u');
            const auto sv = segments(nv, vper, state.attributes().vStep, 3, 'v');
            k.vertex = static_cast<std::uint64_t>(nu) * static_cast<std::uint64_t>(nv);   // < 2^62
            if (!su || !sv) {
                // Only the vertex count is known.
                checkCounts(c, k, true);
                return;
            }
            // Each factor is below 2^31 + 1, so the products fit 64 bits.
            k.uniform = *su * *sv;
            k.varying = k.faceVarying = k.faceVertex = (*su + (uper ? 0 : 1)) * (*sv + (vper ? 0 : 1));
            break;
        }
        case RequestId::NuPatch: {
            if (c.args.size() < 10) return;
            if (!needPosition(c, pos)) return;
            const std::int32_t nu = ints(c, 0).empty() ? 0 : ints(c, 0)[0], uo = ints(c, 1).empty() ? 0 : ints(c, 1)[0];
            const std::int32_t nv = ints(c, 5).empty() ? 0 : ints(c, 5)[0], vo = ints(c, 6).empty() ? 0 : ints(c, 6)[0];
            bool ok = true;
            ok &= knots(c, 2, nu, uo, 'u');
            ok &= knots(c, 7, nv, vo, 'v');
            range(c, 4, fl(c, 3) < fl(c, 4), "NuPatch umin must be < umax");
            range(c, 9, fl(c, 8) < fl(c, 9), "NuPatch vmin must be < vmax");
            if (nu < uo || nv < vo || uo < 1 || vo < 1) {
                range(c, nu < uo ? 0 : 5, false, "NuPatch needs n >= order >= 1 in both directions");
                return;
            }
            // n >= order >= 1 and n < 2^31: every factor and product fits 64 bits.
            k.vertex = static_cast<std::uint64_t>(nu) * static_cast<std::uint64_t>(nv);
            k.uniform = static_cast<std::uint64_t>(1 + nu - uo) * static_cast<std::uint64_t>(1 + nv - vo);
            k.varying = k.faceVarying = k.faceVertex =
                static_cast<std::uint64_t>(std::int64_t{2} + nu - uo) * static_cast<std::uint64_t>(std::int64_t{2} + nv - vo);
            if (!ok) countable = true;
            break;
        }
        case RequestId::SubdivisionMesh:
        case RequestId::HierarchicalSubdivisionMesh: {
            enumArg(c, 0, kSchemes, false, "subdivision scheme");
            if (!needPosition(c, pos)) return;
            sumMatches(c, 1, 2, "nvertices", "vertices");
            const std::size_t n = indices(c, 2, nP, true);
            k.uniform = ints(c, 1).size();
            k.varying = k.vertex = n;
            k.faceVarying = k.faceVertex = c.args.size() > 2 ? c.args[2].size() : 0;
            subdivTags(c, c.id == RequestId::HierarchicalSubdivisionMesh ? 3 : 2);
            break;
        }
        case RequestId::Sphere:
            if (hasFloats(c, 0, 4)) {
                range(c, 0, fl(c, 0, 0) != 0, "Sphere radius must not be 0");
                range(c, 0, fl(c, 0, 1) != fl(c, 0, 2), "Sphere zmin and zmax are equal");
                range(c, 0, fl(c, 0, 3) != 0, "Sphere thetamax must not be 0");
            }
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Cone:
            if (hasFloats(c, 0, 3)) {
                range(c, 0, fl(c, 0, 1) != 0, "Cone radius must not be 0");
                range(c, 0, fl(c, 0, 2) != 0, "Cone thetamax must not be 0");
            }
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Cylinder:
            if (hasFloats(c, 0, 4)) {
                range(c, 0, fl(c, 0, 0) != 0, "Cylinder radius must not be 0");
                range(c, 0, fl(c, 0, 1) != fl(c, 0, 2), "Cylinder zmin and zmax are equal");
                range(c, 0, fl(c, 0, 3) != 0, "Cylinder thetamax must not be 0");
            }
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Paraboloid:
            if (hasFloats(c, 0, 4)) {
                range(c, 0, fl(c, 0, 0) != 0, "Paraboloid rmax must not be 0");
                range(c, 0, fl(c, 0, 1) != fl(c, 0, 2), "Paraboloid zmin and zmax are equal");
            }
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Torus:
            if (hasFloats(c, 0, 5)) range(c, 0, fl(c, 0, 2) != fl(c, 0, 3), "Torus phimin and phimax are equal");
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Hyperboloid:
        case RequestId::Disk:
            k.varying = k.vertex = k.faceVarying = k.faceVertex = 4;
            break;
        case RequestId::Points:
            if (!needPosition(c, pos)) return;
            k.varying = k.vertex = k.faceVarying = k.faceVertex = nP;
            break;
        case RequestId::Curves: {
            enumArg(c, 0, kCurveTypes, true, "curve type");
            enumArg(c, 2, kWraps, true, "wrap mode");
            if (c.args.size() < 3) return;
            if (!needPosition(c, pos)) return;
            const bool cubic = str(c, 0) == "cubic", periodic = str(c, 2) == "periodic";
            const auto nv = ints(c, 1);
            const std::int32_t step = state.attributes().vStep;
            std::size_t varying = 0;
            for (std::size_t i = 0; i < nv.size(); ++i) {
                const std::int32_t n = nv[i];
                const auto along = varyingAlong(n, cubic, periodic, step);   // model's segment rule
                if (along) {
                    varying += *along;   // <= 2^31 entries of < 2^31: fits 64 bits
                    continue;
                }
                if (!cubic) { range(c, 1, false, "linear curve " + std::to_string(i) + " has " + std::to_string(n) + " vertices; needs 2"); return; }
                if (step <= 0) return;
                report(DiagCode::BasisStepMismatch, at(c.args[1], c),
                       "cubic curve " + std::to_string(i) + " has " + std::to_string(n) + " vertices, which does not fit the v basis step " +
                           std::to_string(step) + (periodic ? " (needs a multiple of it)" : " (needs 4 + k·" + std::to_string(step) + ")"));
                return;
            }
            k.uniform = nv.size();
            k.vertex = sum(nv);
            k.varying = k.faceVarying = k.faceVertex = varying;
            break;
        }
        case RequestId::Blobby:
            if (!c.args.empty() && !c.args[0].ints.empty()) {
                const std::int32_t n = c.args[0].ints[0];
                range(c, 0, n >= 0, "Blobby leaf count must be >= 0");
                k.varying = k.vertex = k.faceVarying = k.faceVertex = static_cast<std::size_t>(std::max(n, 0));
                blobbyCode(c, n);
            }
            break;
        default:
            countable = false;   // ObjectInstance, Procedural*, Geometry, Volume
            break;
        }
        if (countable) checkCounts(c, k, false);
    }

    bool knots(const Call& c, std::size_t arg, std::int32_t n, std::int32_t order, char dir) {
        const Value& v = c.args[arg];
        const std::size_t want = static_cast<std::size_t>(std::max<std::int64_t>(0, std::int64_t{n} + order));
        if (v.size() != want) {
            report(DiagCode::KnotVector, at(v, c),
                   std::string(1, dir) + " knot vector has " + std::to_string(v.size()) + " values; n" + dir + " + " + dir +
                       "order = " + std::to_string(want));
            return false;
        }
        for (std::size_t i = 1; i < v.size(); ++i)
            if (fl(c, arg, i) < fl(c, arg, i - 1)) {
                report(DiagCode::KnotVector, at(v, c),
                       std::string(1, dir) + " knot vector decreases at entry " + std::to_string(i) + " (" +
                           num(fl(c, arg, i - 1)) + " then " + num(fl(c, arg, i)) + ")");
                return false;
            }
        return true;
    }

    /// Walks the Blobby code array (facts §6.6): leaf float/string operands must lie inside
    /// their arrays, operator operands must name earlier items, and the leaves must number
    /// nleaf. Stops quietly at an opcode it does not know (renderer extensions).
    void blobbyCode(const Call& c, std::int32_t nleaf) {
        if (c.args.size() < 4) return;
        const auto code = ints(c, 1);
        const std::size_t nFloats = c.args[2].size(), nStrings = c.args[3].size();
        const SourceRange where = at(c.args[1], c);
        std::size_t i = 0, items = 0, leaves = 0;
        auto operand = [&](std::size_t k) -> std::int64_t { return i + k < code.size() ? code[i + k] : -1; };
        auto bad = [&](const std::string& msg) { report(DiagCode::IndexOutOfRange, where, "Blobby code entry " + std::to_string(i) + ": " + msg); };
        while (i < code.size()) {
            const std::int32_t op = code[i];
            std::size_t width = 0;
            if (op >= 1000 && op <= 1002) {
                const std::size_t need = op == 1000 ? 1 : op == 1001 ? 16 : 23;
                const std::int64_t f = operand(1);
                if (f < 0 || static_cast<std::size_t>(f) + need > nFloats) {
                    bad("leaf " + std::to_string(op) + " reads floats " + std::to_string(f) + ".." +
                        std::to_string(f + static_cast<std::int64_t>(need) - 1) + " of " + std::to_string(nFloats));
                    return;
                }
                width = 2;
                ++leaves;
            } else if (op == 1003) {
                const std::int64_t str = operand(1), f = operand(2);
                if (str < 0 || static_cast<std::size_t>(str) >= nStrings || f < 0 || static_cast<std::size_t>(f) >= nFloats) {
                    bad("leaf 1003 refers past the string or float arrays");
                    return;
                }
                width = 3;
                ++leaves;
            } else if (op == 1004) {
                // Plugin field: the plugin's name, then its float and string arguments as
                // (count, first index) pairs into the floats and strings arrays.
                const std::int64_t name = operand(1), nf = operand(2), f = operand(3), ns = operand(4), s = operand(5);
                if (i + 5 >= code.size()) {
                    bad("leaf 1004 needs 5 operands (name, nfloats, float index, nstrings, string index)");
                    return;
                }
                if (name < 0 || static_cast<std::size_t>(name) >= nStrings) {
                    bad("leaf 1004 names plugin string " + std::to_string(name) + " of " + std::to_string(nStrings));
                    return;
                }
                if (nf < 0 || f < 0 || static_cast<std::size_t>(f + nf) > nFloats) {
                    bad("leaf 1004 reads " + std::to_string(nf) + " floats from " + std::to_string(f) + " of " +
                        std::to_string(nFloats));
                    return;
                }
                if (ns < 0 || s < 0 || static_cast<std::size_t>(s + ns) > nStrings) {
                    bad("leaf 1004 reads " + std::to_string(ns) + " strings from " + std::to_string(s) + " of " +
                        std::to_string(nStrings));
                    return;
                }
                width = 6;
                ++leaves;
            } else if (op >= 0 && op <= 3) {
                const std::int64_t count = operand(1);
                if (count < 0) { bad("operator without an operand count"); return; }
                for (std::int64_t k = 0; k < count; ++k) {
                    const std::int64_t item = operand(2 + static_cast<std::size_t>(k));
                    if (item < 0 || static_cast<std::size_t>(item) >= items) {
                        bad("operand " + std::to_string(item) + " is not an earlier item (" + std::to_string(items) + " so far)");
                        return;
                    }
                }
                width = 2 + static_cast<std::size_t>(count);
            } else if (op == 4 || op == 5) {
                for (std::size_t k = 1; k <= 2; ++k)
                    if (operand(k) < 0 || static_cast<std::size_t>(operand(k)) >= items) {
                        bad("operand " + std::to_string(operand(k)) + " is not an earlier item (" + std::to_string(items) + " so far)");
                        return;
                    }
                width = 3;
            } else if (op == 6 || op == 7) {
                if (operand(1) < 0 || static_cast<std::size_t>(operand(1)) >= items) {
                    bad("operand " + std::to_string(operand(1)) + " is not an earlier item");
                    return;
                }
                width = 2;
            } else {
                return;   // 8 (threshold control, layout undocumented) and renderer extensions: not judged
            }
            i += width;
            ++items;
        }
        if (nleaf >= 0 && leaves != static_cast<std::size_t>(nleaf))
            report(DiagCode::VertexCountMismatch, at(c.args[0], c),
                   "Blobby says " + std::to_string(nleaf) + " leaves but its code has " + std::to_string(leaves));
    }

    /// TrimCurve array lengths (facts §6.3): order, min, max and n per curve; knots
    /// Σ(order + n); u, v, w Σn.
    void trimCurve(const Call& c) {
        if (c.args.size() < 9) return;
        const std::size_t curves = sum(ints(c, 0));
        const char* names[] = {"ncurves", "order", "knot", "min", "max", "n", "u", "v", "w"};
        for (std::size_t a : {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{5}})
            if (c.args[a].size() != curves) {
                report(DiagCode::KnotVector, at(c.args[a], c),
                       std::string("TrimCurve ") + names[a] + " has " + std::to_string(c.args[a].size()) +
                           " values; the loops hold " + std::to_string(curves) + " curves");
                return;
            }
        const auto order = ints(c, 1), n = ints(c, 5);
        std::size_t knots = 0, points = 0;
        for (std::size_t i = 0; i < curves; ++i) {
            knots += static_cast<std::size_t>(std::max<std::int64_t>(0, std::int64_t{order[i]} + n[i]));
            points += static_cast<std::size_t>(std::max(0, n[i]));
        }
        if (c.args[2].size() != knots) {
            report(DiagCode::KnotVector, at(c.args[2], c),
                   "TrimCurve knot has " + std::to_string(c.args[2].size()) + " values; order + n add up to " + std::to_string(knots));
            return;
        }
        for (std::size_t a : {std::size_t{6}, std::size_t{7}, std::size_t{8}})
            if (c.args[a].size() != points) {
                report(DiagCode::KnotVector, at(c.args[a], c),
                       std::string("TrimCurve ") + names[a] + " has " + std::to_string(c.args[a].size()) +
                           " values; the curves have " + std::to_string(points) + " control points");
                return;
            }
    }

    void subdivTags(const Call& c, std::size_t perTag) {
        if (c.args.size() < 7) return;
        const auto tags = c.args[3].strings;
        const auto nargs = ints(c, 4);
        if (nargs.size() != perTag * tags.size()) {
            report(DiagCode::SubdivTags, at(c.args[4], c),
                   "nargs has " + std::to_string(nargs.size()) + " entries; " + std::to_string(tags.size()) + " tags need " +
                       std::to_string(perTag * tags.size()));
            return;
        }
        std::size_t nInts = 0, nFloats = 0, nStrings = 0;
        for (std::size_t t = 0; t < tags.size(); ++t) {
            const std::int32_t ni = nargs[perTag * t], nf = nargs[perTag * t + 1];
            if (ni < 0 || nf < 0) {
                report(DiagCode::SubdivTags, at(c.args[4], c), "nargs entries must not be negative");
                return;
            }
            nInts += static_cast<std::size_t>(ni);
            nFloats += static_cast<std::size_t>(nf);
            if (perTag == 3) nStrings += static_cast<std::size_t>(std::max(0, nargs[perTag * t + 2]));
            const std::string_view tag = tags[t];
            if (!contains(kSubdivTags, tag)) {
                if (const std::string_view near = closest(kSubdivTags, tag); !near.empty())
                    report(DiagCode::UnknownName, at(c.args[3], c),
                           "unknown subdivision tag " + q(tag) + "; did you mean " + q(near) + "?");
                continue;
            }
            std::string problem;
            if (tag == "hole" && (ni < 1 || nf != 0)) problem = "needs face indices and no floats";
            else if (tag == "crease" && (ni < 2 || nf < 1)) problem = "needs at least 2 vertex indices and a sharpness";
            else if (tag == "corner" && (ni < 1 || nf < 1)) problem = "needs vertex indices and a sharpness";
            else if (tag == "interpolateboundary" && (ni > 1 || nf != 0)) problem = "takes at most one integer";
            if (!problem.empty())
                report(DiagCode::SubdivTags, at(c.args[4], c),
                       "tag " + q(tag) + " (tag " + std::to_string(t) + ") has " + std::to_string(ni) + " ints and " +
                           std::to_string(nf) + " floats; it " + problem);
        }
        if (c.args[5].size() != nInts)
            report(DiagCode::SubdivTags, at(c.args[5], c),
                   "intargs has " + std::to_string(c.args[5].size()) + " values; nargs ask for " + std::to_string(nInts));
        if (c.args[6].size() != nFloats)
            report(DiagCode::SubdivTags, at(c.args[6], c),
                   "floatargs has " + std::to_string(c.args[6].size()) + " values; nargs ask for " + std::to_string(nFloats));
        if (perTag == 3 && c.args.size() > 7 && c.args[7].size() != nStrings)
            report(DiagCode::SubdivTags, at(c.args[7], c),
                   "stringargs has " + std::to_string(c.args[7].size()) + " values; nargs ask for " + std::to_string(nStrings));
    }

    void checkCounts(const Call& c, const ClassCounts& k, bool vertexOnly) {
        for (const Param& p : c.params) {
            if (p.value.type == ValueType::EmptyArray) continue;
            if (vertexOnly && p.spec.storage != StorageClass::Vertex) continue;
            const std::optional<ExpectedValues> e = expectedValues(p, k, state.colorSamples());
            if (!e) continue;   // undeclared (reported as such) or type[] of any length
            const std::uint64_t have = p.value.size();
            if (e->total == have) continue;
            // P of an indexed primitive: index-out-of-range already says it is too short,
            // and unreferenced extra vertices are harmless.
            const bool indexedPosition = (p.name == "P" || p.name == "Pw") &&
                                         (c.id == RequestId::PointsPolygons || c.id == RequestId::PointsGeneralPolygons ||
                                          c.id == RequestId::SubdivisionMesh || c.id == RequestId::HierarchicalSubdivisionMesh);
            if (indexedPosition && e->perElement != 0 && have % e->perElement == 0) continue;
            const bool shortOf = !e->total || have < *e->total;
            report(shortOf ? DiagCode::ValueCountShort : DiagCode::ValueCountLong,
                   p.value.range.valid() ? p.value.range : at(p, c),
                   std::string(toString(p.spec.storage)) + " " + q(p.name) + " on " + std::string(c.name()) + " needs " +
                       std::to_string(e->elements) + " × " + std::to_string(e->perElement) + " = " +
                       (e->total ? std::to_string(*e->total) : std::string("more than 2^64")) + " values, has " +
                       std::to_string(have));
        }
    }

    // ---- end of input ------------------------------------------------------------------------
    /// End-of-input findings of one rule listed one by one before the rest are summed up.
    static constexpr std::size_t kListed = 8;

    void finish() {
        if (finished) return;
        finished = true;
        // Innermost first; past a few, one finding for the rest (a file can leave a
        // thousand blocks open, and a thousand findings would bury everything else).
        std::size_t listed = 0;
        for (auto it = blocks.rbegin(); it != blocks.rend(); ++it, ++listed) {
            std::vector<DiagnosticNote> notes;
            if (lastRange.valid() && lastRange != it->range)
                notes.push_back(DiagnosticNote{lastRange, "input ends after this request"});
            if (listed == kListed && blocks.size() > kListed + 1) {
                const OpenBlock& outermost = blocks.front();
                notes.push_back(DiagnosticNote{outermost.range, "the outermost of them, " +
                                                                    std::string(requestName(outermost.id)) + ", opened here"});
                report(DiagCode::UnclosedBlock, it->range,
                       "this block and the " + std::to_string(blocks.size() - kListed - 1) +
                           " blocks around it are never closed",
                       std::move(notes));
                break;
            }
            report(DiagCode::UnclosedBlock, it->range,
                   std::string(toString(it->block)) + " block opened here is never closed by " + endName(it->block),
                   std::move(notes));
        }
        closeBlocksFrom(0);
        if (fragment.value_or(true)) return;   // declarations in fragments serve their includers
        std::vector<const std::pair<const std::string, Declared>*> unused;
        for (const auto& e : declared)
            if (!e.second.used) unused.push_back(&e);
        std::sort(unused.begin(), unused.end(), [](auto* a, auto* b) { return a->second.at.begin < b->second.at.begin; });
        // The first few one by one, then one finding for the rest (generated files can
        // declare thousands of names).
        for (std::size_t i = 0; i < unused.size(); ++i) {
            const auto* e = unused[i];
            if (i == kListed && unused.size() > kListed + 1) {
                report(DiagCode::UnusedDeclaration, e->second.at,
                       q(e->first) + " and " + std::to_string(unused.size() - kListed - 1) +
                           " more declarations after it are never used",
                       {DiagnosticNote{unused.back()->second.at, "the last of them, " + q(unused.back()->first) + ", here"}});
                break;
            }
            report(DiagCode::UnusedDeclaration, e->second.at, q(e->first) + " is declared but never used");
        }
    }

    static std::string endName(Block b) {
        std::string s = beginName(b);
        s.replace(s.size() - 5, 5, "End");
        return s;
    }
};

Validator::Validator(RequestHandler& next, DiagnosticEngine& diags, ValidatorOptions options)
    : Filter(next), m_impl(std::make_unique<Impl>(*this, diags, std::move(options))) {}
Validator::~Validator() = default;

void Validator::request(const Call& c) {
    m_impl->request(c);
    Filter::request(c);
}

void Validator::beginInput(FileId file, const SourceRange& includedFrom) {
    ++m_impl->inputDepth;
    Filter::beginInput(file, includedFrom);
}

void Validator::endInput(FileId file) {
    if (m_impl->inputDepth > 0 && --m_impl->inputDepth == 0) m_impl->finish();
    Filter::endInput(file);
}

void Validator::finish() { m_impl->finish(); }
const GraphicsState& Validator::state() const { return m_impl->state; }
bool Validator::fragmentMode() const { return m_impl->fragment.value_or(false); }

void checkInput(SourceManager& sources, FileId file, DiagnosticSink& out, const CheckOptions& options,
                const std::function<void(DiagnosticEngine&)>& configure) {
    // Requests flow parser -> suppressions -> validator; diagnostics flow
    // engine -> suppressions -> out. The filter needs its next handler first, the engine
    // needs the filter, the validator needs the engine: a forwarding handler breaks the cycle.
    struct Forward final : RequestHandler {
        RequestHandler* to = nullptr;
        void request(const Call& c) override { to->request(c); }
        void comment(const Comment& c) override { to->comment(c); }
        void beginInput(FileId f, const SourceRange& r) override { to->beginInput(f, r); }
        void endInput(FileId f) override { to->endInput(f); }
    } forward;
    RequestHandler end;
    SuppressionFilter suppress(forward, out);
    DiagnosticEngine diags(suppress, sources);
    if (configure) configure(diags);
    ValidatorOptions vopts = options.validator;
    if (options.followArchives) vopts.checkReferences = false;   // the parser reports them
    Validator validator(end, diags, vopts);
    forward.to = &validator;
    ParseOptions popts;
    popts.followArchives = options.followArchives;
    popts.maxBlockDepth = options.maxBlockDepth;
    popts.search = vopts.search;
    popts.archiveBudget = options.archiveBudget;
    // Inline archives this input defines, for inputs checked after it (ribcheck a.rib b.rib).
    struct InlineArchiveNames final : Filter {
        using Filter::Filter;
        std::set<std::string, std::less<>>* out = nullptr;
        void request(const Call& c) override {
            if (out && c.id == RequestId::ArchiveBegin && c.args.size() == 1 && c.args[0].strings.size() == 1)
                out->emplace(c.args[0].asString());
            Filter::request(c);
        }
    } names(suppress);
    names.out = options.inlineArchivesDefined;
    parse(sources, file, names, diags, popts);
    validator.finish();
    suppress.finish(diags);
}

}  // namespace rib
