// SPDX-License-Identifier: Apache-2.0
// Overflow-checked count arithmetic (rib/checked.hpp): exact results or nullopt.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <limits>

#include "rib/checked.hpp"

using namespace rib;

TEST_CASE("checkedMul gives the exact product or nullopt", "[checked]") {
    CHECK(checkedMul(std::uint32_t{16}, std::uint32_t{268435456}) == std::uint64_t{4294967296});
    CHECK(checkedMul<std::uint32_t>(std::uint32_t{16}, std::uint32_t{268435456}) == std::nullopt);
    CHECK(checkedMul(std::uint64_t{1} << 32, std::uint64_t{1} << 31) == std::uint64_t{1} << 63);
    CHECK(checkedMul(std::uint64_t{1} << 32, std::uint64_t{1} << 32) == std::nullopt);
    CHECK(checkedMul(3, 0) == std::uint64_t{0});
    CHECK(checkedMul(-1, 3) == std::nullopt);   // negative does not fit an unsigned result
    CHECK(checkedMul<std::int64_t>(-1, 3) == std::int64_t{-3});
    CHECK(checkedMul(2, 3, 4, 5) == std::uint64_t{120});
    CHECK(checkedMul(std::uint64_t{1} << 40, 1 << 20, 1 << 4) == std::nullopt);
    CHECK(checkedMul(std::optional<std::uint64_t>{}, 2) == std::nullopt);
    CHECK(checkedMul(std::optional<std::uint64_t>{7}, 2) == std::uint64_t{14});
}

TEST_CASE("checkedAdd and checkedSub give the exact result or nullopt", "[checked]") {
    constexpr auto max64 = std::numeric_limits<std::uint64_t>::max();
    CHECK(checkedAdd(max64 - 1, 1) == max64);
    CHECK(checkedAdd(max64, 1) == std::nullopt);
    CHECK(checkedAdd<std::int32_t>(std::numeric_limits<std::int32_t>::max(), 1) == std::nullopt);
    CHECK(checkedAdd<std::int64_t>(std::numeric_limits<std::int32_t>::max(), 1) == std::int64_t{2147483648});
    CHECK(checkedAdd(1, 2, 3) == std::uint64_t{6});
    CHECK(checkedAdd(std::optional<std::uint64_t>{}, 1) == std::nullopt);
    CHECK(checkedSub(5u, 7u) == std::nullopt);
    CHECK(checkedSub<std::int64_t>(5, 7) == std::int64_t{-2});
    CHECK(checkedSub(7, 5) == std::uint64_t{2});
}

TEST_CASE("checkedCast and checkedSum refuse what does not fit", "[checked]") {
    CHECK(checkedCast<std::int32_t>(std::int64_t{1} << 31) == std::nullopt);
    CHECK(checkedCast<std::int32_t>(std::int64_t{-5}) == std::int32_t{-5});
    CHECK(checkedCast<std::size_t>(-1) == std::nullopt);
    const std::array<std::int32_t, 3> ok{3, 4, 5}, negative{3, -1, 5};
    CHECK(checkedSum(std::span<const std::int32_t>(ok)) == std::uint64_t{12});
    CHECK(checkedSum(std::span<const std::int32_t>(negative)) == std::nullopt);
    const std::array<std::int32_t, 3> big{std::numeric_limits<std::int32_t>::max(), 1, 0};
    CHECK(checkedSum<std::int32_t>(std::span<const std::int32_t>(big)) == std::nullopt);
    CHECK(checkedSum(std::span<const std::int32_t>(big)) == std::uint64_t{2147483648});
    const std::array<std::uint64_t, 2> wraps{std::numeric_limits<std::uint64_t>::max(), 1};
    CHECK(checkedSum(std::span<const std::uint64_t>(wraps)) == std::nullopt);
    static_assert(checkedMul(6, 7) == std::uint64_t{42});   // usable in constant expressions
}
