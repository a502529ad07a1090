// SPDX-License-Identifier: Apache-2.0
// Buffer memory: big blocks as their own huge-page-advised mappings, small ones from new.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "rib/buffer_memory.hpp"

using namespace rib;

TEST_CASE("buffer memory holds what is written, small and big", "[buffer]") {
    for (std::size_t bytes : {std::size_t{1}, std::size_t{4096}, kBufferMemoryThreshold - 1, kBufferMemoryThreshold,
                              (std::size_t{5} << 20) + 123}) {
        auto* p = static_cast<unsigned char*>(allocateBufferMemory(bytes));
        REQUIRE(p != nullptr);
        CHECK(reinterpret_cast<std::uintptr_t>(p) % alignof(std::max_align_t) == 0);
        for (std::size_t k = 0; k < bytes; ++k) p[k] = static_cast<unsigned char>(k * 7);
        std::size_t wrong = 0;
        for (std::size_t k = 0; k < bytes; ++k) wrong += p[k] != static_cast<unsigned char>(k * 7);
        CHECK(wrong == 0);
        releaseBufferMemory(p, bytes);
    }
    releaseBufferMemory(nullptr, 0);
    releaseBufferMemory(nullptr, std::size_t{8} << 20);
}

TEST_CASE("RawBuffer grows keeping its prefix, never shrinks, and moves", "[buffer]") {
    RawBuffer<std::uint32_t> b;
    CHECK(b.capacity() == 0);
    CHECK(b.data() == nullptr);
    b.grow(1000, 0);
    REQUIRE(b.capacity() == 1000);
    std::iota(b.data(), b.data() + 1000, 0u);
    b.grow(3u << 20, 1000);   // past the threshold: a mapping now
    REQUIRE(b.capacity() == (3u << 20));
    std::vector<std::uint32_t> expected(1000);
    std::iota(expected.begin(), expected.end(), 0u);
    CHECK(std::equal(expected.begin(), expected.end(), b.data()));
    b.data()[(3u << 20) - 1] = 42;   // the last element is writable
    const std::uint32_t* before = b.data();
    b.grow(10, 10);
    CHECK(b.data() == before);
    CHECK(b.capacity() == (3u << 20));
    RawBuffer<std::uint32_t> moved(std::move(b));
    CHECK(moved.data() == before);
    CHECK(b.data() == nullptr);
    CHECK(b.capacity() == 0);
    RawBuffer<std::uint32_t> other;
    other.grow(16, 0);
    other = std::move(moved);
    CHECK(other.data() == before);
    CHECK(other.data()[(3u << 20) - 1] == 42);
}

TEST_CASE("adviseHugePages accepts any range and keeps its contents", "[buffer]") {
    // Advice must never discard or move data (MADV_DONTNEED or a remap would zero it).
    const auto pattern = [](std::size_t k) { return static_cast<unsigned char>(k * 131 + 7); };
    const auto intact = [&](const unsigned char* p, std::size_t n) {
        std::size_t wrong = 0;
        for (std::size_t k = 0; k < n; ++k) wrong += p[k] != pattern(k);
        return wrong;
    };
    std::vector<unsigned char> small(100);
    for (std::size_t k = 0; k < small.size(); ++k) small[k] = pattern(k);
    adviseHugePages(small.data(), small.size());   // no whole huge page inside: nothing to do
    CHECK(intact(small.data(), small.size()) == 0);
    adviseHugePages(nullptr, 0);
    const std::size_t bytes = std::size_t{4} << 20;
    auto* big = static_cast<unsigned char*>(allocateBufferMemory(bytes));
    REQUIRE(big != nullptr);
    for (std::size_t k = 0; k < bytes; ++k) big[k] = pattern(k);
    adviseHugePages(big, bytes);
    adviseHugePages(big + 12345, bytes - 12345);   // unaligned start and length
    CHECK(intact(big, bytes) == 0);
    releaseBufferMemory(big, bytes);
}

#if !defined(__SANITIZE_ADDRESS__)
TEST_CASE("a released block is reused by the thread's next allocation of its size", "[buffer]") {
    const std::size_t bytes = std::size_t{4} << 20;
    void* first = allocateBufferMemory(bytes);
    static_cast<char*>(first)[bytes - 1] = 5;
    releaseBufferMemory(first, bytes);
    void* again = allocateBufferMemory(bytes - 1000);   // rounds to the same mapping size
    CHECK(again == first);
    void* other = allocateBufferMemory(bytes);   // the cache held one: a new mapping
    CHECK(other != first);
    releaseBufferMemory(other, bytes);
    releaseBufferMemory(again, bytes - 1000);
    // Too big to keep: mapped afresh each time, and writable.
    const std::size_t huge = std::size_t{40} << 20;
    void* h = allocateBufferMemory(huge);
    static_cast<char*>(h)[huge - 1] = 1;
    releaseBufferMemory(h, huge);
}
#endif
