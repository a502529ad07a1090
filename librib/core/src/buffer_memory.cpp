// SPDX-License-Identifier: Apache-2.0
#include "rib/buffer_memory.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <new>
#include <utility>

namespace rib {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Sanitizers check heap memory, not private mappings: they keep operator new.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kMapped = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kMapped = false;
#else
constexpr bool kMapped = true;
#endif
#else
constexpr bool kMapped = true;
#endif

bool mapped(std::size_t bytes) { return kMapped && bytes >= kBufferMemoryThreshold; }

std::size_t mappedSize(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

/// Mappings released by this thread, kept for its next allocations of the same size. A tool
/// that parses many files (ribcheck) makes the same buffers for each, and mapping and
/// faulting them in again each time cost it more than the parses of small files (as
/// glibc's heap keeps freed blocks for its own reuse). Bounded, and only blocks of up to
/// kMaxCachedBlock, so a huge request's window does not stay resident. A block released
/// right after a larger one was allocated is a buffer growing into the larger one: nothing
/// will ask for its size again soon, so it is unmapped, not kept.
class MappingCache {
public:
    // At thread exit. A buffer released later (by a static object) is unmapped directly.
    ~MappingCache() {
        for (std::size_t k = 0; k < m_count; ++k) ::munmap(m_blocks[k].first, m_blocks[k].second);
        m_count = 0;
        m_closed = true;
    }
    void* take(std::size_t size) {
        m_lastAllocated = size;
        for (std::size_t k = 0; k < m_count; ++k) {
            if (m_blocks[k].second == size) {
                void* p = m_blocks[k].first;
                m_blocks[k] = m_blocks[--m_count];
                m_bytes -= size;
                return p;
            }
        }
        return nullptr;
    }
    bool keep(void* p, std::size_t size) {
        const bool growing = m_lastAllocated > size;
        m_lastAllocated = 0;
        if (m_closed || growing || size > kMaxCachedBlock || m_count == kSlots || m_bytes + size > kMaxCachedBytes)
            return false;
        m_blocks[m_count++] = {p, size};
        m_bytes += size;
        return true;
    }

private:
    static constexpr std::size_t kSlots = 8;
    static constexpr std::size_t kMaxCachedBlock = std::size_t{8} << 20;
    static constexpr std::size_t kMaxCachedBytes = std::size_t{16} << 20;
    std::pair<void*, std::size_t> m_blocks[kSlots] = {};
    std::size_t m_count = 0;
    std::size_t m_bytes = 0;
    std::size_t m_lastAllocated = 0;   // since the last release
    bool m_closed = false;
};

thread_local MappingCache t_cache;

}  // namespace

void* allocateBufferMemory(std::size_t bytes) {
    if (!mapped(bytes)) return ::operator new(bytes);
    const std::size_t size = mappedSize(bytes);
    if (void* reused = t_cache.take(size)) return reused;
    // Over-map by a huge page so the buffer can start on a huge-page boundary, then give
    // the slack on either side back.
    void* raw = ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
    if (aligned > start) ::munmap(raw, aligned - start);
    const std::uintptr_t tail = start + size + kHugePage - (aligned + size);
    if (tail > 0) ::munmap(reinterpret_cast<void*>(aligned + size), tail);
    void* p = reinterpret_cast<void*>(aligned);
    adviseHugePages(p, size);
    return p;
}

void adviseHugePages(void* p, std::size_t bytes) noexcept {
#if defined(MADV_HUGEPAGE)
    const auto b = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t hb = (b + kHugePage - 1) & ~(kHugePage - 1), he = (b + bytes) & ~(kHugePage - 1);
    if (he > hb) ::madvise(reinterpret_cast<void*>(hb), he - hb, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

void releaseBufferMemory(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (!mapped(bytes)) {
        ::operator delete(p);
        return;
    }
    const std::size_t size = mappedSize(bytes);
    if (!t_cache.keep(p, size)) ::munmap(p, size);
}

}  // namespace rib
