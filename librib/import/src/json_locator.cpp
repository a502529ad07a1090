// SPDX-License-Identifier: Apache-2.0
// A tolerant JSON walker: skips values without building them, to map paths to offsets.
#include "json_locator.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace rib::import::detail {

namespace {

std::size_t skipWs(std::string_view s, std::size_t p) {
    while (p < s.size() && (s[p] == ' ' || s[p] == '\t' || s[p] == '\n' || s[p] == '\r')) ++p;
    return p;
}

// string ::= '"' (char | '\' any)* '"'   -> position after the closing quote
std::size_t skipString(std::string_view s, std::size_t p) {
    ++p;
    while (p < s.size()) {
        // memchr to the next quote; it closes the string unless an odd run of backslashes
        // precedes it.
        const void* q = std::memchr(s.data() + p, '"', s.size() - p);
        if (!q) return s.size();
        std::size_t at = static_cast<std::size_t>(static_cast<const char*>(q) - s.data());
        std::size_t slashes = 0;
        while (at - slashes > p && s[at - slashes - 1] == '\\') ++slashes;
        if (slashes % 2 == 0) return at + 1;
        p = at + 1;
    }
    return s.size();
}

// The bytes a container scan must look at: quotes and brackets.
constexpr std::array<bool, 256> kStructural = [] {
    std::array<bool, 256> t{};
    for (unsigned char c : {'"', '{', '[', '}', ']'}) t[c] = true;
    return t;
}();

// value ::= object | array | string | literal; containers are skipped by bracket depth,
// ignoring brackets inside strings.
std::size_t skipValue(std::string_view s, std::size_t p) {
    p = skipWs(s, p);
    if (p >= s.size()) return p;
    if (s[p] == '"') return skipString(s, p);
    if (s[p] == '{' || s[p] == '[') {
        int depth = 0;
        const std::size_t n = s.size();
        while (p < n) {
            while (p < n && !kStructural[static_cast<unsigned char>(s[p])]) ++p;
            if (p >= n) break;
            char c = s[p];
            if (c == '"') {
                p = skipString(s, p);
                continue;
            }
            if (c == '{' || c == '[') ++depth;
            else if (--depth == 0) return p + 1;
            ++p;
        }
        return p;
    }
    while (p < s.size() && s[p] != ',' && s[p] != '}' && s[p] != ']' && s[p] != ' ' && s[p] != '\n' &&
           s[p] != '\r' && s[p] != '\t')
        ++p;
    return p;
}

// Returns the start of the member/element value, or npos.
std::size_t step(std::string_view s, std::size_t p, const JsonStep& st) {
    p = skipWs(s, p);
    if (p >= s.size()) return std::string_view::npos;
    if (!st.key.empty()) {
        if (s[p] != '{') return std::string_view::npos;
        ++p;
        while (true) {
            p = skipWs(s, p);
            if (p >= s.size() || s[p] != '"') return std::string_view::npos;
            std::size_t kEnd = skipString(s, p);
            std::string_view key = s.substr(p + 1, kEnd - p - 2);
            p = skipWs(s, kEnd);
            if (p >= s.size() || s[p] != ':') return std::string_view::npos;
            p = skipWs(s, p + 1);
            if (key == st.key) return p;
            p = skipWs(s, skipValue(s, p));
            if (p >= s.size() || s[p] != ',') return std::string_view::npos;
            ++p;
        }
    }
    if (s[p] != '[') return std::string_view::npos;
    ++p;
    for (int i = 0;; ++i) {
        p = skipWs(s, p);
        if (p >= s.size() || s[p] == ']') return std::string_view::npos;
        if (i == st.index) return p;
        p = skipWs(s, skipValue(s, p));
        if (p >= s.size() || s[p] != ',') return std::string_view::npos;
        ++p;
    }
}

}  // namespace

JsonLocator::JsonLocator(FileId file, std::string_view json, std::uint64_t base, bool binary)
    : m_file(file), m_json(json), m_base(base), m_binary(binary) {}

SourceRange JsonLocator::file() const {
    SourceRange r;
    r.file = m_file;
    if (!m_binary) {
        r.line = 1;
        r.column = 1;
    }
    return r;
}

SourceRange JsonLocator::rangeOf(std::size_t begin, std::size_t end) const {
    SourceRange r;
    r.file = m_file;
    r.begin = m_base + begin;
    r.end = m_base + std::max(begin, end);
    // Line starts are found on the first diagnostic only: a clean file never needs them.
    if (!m_binary && m_lineStarts.empty()) {
        m_lineStarts.push_back(0);
        for (const char* q = m_json.data(); (q = static_cast<const char*>(std::memchr(q, '\n', m_json.data() + m_json.size() - q)));)
            m_lineStarts.push_back(static_cast<std::size_t>(++q - m_json.data()));
    }
    if (!m_binary) {
        auto it = std::upper_bound(m_lineStarts.begin(), m_lineStarts.end(), begin);
        std::size_t line = static_cast<std::size_t>(it - m_lineStarts.begin());
        r.line = static_cast<std::uint32_t>(line);
        r.column = static_cast<std::uint32_t>(begin - m_lineStarts[line - 1] + 1);
        // A range within one line reads best in snippets.
        auto nl = m_json.find('\n', begin);
        if (nl != std::string_view::npos && nl < end) r.end = m_base + nl;
    }
    return r;
}

std::size_t JsonLocator::stepFrom(std::size_t p, std::size_t depth, const JsonStep& st) const {
    if (depth != 0 || st.key.empty()) return step(m_json, p, st);
    // Top-level members are looked up often (every diagnostic, the pre-load checks): their
    // offsets are found in one pass, on first use.
    if (!m_topIndexed) {
        m_topIndexed = true;
        std::size_t q = skipWs(m_json, 0);
        if (q < m_json.size() && m_json[q] == '{') {
            ++q;
            while (true) {
                q = skipWs(m_json, q);
                if (q >= m_json.size() || m_json[q] != '"') break;
                std::size_t kEnd = skipString(m_json, q);
                std::string_view key = m_json.substr(q + 1, kEnd - q - 2);
                q = skipWs(m_json, kEnd);
                if (q >= m_json.size() || m_json[q] != ':') break;
                q = skipWs(m_json, q + 1);
                m_top.emplace_back(key, q);
                q = skipWs(m_json, skipValue(m_json, q));
                if (q >= m_json.size() || m_json[q] != ',') break;
                ++q;
            }
        }
    }
    for (const auto& [key, at] : m_top)
        if (key == st.key) return at;   // the first, as step() finds it
    return std::string_view::npos;
}

SourceRange JsonLocator::locate(std::initializer_list<JsonStep> path) const {
    return locate(std::vector<JsonStep>(path));
}

SourceRange JsonLocator::locate(const std::vector<JsonStep>& path) const {
    if (m_file == kNoFile) return SourceRange{};
    if (m_json.empty()) return file();
    std::size_t p = skipWs(m_json, 0);
    for (std::size_t d = 0; d < path.size(); ++d) {
        std::size_t next = stepFrom(p, d, path[d]);
        if (next == std::string_view::npos) break;
        p = next;
    }
    return rangeOf(p, skipValue(m_json, p));
}

std::vector<std::string_view> JsonLocator::stringArray(const std::vector<JsonStep>& path) const {
    std::vector<std::string_view> out;
    if (m_json.empty()) return out;
    std::size_t p = skipWs(m_json, 0);
    for (std::size_t d = 0; d < path.size(); ++d) {
        p = stepFrom(p, d, path[d]);
        if (p == std::string_view::npos) return out;
    }
    for (int i = 0;; ++i) {
        std::size_t e = step(m_json, p, JsonStep(i));
        if (e == std::string_view::npos) break;
        if (m_json[e] == '"') {
            std::size_t end = skipString(m_json, e);
            out.push_back(m_json.substr(e + 1, end - e - 2));
        }
    }
    return out;
}

std::vector<std::optional<std::string_view>> JsonLocator::memberStrings(const std::vector<JsonStep>& path,
                                                                        std::string_view key) const {
    std::vector<std::optional<std::string_view>> out;
    if (m_json.empty()) return out;
    std::size_t p = skipWs(m_json, 0);
    for (std::size_t d = 0; d < path.size(); ++d) {
        p = stepFrom(p, d, path[d]);
        if (p == std::string_view::npos) return out;
    }
    if (p >= m_json.size() || m_json[p] != '[') return out;
    ++p;
    while (true) {
        p = skipWs(m_json, p);
        if (p >= m_json.size() || m_json[p] == ']') break;
        std::optional<std::string_view> value;
        std::size_t v = step(m_json, p, JsonStep(key));
        if (v != std::string_view::npos && v < m_json.size() && m_json[v] == '"') {
            std::size_t end = skipString(m_json, v);
            value = m_json.substr(v + 1, end - v - 2);
        }
        out.push_back(value);
        p = skipWs(m_json, skipValue(m_json, p));
        if (p >= m_json.size() || m_json[p] != ',') break;
        ++p;
    }
    return out;
}

std::optional<std::pair<std::size_t, std::size_t>> JsonLocator::topLevelValue(std::string_view key) const {
    if (m_json.empty()) return std::nullopt;
    std::size_t p = stepFrom(skipWs(m_json, 0), 0, JsonStep(key));
    if (p == std::string_view::npos) return std::nullopt;
    return std::make_pair(p, skipValue(m_json, p));
}

std::optional<std::pair<std::size_t, std::size_t>> JsonLocator::valueAt(const std::vector<JsonStep>& path) const {
    if (m_json.empty()) return std::nullopt;
    std::size_t p = skipWs(m_json, 0);
    for (std::size_t d = 0; d < path.size(); ++d) {
        p = stepFrom(p, d, path[d]);
        if (p == std::string_view::npos) return std::nullopt;
    }
    return std::make_pair(p, skipValue(m_json, p));
}

std::size_t JsonLocator::arraySize(const std::vector<JsonStep>& path) const {
    if (m_json.empty()) return 0;
    std::size_t p = skipWs(m_json, 0);
    for (std::size_t d = 0; d < path.size(); ++d) {
        p = stepFrom(p, d, path[d]);
        if (p == std::string_view::npos) return 0;
    }
    if (p >= m_json.size() || m_json[p] != '[') return 0;
    std::size_t n = 0;
    for (p = skipWs(m_json, p + 1); p < m_json.size() && m_json[p] != ']'; ++n) {
        p = skipWs(m_json, skipValue(m_json, p));
        if (p >= m_json.size() || m_json[p] != ',') {
            ++n;
            break;
        }
        p = skipWs(m_json, p + 1);
    }
    return n;
}

}  // namespace rib::import::detail
