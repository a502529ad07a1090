// SPDX-License-Identifier: Apache-2.0
// Overflow-checked integer arithmetic for counts and sizes computed from input.
//
// Every element count, component count and byte size that comes from a file is computed
// with these before anything is sized or indexed from it (issue 12): a file may claim
// `matrix[268435456]` or 2^62 accessor elements, and a product that wraps is a wrong
// size, a zero divisor or an out-of-bounds write. Each function computes the exact
// mathematical result and returns it only if it fits the result type T (std::uint64_t
// unless asked otherwise); a negative operand or result therefore does not fit an unsigned
// T. The result is an optional the caller must look at ([[nodiscard]]); an overflow is
// the caller's diagnostic, never a silent clamp.
//
//   auto per = checkedMul(spec.componentsPerElement(samples), elements);   // optional<u64>
//   if (!per) return report("value count overflows");
//   auto bytes = checkedMul<std::size_t>(*per, sizeof(float));
//   auto sum = checkedSum(nverts);         // nullopt for a negative entry or an overflow
//   auto fit = checkedCast<std::int32_t>(n);   // nullopt if n does not fit int32
//
// Header-only, no dependencies beyond the standard library (g++ and clang builtins).
#pragma once

#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>

namespace rib {

/// a * b, if the exact product fits T.
template <std::integral T = std::uint64_t, std::integral A, std::integral B>
[[nodiscard]] constexpr std::optional<T> checkedMul(A a, B b) noexcept {
    T r{};
    if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
    return r;
}

/// a * b * c * ..., if every partial product fits T.
template <std::integral T = std::uint64_t, std::integral A, std::integral B, std::integral... More>
    requires(sizeof...(More) > 0)
[[nodiscard]] constexpr std::optional<T> checkedMul(A a, B b, More... more) noexcept {
    const std::optional<T> ab = checkedMul<T>(a, b);
    if (!ab) return std::nullopt;
    return checkedMul<T>(*ab, more...);
}

/// a + b, if the exact sum fits T.
template <std::integral T = std::uint64_t, std::integral A, std::integral B>
[[nodiscard]] constexpr std::optional<T> checkedAdd(A a, B b) noexcept {
    T r{};
    if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
    return r;
}

/// a + b + c + ..., if every partial sum fits T.
template <std::integral T = std::uint64_t, std::integral A, std::integral B, std::integral... More>
    requires(sizeof...(More) > 0)
[[nodiscard]] constexpr std::optional<T> checkedAdd(A a, B b, More... more) noexcept {
    const std::optional<T> ab = checkedAdd<T>(a, b);
    if (!ab) return std::nullopt;
    return checkedAdd<T>(*ab, more...);
}

/// a - b, if the exact difference fits T (for an unsigned T: only when a >= b).
template <std::integral T = std::uint64_t, std::integral A, std::integral B>
[[nodiscard]] constexpr std::optional<T> checkedSub(A a, B b) noexcept {
    T r{};
    if (__builtin_sub_overflow(a, b, &r)) return std::nullopt;
    return r;
}

/// Chaining: an operation on an optional operand is nullopt when the operand is.
template <std::integral T = std::uint64_t, std::integral A, std::integral B>
[[nodiscard]] constexpr std::optional<T> checkedMul(std::optional<A> a, B b) noexcept {
    return a ? checkedMul<T>(*a, b) : std::nullopt;
}
template <std::integral T = std::uint64_t, std::integral A, std::integral B>
[[nodiscard]] constexpr std::optional<T> checkedAdd(std::optional<A> a, B b) noexcept {
    return a ? checkedAdd<T>(*a, b) : std::nullopt;
}

/// v converted to T, if it fits (a negative v never fits an unsigned T).
template <std::integral T, std::integral V>
[[nodiscard]] constexpr std::optional<T> checkedCast(V v) noexcept {
    return checkedAdd<T>(v, 0);
}

/// The sum of counts read from input (nverts, nloops, nargs ...): nullopt if an entry is
/// negative or the sum does not fit T.
template <std::integral T = std::uint64_t, std::integral E>
[[nodiscard]] constexpr std::optional<T> checkedSum(std::span<const E> counts) noexcept {
    T total{};
    for (const E e : counts) {
        if constexpr (std::is_signed_v<E>) {
            if (e < 0) return std::nullopt;
        }
        if (__builtin_add_overflow(total, e, &total)) return std::nullopt;
    }
    return total;
}

}  // namespace rib
