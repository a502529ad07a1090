// SPDX-License-Identifier: Apache-2.0
// The request table: lookups, signatures and the facts' Appendix A invariants.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "rib/request.hpp"

using namespace rib;

TEST_CASE("every request name is found and maps back to its own id", "[request]") {
    std::set<std::string_view> names;
    for (const RequestInfo& info : allRequests()) {
        INFO(info.name);
        CHECK(names.insert(info.name).second);
        const RequestInfo* found = findRequest(info.name);
        REQUIRE(found != nullptr);
        CHECK(found->id == info.id);
        CHECK(&requestInfo(info.id) == found);
    }
    CHECK(names.size() == kRequestCount);
}

TEST_CASE("request lookup is exact and case-sensitive", "[request]") {
    CHECK(findRequest("version") != nullptr);
    CHECK(findRequest("Version") == nullptr);
    CHECK(findRequest("sphere") == nullptr);
    CHECK(findRequest("") == nullptr);
    CHECK(findRequest("SphereX") == nullptr);
    CHECK(findRequest("Bxdf")->origin == Origin::Prman);
}

TEST_CASE("signatures expand to the argument kinds of Appendix A", "[request]") {
    const RequestInfo& sphere = requestInfo(RequestId::Sphere);
    REQUIRE(sphere.args.size() == 1);
    CHECK(sphere.args[0].kind == ArgKind::Floats);
    CHECK(sphere.args[0].count == 4);
    CHECK(sphere.params == ParamListKind::Opt);
    CHECK(sphere.context == Context::Geo);

    const RequestInfo& nupatch = requestInfo(RequestId::NuPatch);
    CHECK(nupatch.args.size() == 10);
    CHECK(nupatch.minArgs == 10);
    CHECK(nupatch.args[2].kind == ArgKind::FloatArray);

    const RequestInfo& subdiv = requestInfo(RequestId::SubdivisionMesh);
    REQUIRE(subdiv.args.size() == 7);
    CHECK(subdiv.minArgs == 3);
    CHECK_FALSE(subdiv.args[2].optional);
    CHECK(subdiv.args[3].optional);
    CHECK(subdiv.args[3].kind == ArgKind::StringArray);

    const RequestInfo& dof = requestInfo(RequestId::DepthOfField);
    CHECK(dof.args.size() == 3);
    CHECK(dof.minArgs == 0);

    CHECK(requestInfo(RequestId::ConcatTransform).args[0].kind == ArgKind::Matrix);
    CHECK(requestInfo(RequestId::ConcatTransform).args[0].count == 16);
    CHECK(requestInfo(RequestId::Bound).args[0].count == 6);
    CHECK(requestInfo(RequestId::Basis).args[0].kind == ArgKind::Basis);
    CHECK(requestInfo(RequestId::Color).args[0].kind == ArgKind::Color);
    CHECK(requestInfo(RequestId::LightSource).args[1].kind == ArgKind::Handle);
}

TEST_CASE("every Begin has exactly one End of the same block", "[request]") {
    for (const RequestInfo& info : allRequests()) {
        if (info.role != BlockRole::Begin) continue;
        INFO(info.name);
        int ends = 0;
        for (const RequestInfo& other : allRequests())
            if (other.block == info.block && other.role == BlockRole::End) ++ends;
        CHECK(ends == 1);
    }
    for (const RequestInfo& info : allRequests()) {
        INFO(info.name);
        CHECK((info.role == BlockRole::End) == (info.context == Context::End));
        if (info.role == BlockRole::End) CHECK(info.args.empty());
    }
}

TEST_CASE("did-you-mean finds near misses of request names", "[request]") {
    REQUIRE(suggestRequest("TransforBegin") != nullptr);
    CHECK(suggestRequest("TransforBegin")->id == RequestId::TransformBegin);
    CHECK(suggestRequest("AttributBegin")->id == RequestId::AttributeBegin);
    CHECK(suggestRequest("sphere")->id == RequestId::Sphere);
    CHECK(suggestRequest("Worldbegin")->id == RequestId::WorldBegin);
    CHECK(suggestRequest("Polgyon")->id == RequestId::Polygon);   // transposition
    CHECK(suggestRequest("Frobnicate") == nullptr);
}

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[request]") {
    CHECK(editDistance("kitten", "sitting", 10, false) == 3);
    CHECK(editDistance("abc", "abc") == 0);
    CHECK(editDistance("abc", "acb") == 1);
    CHECK(editDistance("", "abc") == 3);
    CHECK(editDistance("ABC", "abc", 4, true) == 0);
    CHECK(editDistance("ABC", "abc", 4, false) == 3);
    CHECK(editDistance("a", "abcdefgh", 2) == 3);   // past the limit: limit + 1
    CHECK(editDistance("abcd", "wxyz", 10) == 4);
    CHECK(editDistance("abcd", "wxyz", 2) == 3);    // same length, histograms far apart
    CHECK(editDistance("abcd", "dbca", 2) == 2);    // same histogram, two substitutions
    const std::string longName(70, 'a');            // longer than the rows kept on the stack
    CHECK(editDistance(longName, longName + "b", 4) == 1);
    CHECK(editDistance(longName + "xy", longName + "yx", 4) == 1);
}
