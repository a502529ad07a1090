// SPDX-License-Identifier: Apache-2.0
// SceneBuilder objects and archives: deep copies of recorded calls (ObjectBegin and ArchiveBegin
// bodies), their replay under one budget, and ReadArchive through the loader.
#include <string>

#include "builder.hpp"

namespace rib::render::detail {

std::string_view StoredCall::keep(std::string_view s) {
    strings.emplace_back(s);
    return strings.back();
}

Value StoredCall::copyValue(const Value& v) {
    Value out = v;
    if (!v.ints.empty()) {
        ints.emplace_back(v.ints.begin(), v.ints.end());
        out.ints = ints.back();
    }
    if (!v.floats.empty()) {
        floats.emplace_back(v.floats.begin(), v.floats.end());
        out.floats = floats.back();
    }
    if (!v.strings.empty()) {
        std::vector<std::string_view> sv;
        for (auto s : v.strings) sv.push_back(keep(s));
        views.push_back(std::move(sv));
        out.strings = views.back();
    }
    return out;
}

void StoredCall::copyFrom(const Call& c) {
    id = c.id;
    range = c.range;
    nameRange = c.nameRange;
    declarations = c.declarations;
    for (const Value& v : c.args) args.push_back(copyValue(v));
    for (const Param& p : c.params) {
        Param q = p;
        q.token = keep(p.token);
        q.name = keep(p.name);
        q.value = copyValue(p.value);
        params.push_back(q);
    }
}

Call StoredCall::call() const {
    Call c;
    c.id = id;
    c.range = range;
    c.nameRange = nameRange;
    c.args = args;
    c.params = params;
    c.declarations = declarations;
    return c;
}


// Objects and inline archives that instance each other can multiply the work of a small
// file without bound (30 objects each instancing the previous twice replay 2^30 calls), so
// every replayed call counts against one budget, whatever replays it.
void Impl::replay(std::shared_ptr<const StoredBody> body, const Call& from) {
    if (replayDepth > 32) return;
    if (replayedRequests > opt.maxReplayedRequests) return;   // reported when it was exceeded
    ++replayDepth;
    for (const auto& sc : *body) {
        if (++replayedRequests > opt.maxReplayedRequests) {
            if (replayedRequests == opt.maxReplayedRequests + 1)   // once; enclosing replays stop silently
                diags.report(DiagCode::ArchiveBudget, from.range,
                             "replay budget exceeded: more than " + std::to_string(opt.maxReplayedRequests) +
                                 " requests replayed from objects and inline archives; raise it with "
                                 "--max-replayed-requests (BuildOptions::maxReplayedRequests)");
            break;
        }
        request(sc->call());
    }
    --replayDepth;
}

void Impl::readArchive(const Call& c, std::string_view name) {
    if (auto it = inlineArchives.find(std::string(name)); it != inlineArchives.end()) {
        replay(it->second, c);
        return;
    }
    if (!opt.loadArchive) {
        note("ReadArchive", c.range, DiagCode::RenderUnsupportedRequest,
             "ReadArchive without an archive loader; ignored", "");
        return;
    }
    if (archiveDepth > 64) {
        diags.report(DiagCode::RenderArchiveNotFound, c.range, "archives nested deeper than 64; not read");
        return;
    }
    ++archiveDepth;
    RequestHandler* self = nullptr;
    struct Forward final : RequestHandler {
        Impl* impl;
        explicit Forward(Impl* i) : impl(i) {}
        void request(const Call& call) override { impl->request(call); }
    } forward(this);
    self = &forward;
    opt.loadArchive(name, c.range, *self);
    --archiveDepth;
}

}  // namespace rib::render::detail
