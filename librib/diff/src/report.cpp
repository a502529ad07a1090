// SPDX-License-Identifier: Apache-2.0
// Tolerances, ignore rules and the spelling of changes for people (one line each, --stat).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "rib/diff/diff.hpp"
#include "rib/spelling.hpp"

namespace rib::diff {

std::uint64_t ulpDistance(float a, float b) {
    // Map the bit patterns onto a line where adjacent floats are adjacent integers.
    auto ordered = [](float f) {
        const auto bits = std::bit_cast<std::uint32_t>(f);
        return (bits & 0x80000000u) ? -static_cast<std::int64_t>(bits & 0x7FFFFFFFu) - 1
                                    : static_cast<std::int64_t>(bits);
    };
    const std::int64_t x = ordered(a), y = ordered(b);
    return static_cast<std::uint64_t>(x > y ? x - y : y - x);
}

bool Tolerance::equal(float a, float b) const {
    if (std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b)) return true;
    if (std::isnan(a) || std::isnan(b)) return false;
    if (ulps && ulpDistance(a, b) <= ulps) return true;
    const double d = std::fabs(static_cast<double>(a) - static_cast<double>(b));
    if (abs > 0 && d <= abs) return true;
    if (rel > 0 && d <= rel * std::max(std::fabs(static_cast<double>(a)), std::fabs(static_cast<double>(b))))
        return true;
    return false;
}

std::optional<IgnoreRule> parseIgnoreRule(std::string_view text, std::string* why) {
    std::size_t cut = text.find_first_of(": ");
    std::string_view name = text.substr(0, cut), arg = cut == std::string_view::npos ? "" : text.substr(cut + 1);
    while (!arg.empty() && arg.front() == ' ') arg.remove_prefix(1);
    if (arg.size() >= 2 && arg.front() == '"' && arg.back() == '"') arg = arg.substr(1, arg.size() - 2);
    const RequestInfo* info = findRequest(name);
    if (!info) {
        if (why) *why = "unknown request '" + displayText(name) + "'";
        return std::nullopt;
    }
    return IgnoreRule{info->id, std::string(arg)};
}

std::string_view toString(ChangeKind k) {
    switch (k) {
        case ChangeKind::RequestRemoved: return "request-removed";
        case ChangeKind::RequestAdded: return "request-added";
        case ChangeKind::BlockRemoved: return "block-removed";
        case ChangeKind::BlockAdded: return "block-added";
        case ChangeKind::BlockMoved: return "block-moved";
        case ChangeKind::ArgumentChanged: return "argument-changed";
        case ChangeKind::ParameterChanged: return "parameter-changed";
        case ChangeKind::ParameterRemoved: return "parameter-removed";
        case ChangeKind::ParameterAdded: return "parameter-added";
        case ChangeKind::DeclarationChanged: return "declaration-changed";
        case ChangeKind::CommentRemoved: return "comment-removed";
        case ChangeKind::CommentAdded: return "comment-added";
    }
    return "change";
}

std::string toString(const Position& p) {
    if (!p.valid) return "-";
    if (p.line == 0) return p.file + ":@" + std::to_string(p.offset);
    return p.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

namespace {

std::string where(const Change& c) {
    std::string s = c.path;
    if (!c.request.empty() && c.kind != ChangeKind::BlockRemoved && c.kind != ChangeKind::BlockAdded &&
        c.kind != ChangeKind::BlockMoved) {
        if (!s.empty()) s += " / ";
        s += c.request;
    }
    return s.empty() ? std::string("(top level)") : s;
}

std::string valueDetail(const Change& c) {
    std::string s;
    if (c.elements > 8) s += " [" + std::to_string(c.firstIndex) + "]";
    s += ": " + c.oldValue + " -> " + c.newValue;
    std::string extra;
    if (c.elements > 1 && c.differing > 1) extra = std::to_string(c.differing) + " of " + std::to_string(c.elements) + " values differ";
    if (c.ulps) {
        if (!extra.empty()) extra += ", at most ";
        extra += std::to_string(*c.ulps) + (*c.ulps == 1 ? " ULP" : " ULPs");
    }
    if (!extra.empty()) s += " (" + extra + ")";
    return s;
}

}  // namespace

std::string formatChange(const Change& c) {
    std::string s = toString(c.a) + " " + toString(c.b) + ": " + where(c) + ": ";
    switch (c.kind) {
        case ChangeKind::RequestRemoved: s += "request removed"; break;
        case ChangeKind::RequestAdded: s += "request added"; break;
        case ChangeKind::CommentRemoved: s += "comment removed: " + c.oldValue; break;
        case ChangeKind::CommentAdded: s += "comment added: " + c.newValue; break;
        case ChangeKind::BlockRemoved:
        case ChangeKind::BlockAdded:
        case ChangeKind::BlockMoved:
            s += "block " + std::string(c.kind == ChangeKind::BlockRemoved ? "removed"
                                        : c.kind == ChangeKind::BlockAdded ? "added"
                                                                           : "moved") +
                 ": " + c.what + " (" + std::to_string(c.requests) + (c.requests == 1 ? " request)" : " requests)");
            break;
        case ChangeKind::ArgumentChanged:
        case ChangeKind::ParameterChanged: s += c.what + valueDetail(c); break;
        case ChangeKind::ParameterRemoved: s += c.what + " removed: " + c.oldValue; break;
        case ChangeKind::ParameterAdded: s += c.what + " added: " + c.newValue; break;
        case ChangeKind::DeclarationChanged: s += c.what + " declaration changed: " + c.oldValue + " -> " + c.newValue; break;
    }
    return s;
}

void StatCollector::change(const Change& c) {
    std::string block = c.path.empty() ? std::string("(top level)") : c.path;
    auto it = m_blocks.find(block);
    Counts* counts = &m_others;
    if (it != m_blocks.end()) counts = &it->second;
    else if (m_blocks.size() < m_maxBlocks) counts = &m_blocks[block];
    switch (c.kind) {
        case ChangeKind::RequestRemoved:
        case ChangeKind::BlockRemoved:
        case ChangeKind::ParameterRemoved:
        case ChangeKind::CommentRemoved: ++counts->removed; break;
        case ChangeKind::RequestAdded:
        case ChangeKind::BlockAdded:
        case ChangeKind::ParameterAdded:
        case ChangeKind::CommentAdded: ++counts->added; break;
        case ChangeKind::BlockMoved: ++counts->moved; break;
        default: ++counts->changed; break;
    }
}

std::string StatCollector::format() const {
    auto line = [](const std::string& name, const Counts& k) {
        std::string s = " " + name + " |";
        auto part = [&](std::uint64_t n, const char* what) {
            if (!n) return;
            if (s.back() != '|') s += ',';
            s += " " + std::to_string(n) + " " + what;
        };
        part(k.changed, "changed");
        part(k.added, "added");
        part(k.removed, "removed");
        part(k.moved, "moved");
        return s + "\n";
    };
    std::string out;
    Counts total;
    for (const auto& [name, k] : m_blocks) {
        out += line(name, k);
        total.changed += k.changed, total.added += k.added, total.removed += k.removed, total.moved += k.moved;
    }
    if (m_others.total()) {
        out += line("(other blocks)", m_others);
        total.changed += m_others.changed, total.added += m_others.added, total.removed += m_others.removed,
            total.moved += m_others.moved;
    }
    const std::size_t blocks = m_blocks.size() + (m_others.total() ? 1 : 0);
    out += " " + std::to_string(total.total()) + (total.total() == 1 ? " change" : " changes") + " in " +
           std::to_string(blocks) + (blocks == 1 ? " block\n" : " blocks\n");
    return out;
}

}  // namespace rib::diff
