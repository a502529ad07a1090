// SPDX-License-Identifier: Apache-2.0
// Finds the source position of a JSON value by path ("meshes", 0, "primitives", 1), so glTF
// diagnostics point at the offending text although tinygltf keeps no positions.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <utility>
#include <string_view>
#include <vector>

#include "rib/source.hpp"

namespace rib::import::detail {

struct JsonStep {
    JsonStep(const char* k) : key(k) {}          // NOLINT: implicit by design
    JsonStep(std::string_view k) : key(k) {}     // NOLINT
    JsonStep(int i) : index(i) {}                // NOLINT
    JsonStep(std::size_t i) : index(static_cast<int>(i)) {}   // NOLINT
    std::string_view key;
    int index = -1;
};

class JsonLocator {
public:
    JsonLocator() = default;
    /// `json` is the JSON text; `base` its byte offset inside the file; `binary` says the
    /// file is a .glb (positions are then printed as byte offsets).
    JsonLocator(FileId file, std::string_view json, std::uint64_t base, bool binary);

    /// The range of the value at `path`, or of the deepest enclosing value that exists; the
    /// whole file when there is no JSON text.
    SourceRange locate(std::initializer_list<JsonStep> path) const;
    SourceRange locate(const std::vector<JsonStep>& path) const;
    SourceRange file() const;
    /// The string elements of the array at `path` (raw, escapes not decoded), e.g. to read
    /// "extensionsRequired" before a loader that might fail on what those extensions change.
    std::vector<std::string_view> stringArray(const std::vector<JsonStep>& path) const;
    /// For each element of the array at `path`, its member `key` when that is a string
    /// (raw, escapes not decoded), else nullopt; e.g. every images[i].uri in one pass.
    std::vector<std::optional<std::string_view>> memberStrings(const std::vector<JsonStep>& path,
                                                               std::string_view key) const;

    /// The number of elements of the array at `path` (0 if there is none).
    std::size_t arraySize(const std::vector<JsonStep>& path) const;
    /// The top-level member `key`'s value as [begin, end) offsets in the JSON text, or
    /// nullopt.
    std::optional<std::pair<std::size_t, std::size_t>> topLevelValue(std::string_view key) const;
    /// The value at `path` as [begin, end) offsets in the JSON text, or nullopt when a step
    /// of the path does not exist (unlike locate, which falls back to the enclosing value).
    std::optional<std::pair<std::size_t, std::size_t>> valueAt(const std::vector<JsonStep>& path) const;

private:
    SourceRange rangeOf(std::size_t begin, std::size_t end) const;
    /// step() for path element `depth`, through the top-level index for depth 0.
    std::size_t stepFrom(std::size_t p, std::size_t depth, const JsonStep& st) const;
    FileId m_file = kNoFile;
    std::string_view m_json;
    std::uint64_t m_base = 0;
    bool m_binary = false;
    mutable std::vector<std::size_t> m_lineStarts;   ///< filled on first use
    mutable std::vector<std::pair<std::string_view, std::size_t>> m_top;   ///< top-level members
    mutable bool m_topIndexed = false;
};

}  // namespace rib::import::detail
