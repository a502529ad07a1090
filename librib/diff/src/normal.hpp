// SPDX-License-Identifier: Apache-2.0
// Normalised requests: each Call turned into one owned byte string (its key) that two
// requests share exactly when a renderer sees the same values, and a decoder for it.
//
// Key layout (native byte order; keys never leave the process):
//   u16 request id, u32 argument count, arguments, u32 parameter count, parameters sorted
//   by (name, type);
//   value     = u8 kind ('i' ints, 'f' float bit patterns, 's' strings), u32 count, payload
//               (4 bytes per number; a string is u32 length then its bytes);
//   parameter = u32 name length, name, u32 type length, type text, value.
// A `##` comment's key is its text after a 0xFFFF id.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rib/diff/diff.hpp"
#include "rib/handler.hpp"

namespace rib::diff::detail {

inline constexpr std::uint16_t kCommentId = 0xFFFF;

/// One block of the enclosing-block path; labels are set by the comparing thread only.
struct PathNode {
    std::shared_ptr<PathNode> parent;
    std::string label;   ///< `Frame 3`, `World`, `Attribute "chair"`
};
std::string pathText(const PathNode* node);
/// `s` as a quoted RIB string for display, at most about 200 bytes of it (then its size).
std::string shortText(std::string_view s);

/// One normalised request or structure comment.
struct Event {
    RequestId id{};
    bool comment = false;
    BlockRole role = BlockRole::None;
    SourceRange range;
    std::string key;
    std::uint64_t hash = 0;   ///< of key (floats left out under a tolerance); set when buffered
    bool hashed = false;
    std::shared_ptr<PathNode> node;   ///< the block itself (Begin/End) or the enclosing one
    /// A Begin request's block label; an `Attribute "identifier"` request's name.
    std::string label;
    bool identifier = false;
};

/// Appends the key of `call`, or returns false for a request left out of the comparison
/// (Declare, version, ignored requests).
bool encodeCall(const Call& call, const Options& options, std::string& key);

struct ValueView {
    char kind = 'i';
    std::uint32_t count = 0;
    const char* data = nullptr;   ///< count numbers (4 bytes each) or count strings
    std::size_t bytes = 0;        ///< of the payload
    std::int32_t intAt(std::size_t i) const;
    float floatAt(std::size_t i) const;
    std::uint32_t bitsAt(std::size_t i) const;
    std::vector<std::string_view> strings() const;
};
struct ParamView {
    std::string_view name, type;
    ValueView value;
};
struct CallView {
    RequestId id{};
    std::vector<ValueView> args;
    std::vector<ParamView> params;
};
/// Decodes a request key (not a comment's).
CallView decodeKey(std::string_view key);

/// Hash of a key; under a tolerance the float payloads are left out, so that floats within
/// it hash alike.
std::uint64_t hashKey(std::string_view key, bool comment, bool exactFloats);
/// Equality of two values under `tol` (bitwise when exact).
bool valuesEqual(const ValueView& a, const ValueView& b, const Tolerance& tol);
/// Equality of two events' keys under `tol`.
bool keysEqual(const Event& a, const Event& b, const Tolerance& tol);

/// The label of the block a Begin request opens (`Frame 3`, `Object "chair"`).
std::string blockLabel(const Call& call);
/// The name an `Attribute "identifier" "name"` request gives its block, if it is one.
std::optional<std::string> identifierName(const Call& call);
/// Value spelling for reports: all of a short value, or the element at `index`.
std::string spellValue(const ValueView& v);
std::string spellElement(const ValueView& v, std::size_t index);

}  // namespace rib::diff::detail
