// SPDX-License-Identifier: Apache-2.0
// The rule catalogue's prose: --explain, --list-rules, SARIF help and docs/rules.md.
#include "rib/check/rules.hpp"

#include <algorithm>
#include <sstream>

namespace rib {
namespace {

using D = DiagCode;

constexpr std::string_view kGroups[] = {"nesting", "context", "arguments", "declarations",
                                        "counts", "values", "handles", "references",
                                        "profile", "quirks", "suppressions", "syntax", "input"};

constexpr RuleDoc kDocs[] = {
    // ---- input and syntax (reported by the source layer and the parser) ----
    {D::FileNotFound, "input", "An input file named on the command line (or a followed archive) cannot be opened.",
     "Nothing in the file can be checked; in CI this is a configuration error, so ribcheck exits with status 2.",
     "ribcheck scenes/missing.rib", "ribcheck scenes/shot010.rib"},
    {D::GzipError, "input", "The gzip stream of a compressed RIB is corrupt or truncated.",
     "The renderer would stop at the same byte; everything after it is lost.",
     "(a .rib.gz cut short during transfer)", "(the complete file)"},
    {D::UnknownRequest, "syntax", "A request name is not in the request table; a near miss gets a \"did you mean\".",
     "Renderers skip unknown requests, so a misspelled TransformBegin silently changes the nesting of everything after it.",
     "TransforBegin\n  Translate 0 1 0\nTransformEnd", "TransformBegin\n  Translate 0 1 0\nTransformEnd"},
    {D::ArgumentCount, "syntax", "A request has too few or too many positional arguments for its signature.",
     "The renderer rejects the request; with too many, the extra values are usually read as the start of a parameter list.",
     "Translate 0 1", "Translate 0 1 0"},
    {D::ArgumentType, "syntax", "A positional argument has the wrong type (a string where a number is expected, or a real where an integer is).",
     "The request is rejected by the renderer.", "Sides \"two\"", "Sides 2"},
    {D::ArchiveNotFound, "references",
     "A ReadArchive or DelayedReadArchive target cannot be found. It is resolved as RenderMan does (docs/archives.md): $variables and Option \"searchpath\" \"dirmap\" first; a name starting with ./ or ../ against the current directory, the input's directory and the including file's; any other name through Option \"searchpath\" \"archive\" (default \".\", those same directories), then -I paths. The note lists every place tried. Inline archives (ArchiveBegin, also in earlier files of the run) count as found; names with undefined variables are not judged.",
     "A missing archive renders as missing geometry, usually discovered only on the farm.",
     "ReadArchive \"assets/chair.rib\"   # assets/ does not exist", "Option \"searchpath\" \"archive\" [\"/show/assets:@\"]\nReadArchive \"chair.rib\""},

    {D::NestingTooDeep, "input",
     "A Begin request opens more nested blocks than the nesting budget allows (default 1000, --max-depth; ParseOptions::maxBlockDepth and CheckOptions::maxBlockDepth in the library). Reading stops there.",
     "Real scenes nest tens of blocks; a file nested a million deep is a mistake or an attack, and every tool would otherwise spend time and memory per level.",
     "(1001 nested AttributeBegin)", "(the same scene with its hierarchy flattened, or ribcheck --max-depth 2000)"},

    // ---- nesting ----
    {D::UnmatchedEnd, "nesting", "An End request (AttributeEnd, WorldEnd, ...) with no open block of its kind.",
     "Renderers report RIE_NESTING and ignore it, but the intended structure is lost: attributes meant to be popped stay in force.",
     "WorldBegin\n  Sphere 1 -1 1 360\n  AttributeEnd\nWorldEnd", "WorldBegin\n  AttributeBegin\n    Sphere 1 -1 1 360\n  AttributeEnd\nWorldEnd"},
    {D::MismatchedEnd, "nesting", "An End request closes a block while a block opened after it is still open (crossed blocks), e.g. AttributeEnd while a TransformBegin is open. Notes point at both Begin requests.",
     "Blocks must nest strictly (RISpec §4); renderers disagree on how to recover, so the same file renders differently.",
     "AttributeBegin\n  TransformBegin\n  Translate 1 0 0\nAttributeEnd", "AttributeBegin\n  TransformBegin\n  Translate 1 0 0\n  TransformEnd\nAttributeEnd"},
    {D::UnclosedBlock, "nesting", "A block is still open at the end of the input; reported at its Begin request, innermost first. Fragments are checked too: an archive that opens a block must close it.",
     "A WorldBegin without WorldEnd never renders; an open AttributeBegin leaks state into whatever reads the archive next.",
     "WorldBegin\n  AttributeBegin\n    Sphere 1 -1 1 360\n  AttributeEnd", "WorldBegin\n  AttributeBegin\n    Sphere 1 -1 1 360\n  AttributeEnd\nWorldEnd"},
    {D::NestedBlock, "nesting", "A block that cannot nest is opened inside itself (World, Frame, Motion, Object) or FrameBegin appears inside World.",
     "Renderers reject the inner Begin with RIE_NESTING and then mis-pair every following End.",
     "FrameBegin 1\n  FrameBegin 2\n  FrameEnd\nFrameEnd", "FrameBegin 1\nFrameEnd\nFrameBegin 2\nFrameEnd"},

    // ---- context ----
    {D::OptionInWorld, "context", "An option request (Format, Projection, Display, Option, ...) appears inside a World block.",
     "Options are frozen at WorldBegin; the renderer reports RIE_NOTOPTIONS and ignores the request.",
     "WorldBegin\n  Format 1920 1080 1\nWorldEnd", "Format 1920 1080 1\nWorldBegin\nWorldEnd"},
    {D::GeometryOutsideWorld, "context", "A geometric primitive appears outside World (and outside Object and inline Archive definitions) in a scene file. Files that start with geometry or attributes are archives and are checked in fragment mode instead.",
     "The renderer reports RIE_NOTPRIMS and drops the primitive.",
     "Format 640 480 1\nSphere 1 -1 1 360\nWorldBegin\nWorldEnd", "Format 640 480 1\nWorldBegin\n  Sphere 1 -1 1 360\nWorldEnd"},
    {D::InvalidInMotion, "context", "A request that cannot be motion-blurred appears inside a Motion block (TransformBegin, CoordinateSystem, ObjectInstance, Procedural, options...).",
     "Motion blocks hold one sample per time of a single moving request; anything else is RIE_BADMOTION.",
     "MotionBegin [0 1]\n  TransformBegin\n  TransformEnd\nMotionEnd", "MotionBegin [0 1]\n  Translate 0 0 0\n  Translate 1 0 0\nMotionEnd"},
    {D::InvalidInObject, "context", "A request that cannot be retained appears inside an Object block: lights and options.",
     "Object blocks record geometry; a light inside one is ignored (Aqsis) or instanced with every copy (others).",
     "ObjectBegin 1\n  LightSource \"pointlight\" 1\nObjectEnd", "LightSource \"pointlight\" 1\nObjectBegin 1\n  Sphere 1 -1 1 360\nObjectEnd"},
    {D::GeometryInCsgOperation, "context", "Geometry directly inside a SolidBegin \"union\", \"intersection\" or \"difference\" block instead of inside a nested \"primitive\" block.",
     "CSG operations combine solids, not surfaces; renderers report RIE_BADSOLID and the result is undefined.",
     "SolidBegin \"union\"\n  Sphere 1 -1 1 360\nSolidEnd", "SolidBegin \"union\"\n  SolidBegin \"primitive\"\n    Sphere 1 -1 1 360\n  SolidEnd\nSolidEnd"},
    {D::MisplacedRequest, "context", "A request appears where its context does not allow it: version or FrameBegin inside a block, WorldBegin inside an Attribute block, ElseIf/Else outside IfBegin.",
     "The renderer reports an illegal state and skips the request.",
     "AttributeBegin\n  WorldBegin\n  WorldEnd\nAttributeEnd", "WorldBegin\n  AttributeBegin\n  AttributeEnd\nWorldEnd"},

    // ---- arguments ----
    {D::InvalidEnum, "arguments", "A string argument with a closed set of values is not one of them (Orientation, ShadingInterpolation, SolidBegin, Patch and Curves types, wrap modes, Basis names, ErrorHandler). Near misses get a \"did you mean\".",
     "Renderers reject the request (RIE_BADTOKEN) and keep the previous state, so the mistake is invisible until the render looks wrong.",
     "Orientation \"insde\"", "Orientation \"inside\""},
    {D::UnknownName, "arguments", "A name from an open set (projection, hider, pixel filter, subdivision scheme or tag, approximation type, procedural type) is not a standard one but is within a small edit distance of one.",
     "Open sets admit renderer plugins, so only likely typos are reported, as warnings.",
     "Projection \"perspectve\" \"fov\" [40]", "Projection \"perspective\" \"fov\" [40]"},
    {D::OutOfRange, "arguments", "A numeric argument is outside its valid range: Format and PixelSamples ≥ 1, Exposure, ShadingRate and filter widths > 0, field of view in (0, 180), 0 < near < far for Clipping, CropWindow inside [0, 1] with min < max, Sides 1 or 2, quadric radii and sweeps not 0, NuPatch min < max, and more.",
     "Renderers report RIE_RANGE and ignore the request, or divide by zero.",
     "Clipping 10 0.1", "Clipping 0.1 10"},

    // ---- declarations ----
    {D::MalformedDeclaration, "declarations", "A Declare string, or an inline declaration in a parameter token, does not parse (missing type, unknown keyword, bad array size).",
     "The renderer rejects the declaration (RIE_SYNTAX), so every later use of the name is undeclared.",
     "Declare \"roughness2\" \"uniform\"", "Declare \"roughness2\" \"uniform float\""},
    {D::UndeclaredParameter, "declarations", "A parameter of a geometric primitive is not predefined, not declared with Declare before use, and not declared inline.",
     "Without a class and type nobody can tell how many values belong to the name; renderers report RIE_BADTOKEN and drop the parameter.",
     "Sphere 1 -1 1 360 \"tint\" [1 0 0]", "Sphere 1 -1 1 360 \"constant color tint\" [1 0 0]"},
    {D::ImplicitParameter, "declarations", "A parameter of a shader, option, attribute or display request is not declared anywhere in the file.",
     "prman takes shader parameter types from the compiled shader and knows its own options and attributes, so such files render there; RISpec renderers (Aqsis, Pixie) reject the parameter. Declare it to be portable.",
     "Surface \"wood\" \"ringscale\" [4]", "Surface \"wood\" \"float ringscale\" [4]"},
    {D::RedeclaredType, "declarations", "Declare gives an already declared (or predefined) name a different class, type or array size.",
     "Implementations disagree: Aqsis lets the last one win, Pixie reports an error; values written for the old type are misread.",
     "Declare \"mix\" \"uniform float\"\nDeclare \"mix\" \"uniform color\"", "Declare \"mix\" \"uniform float\"\nDeclare \"mixcolor\" \"uniform color\""},
    {D::UnusedDeclaration, "declarations", "A name declared with Declare is never used by a parameter list in the scene (not reported for archives, whose declarations may serve the file that reads them).",
     "Usually the leftover of a renamed parameter: the parameter now in use is a different, maybe undeclared, one.",
     "Declare \"Kx\" \"uniform float\"\nWorldBegin\nWorldEnd", "WorldBegin\nWorldEnd"},
    {D::InlineTypeMismatch, "declarations", "An inline declaration gives a name that was declared with Declare a different type or array size (the storage class may differ).",
     "The inline type wins for that parameter only; a shader expecting the declared type receives the wrong number of values.",
     "Declare \"tint\" \"color\"\nSurface \"s\" \"float tint\" [1]", "Declare \"tint\" \"color\"\nSurface \"s\" \"tint\" [1 1 1]"},
    {D::ParameterType, "declarations", "A parameter's values have the wrong element type: real numbers for an integer, numbers for a string, strings for a number.",
     "Renderers reject the parameter (Aqsis: RIE_BADTOKEN for \"int foo\" [1.5]).",
     "Attribute \"dice\" \"binary\" [0.5]", "Attribute \"dice\" \"binary\" [1]"},
    {D::DuplicateParameter, "declarations", "The same parameter name appears twice in one parameter list.",
     "Most renderers keep the last value; the first one was probably meant for another parameter.",
     "Surface \"plastic\" \"Kd\" [0.5] \"Kd\" [0.8]", "Surface \"plastic\" \"Kd\" [0.5] \"Ks\" [0.8]"},

    // ---- counts ----
    {D::ValueCountShort, "counts", "A parameter has fewer values than its class and type require for the primitive it is on (§6: constant 1, uniform per face, varying per corner, vertex per control point, facevarying per face-vertex; × values per element), or than its type needs on a shader or option. Color and Opacity need ColorSamples values.",
     "Renderers read past the array (crash or garbage) or reject the primitive with RIE_CONSISTENCY.",
     "Polygon \"P\" [0 0 0 1 0 0 1 1 0] \"Cs\" [1 0 0 0 1 0]", "Polygon \"P\" [0 0 0 1 0 0 1 1 0] \"Cs\" [1 0 0 0 1 0 0 0 1]"},
    {D::ValueCountLong, "counts", "A parameter has more values than its class and type require.",
     "The extra values are ignored; often a sign that the class is wrong (vertex data declared uniform).",
     "Sphere 1 -1 1 360 \"constant float Ka\" [1 1]", "Sphere 1 -1 1 360 \"constant float Ka\" [1]"},
    {D::MissingPosition, "counts", "A primitive that needs positions (Polygon family, patches, SubdivisionMesh, Points, Curves) has no \"P\", \"Pw\" or \"Pz\".",
     "Nothing can be rendered; renderers report RIE_MISSINGDATA.",
     "Polygon \"N\" [0 0 1 0 0 1 0 0 1]", "Polygon \"P\" [0 0 0 1 0 0 1 1 0]"},
    {D::IndexOutOfRange, "counts", "A vertex index of PointsPolygons, PointsGeneralPolygons or SubdivisionMesh is negative or not below the number of vertices given by \"P\"; or a Blobby code entry reads outside the floats or strings arrays (leaves 1000-1004) or names an item not yet defined (operators 0-7).",
     "Renderers read outside the vertex arrays: a crash, or faces stretched to garbage.",
     "PointsPolygons [3] [0 1 3] \"P\" [0 0 0 1 0 0 1 1 0]", "PointsPolygons [3] [0 1 2] \"P\" [0 0 0 1 0 0 1 1 0]"},
    {D::VertexCountMismatch, "counts", "The per-face vertex counts do not add up: Σnvertices ≠ length of the index array, Σnloops ≠ number of loops, or the GeneralPolygon loops ≠ the vertices of \"P\".",
     "Faces after the first mismatch use the wrong vertices.",
     "PointsPolygons [3 3] [0 1 2 2 1] \"P\" [0 0 0 1 0 0 1 1 0]", "PointsPolygons [3] [0 1 2] \"P\" [0 0 0 1 0 0 1 1 0]"},
    {D::KnotVector, "counts", "A NuPatch knot vector does not have n + order values, or decreases; or the TrimCurve arrays disagree (order, min, max and n need one value per curve, knot Σ(order + n), u, v and w Σn).",
     "Renderers reject the patch or evaluate the basis with out-of-bounds knots.",
     "NuPatch 4 4 [0 0 0 0 1 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"Pw\" [...]", "NuPatch 4 4 [0 0 0 0 1 1 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"Pw\" [...]"},
    {D::SubdivTags, "counts", "SubdivisionMesh tag arrays are inconsistent: nargs must have 2 entries per tag (3 for HierarchicalSubdivisionMesh), intargs and floatargs must hold exactly the counts nargs announce, and hole, crease, corner and interpolateboundary need their arities.",
     "The tag arguments of every later tag are shifted; creases land on the wrong edges.",
     "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"crease\"] [2] [0 1] [] \"P\" [...]", "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"crease\"] [2 1] [0 1] [5] \"P\" [...]"},
    {D::BasisStepMismatch, "counts", "A bicubic PatchMesh nu/nv or a cubic Curves vertex count does not fit the current basis step (nonperiodic: 4 + k·step; periodic: a multiple of step).",
     "The last partial segment is dropped or the renderer rejects the primitive; usually the Basis request is not the one the exporter assumed.",
     "Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [5] \"nonperiodic\" \"P\" [...]", "Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [7] \"nonperiodic\" \"P\" [...]"},
    {D::MotionSampleCount, "counts", "A Motion block holds a different number of requests than MotionBegin has times (or none at all).",
     "Renderers report RIE_BADMOTION and drop the whole block.",
     "MotionBegin [0 0.5 1]\n  Translate 0 0 0\n  Translate 1 0 0\nMotionEnd", "MotionBegin [0 1]\n  Translate 0 0 0\n  Translate 1 0 0\nMotionEnd"},
    {D::MotionMixedRequests, "counts", "The requests of a Motion block are not samples of one request: different requests, different parameter names, or (for primitives) different argument sizes.",
     "Only samples of the same request can be interpolated; renderers report RIE_BADMOTION.",
     "MotionBegin [0 1]\n  Translate 0 0 0\n  Rotate 10 0 1 0\nMotionEnd", "MotionBegin [0 1]\n  Rotate 0 0 1 0\n  Rotate 10 0 1 0\nMotionEnd"},
    {D::MotionTimes, "counts", "MotionBegin times do not strictly increase.",
     "prman requires increasing times; other renderers interpolate backwards.",
     "MotionBegin [1 0]", "MotionBegin [0 1]"},

    // ---- values ----
    {D::NonFinite, "values", "A float argument or parameter value is NaN or infinite (for example an exporter's 1e39 overflow).",
     "NaN propagates through every transform and shading computation: black pixels, or a renderer that hangs in its bounding-box code.",
     "Translate 0 1e39 0", "Translate 0 1 0"},
    {D::SingularTransform, "values", "A Scale, Transform or ConcatTransform is singular or nearly so (a zero scale, a matrix with no inverse, or |det| under 1e-9 of the product of its row norms: the rule ribrender applies to the CTM), or a Skew angle cannot be reached.",
     "Normals and object-space shading need the inverse transform; a singular one gives NaNs or flat, black geometry.",
     "Scale 1 0 1", "Scale 1 0.001 1"},
    {D::DegeneratePolygon, "values", "A Polygon, a PointsPolygons face, or a loop (outline or hole) of a GeneralPolygon or PointsGeneralPolygons face has fewer than three vertices or no area (collinear or coincident points). One finding per primitive: the first bad face or loop, with the number of others in a note.",
     "Degenerate faces have no normal; they render as cracks or NaN-shaded pixels.",
     "Polygon \"P\" [0 0 0 1 0 0 2 0 0]", "Polygon \"P\" [0 0 0 1 0 0 1 1 0]"},

    // ---- handles ----
    {D::UndefinedHandle, "handles", "ObjectInstance names an object, or Illuminate a light, that was never defined (not reported in archives, whose handles may come from the includer).",
     "Renderers report RIE_BADHANDLE; the instance or the light switch is silently missing.",
     "WorldBegin\n  ObjectInstance 7\nWorldEnd", "ObjectBegin 7\n  Sphere 1 -1 1 360\nObjectEnd\nWorldBegin\n  ObjectInstance 7\nWorldEnd"},
    {D::DuplicateHandle, "handles", "An object or light handle is defined twice in the same World (or twice at top level).",
     "The second definition replaces the first: earlier ObjectInstance or Illuminate requests meant the old one.",
     "LightSource \"pointlight\" 1\nLightSource \"spotlight\" 1", "LightSource \"pointlight\" 1\nLightSource \"spotlight\" 2"},

    // ---- references ----
    {D::AbsolutePath, "references", "A ReadArchive, DelayedReadArchive or Procedural2 path is absolute (/..., \\\\..., C:...).",
     "Absolute paths tie the scene to one machine's layout; farm nodes and other sites mount assets elsewhere.",
     "ReadArchive \"/home/me/show/set.rib\"", "Option \"searchpath\" \"archive\" [\"/home/me/show:@\"]\nReadArchive \"set.rib\""},
    {D::UnsafeProcedural, "references", "A Procedural \"RunProgram\" or \"DynamicLoad\" (or Procedural2 DynamicLoad) runs external code at render time. ribcheck never runs it.",
     "Rendering an untrusted RIB with such procedurals executes arbitrary programs on the farm; review them like scripts.",
     "Procedural \"RunProgram\" [\"gen.py\" \"\"] [-1 1 -1 1 -1 1]", "Procedural \"DelayedReadArchive\" [\"gen_output.rib\"] [-1 1 -1 1 -1 1]"},

    // ---- profile ----
    {D::ExtensionRequest, "profile", "With --profile rispec: a request that is not part of RISpec 3.2 (a Pixar RenderMan, Aqsis or Pixie extension). With --profile prman: an Aqsis or Pixie request.",
     "Portable scenes must keep to the request set every target renderer knows; others skip unknown requests.",
     "Bxdf \"PxrDiffuse\" \"d1\"", "Surface \"matte\""},
    {D::RemovedRequest, "profile", "With --profile prman: a request of the RSL era that current Pixar RenderMan no longer supports (Surface, LightSource, Imager, Displacement, ...).",
     "RenderMan 22 and later ignore these requests; the scene renders without its shading.",
     "Surface \"plastic\"", "Bxdf \"PxrSurface\" \"mat1\""},

    // ---- tolerated exporter quirks (issue 13) ----
    {D::SubdivTagSpareValues, "quirks", "A SubdivisionMesh \"hole\" tag with its face indices and 1 float, or an \"interpolateboundary\" tag with at most 1 int and 1 float: the shape a Maya exporter writes. The float is not part of either tag.",
     "Renderers read what the tag uses and skip the spare value, so the scene renders as meant; the float still costs a reader that follows RISpec to the letter its tag alignment. Ignore the rule (`--ignore subdiv-tag-spare-values`) for files from that exporter.",
     "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"interpolateboundary\"] [1 1] [1] [0] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]",
     "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3] [\"interpolateboundary\"] [1 0] [1] [] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]"},
    {D::LightInObject, "quirks", "A RIS `Light` inside an Object block (default profile; `--profile prman` accepts it, `--profile rispec` reports invalid-in-object).",
     "RenderMan 24 and later retain lights in Object blocks and instance them with every ObjectInstance (Houdini's exporter relies on it); older renderers and other implementations drop or reject them.",
     "WorldBegin\nObjectBegin 1\n  Light \"PxrSphereLight\" \"lamp\"\nObjectEnd\nWorldEnd",
     "WorldBegin\nLight \"PxrSphereLight\" \"lamp\"\nObjectBegin 1\n  Sphere 1 -1 1 360\nObjectEnd\nWorldEnd"},

    // ---- suppressions ----
    {D::UnusedSuppression, "suppressions", "A `# ribcheck: disable=rule` comment did not suppress anything on the next request (or a `disable-file=` anywhere in the file).",
     "Stale suppressions hide the next real problem of that kind; remove them once the cause is fixed.",
     "# ribcheck: disable=out-of-range\nSides 2", "Sides 2"},
    {D::InvalidSuppression, "suppressions", "A ribcheck suppression comment names a rule id that does not exist.",
     "A misspelled rule id suppresses nothing, so the finding it was meant for still fails the build.",
     "# ribcheck: disable=out-of-rang\nSides 3", "# ribcheck: disable=out-of-range\nSides 3"},
};

}  // namespace

std::span<const RuleDoc> ruleDocs() {
    static const std::vector<RuleDoc> sorted = [] {
        std::vector<RuleDoc> v(std::begin(kDocs), std::end(kDocs));
        std::sort(v.begin(), v.end(), [](const RuleDoc& a, const RuleDoc& b) { return a.code < b.code; });
        return v;
    }();
    return sorted;
}

const RuleDoc* findRuleDoc(DiagCode code) {
    for (const RuleDoc& d : ruleDocs())
        if (d.code == code) return &d;
    return nullptr;
}

std::span<const std::string_view> ruleGroups() { return kGroups; }

namespace {
void indent(std::ostringstream& os, std::string_view text, std::string_view prefix) {
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t nl = std::min(text.find('\n', start), text.size());
        os << prefix << text.substr(start, nl - start) << '\n';
        start = nl + 1;
    }
}
}  // namespace

std::string explainRule(const RuleDoc& doc) {
    const DiagInfo& info = diagInfo(doc.code);
    std::ostringstream os;
    os << info.id << " (" << static_cast<unsigned>(doc.code) << "): " << info.summary << "\n\n";
    os << "  default severity: " << toString(info.severity) << "\n";
    os << "  RenderMan category: " << toString(info.category) << "\n";
    os << "  group: " << doc.group << "\n\n";
    os << "What it catches:\n";
    indent(os, doc.what, "  ");
    os << "\nWhy it matters:\n";
    indent(os, doc.why, "  ");
    os << "\nExample:\n";
    indent(os, doc.bad, "    ");
    os << "\nFixed:\n";
    indent(os, doc.fixed, "    ");
    return os.str();
}

std::string rulesMarkdown() {
    std::ostringstream os;
    os << "<!-- Generated by `ribcheck --list-rules --format markdown`; do not edit. -->\n";
    os << "# ribcheck rules\n\n";
    os << "Each rule has a stable id (used in `--select`, `--ignore`, `.ribcheck.toml` and\n"
          "`# ribcheck: disable=` comments), a default severity and the RenderMan error category\n"
          "(RIE_*) it corresponds to. `ribcheck --explain RULE` prints the same text.\n\n";
    os << "## Severity policy\n\n"
          "- **error**: a conforming renderer rejects the request, or renders something other than\n"
          "  what was written (shifted values, lost geometry, a different nesting).\n"
          "- **warning**: legal, but non-portable, suspicious or wasteful; the image is what was\n"
          "  written on at least the renderers of the profile.\n"
          "- **tolerated exporter quirks** (group `quirks`): a shape real exporters write that\n"
          "  renderers accept although the letter of the specification does not; warnings with a\n"
          "  rule id of their own, so a pipeline can `--select` or `--ignore` exactly them.\n"
          "- The profile decides what is legal: `default` accepts RISpec 3.2 and current Pixar\n"
          "  RenderMan vocabulary (docs/renderman-vocabulary.md), `prman` also reports what\n"
          "  RenderMan 22+ dropped, `rispec` keeps to RISpec 3.2 alone.\n\n";
    os << "| id | code | severity | category | group | summary |\n|---|---|---|---|---|---|\n";
    for (const RuleDoc& d : ruleDocs()) {
        const DiagInfo& info = diagInfo(d.code);
        os << "| [`" << info.id << "`](#" << info.id << ") | " << static_cast<unsigned>(d.code) << " | "
           << toString(info.severity) << " | " << toString(info.category) << " | " << d.group << " | "
           << info.summary << " |\n";
    }
    for (std::string_view group : kGroups) {
        bool any = false;
        for (const RuleDoc& d : ruleDocs()) {
            if (d.group != group) continue;
            if (!any) os << "\n## " << group << "\n";
            any = true;
            const DiagInfo& info = diagInfo(d.code);
            os << "\n### " << info.id << "\n\n";
            os << "*" << toString(info.severity) << ", " << toString(info.category) << ", code "
               << static_cast<unsigned>(d.code) << "* — " << info.summary << ".\n\n";
            os << "**What it catches.** " << d.what << "\n\n";
            os << "**Why it matters.** " << d.why << "\n\n";
            os << "Bad:\n\n```\n" << d.bad << "\n```\n\nFixed:\n\n```\n" << d.fixed << "\n```\n";
        }
    }
    return os.str();
}

}  // namespace rib
