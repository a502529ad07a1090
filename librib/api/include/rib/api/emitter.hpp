// SPDX-License-Identifier: Apache-2.0
// The typed C++ API for programs that write requests: one member function per request of
// the request table (generated from requests.def), feeding any RequestHandler (a writer, the
// validator, the scene builder, a test recorder).
//
//   rib::api::Emitter ri(handler);
//   ri.WorldBegin();
//   ri.Sphere(1, -1, 1, 360, {{"constant color Cs", {1.f, 0.f, 0.f}}});
//   ri.PointsPolygons(nverts, verts, {{"P", points}, {"N", normals}});
//   ri.WorldEnd();
//
// Function names are the request names, as RequestId spells them; positional arguments come
// in the table's order with the table's kinds (values.hpp); parameter tokens are resolved
// as the parser resolves them: an inline declaration, then the Declares emitted so far, then
// the standard declarations. Nothing is copied: the Call's values are views of the
// arguments, valid for the handler call (the Call lifetime rule of handler.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "rib/api/requests.gen.hpp"
#include "rib/api/values.hpp"
#include "rib/declare.hpp"
#include "rib/handler.hpp"

namespace rib::api {

class Emitter : public TypedRequests<Emitter> {
public:
    explicit Emitter(RequestHandler& out);
    Emitter(const Emitter&) = delete;
    Emitter& operator=(const Emitter&) = delete;

    /// The one way requests leave: resolves `params`, builds the Call and hands it on.
    /// Declare and ColorSamples update the state later requests are resolved with.
    void emitRequest(RequestId id, std::span<const Value> args, Params params);
    /// A `#` comment, or a `##` structure comment (RiArchiveRecord's "comment"/"structure").
    void comment(std::string_view text, bool structure = false);

    /// The declarations in force (the standard ones and every Declare emitted).
    const DeclarationTable& declarations() const { return m_declarations; }
    /// Floats per colour (ColorSamples), for Color and Opacity and colour parameters.
    std::uint32_t colorSamples() const { return m_colorSamples; }
    RequestHandler& target() { return m_out; }
    /// Resolves a token the way emitRequest() does (for bindings that size values from the
    /// declaration before writing, as the C binding must).
    void resolve(std::string_view token, Param& out);

private:
    struct Resolved {
        TypeSpec spec;
        DeclSource source;
        std::uint32_t nameOffset, nameSize;
        std::uint64_t generation;
    };
    struct Hash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
    };

    RequestHandler& m_out;
    DeclarationTable m_declarations;
    std::uint32_t m_colorSamples = 3;
    std::uint64_t m_generation = 0;   // bumped by every Declare: cached resolutions expire
    std::unordered_map<std::string, Resolved, Hash, std::equal_to<>> m_cache;
    std::vector<Param> m_params;       // reused from call to call
    std::vector<float> m_converted;    // integers given for float parameters
    std::uint32_t m_depth = 0;         // emitRequest re-entered from a handler
};

}  // namespace rib::api
