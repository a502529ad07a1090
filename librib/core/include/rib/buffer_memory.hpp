// SPDX-License-Identifier: Apache-2.0
// Memory for the large buffers that parsing and writing fill front to back: stream windows,
// the number arrays of big requests, the document's tokens, the writers' output.
#pragma once

#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

namespace rib {

/// Allocates `bytes` (uninitialised). From `kBufferMemoryThreshold` up, the memory is its
/// own anonymous mapping, advised to use transparent huge pages where the kernel offers
/// them: first touches then cost a page fault per 2 MiB instead of one per 4 KiB, and
/// faults were the largest fixed cost of parsing a file with multi-megabyte requests
/// (docs/reader.md, "Fifth pass"). A thread keeps a few released blocks (up to 16 MiB) for
/// its next allocations of the same size, so parsing file after file does not fault the
/// same buffers in each time. Smaller sizes come from operator new. Throws std::bad_alloc
/// like operator new.
void* allocateBufferMemory(std::size_t bytes);
/// Frees what allocateBufferMemory(bytes) returned; `bytes` must be the same.
void releaseBufferMemory(void* p, std::size_t bytes) noexcept;
/// Asks for transparent huge pages on the whole 2 MiB pages inside [p, p + bytes), for a
/// big buffer allocated elsewhere (advice only; nothing happens where THP is off).
void adviseHugePages(void* p, std::size_t bytes) noexcept;

inline constexpr std::size_t kBufferMemoryThreshold = std::size_t{1} << 20;

/// Owned, uninitialised storage for `capacity()` elements of a trivially copyable T, in
/// buffer memory: the one growable block behind the stream windows, the writers' byte
/// buffers and the document's token buffer. Movable, not copyable.
template <class T>
class RawBuffer {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    RawBuffer() = default;
    RawBuffer(RawBuffer&& o) noexcept : m_data(std::exchange(o.m_data, nullptr)), m_capacity(std::exchange(o.m_capacity, 0)) {}
    RawBuffer& operator=(RawBuffer&& o) noexcept {
        std::swap(m_data, o.m_data);
        std::swap(m_capacity, o.m_capacity);
        return *this;
    }
    ~RawBuffer() { releaseBufferMemory(m_data, m_capacity * sizeof(T)); }

    T* data() const { return m_data; }
    std::size_t capacity() const { return m_capacity; }
    /// Grows to at least `capacity` elements, keeping the first `keep`; never shrinks.
    void grow(std::size_t capacity, std::size_t keep) {
        if (capacity <= m_capacity) return;
        T* fresh = static_cast<T*>(allocateBufferMemory(capacity * sizeof(T)));   // implicit-lifetime T
        if (keep > 0) std::memcpy(fresh, m_data, keep * sizeof(T));
        releaseBufferMemory(m_data, m_capacity * sizeof(T));
        m_data = fresh;
        m_capacity = capacity;
    }

private:
    T* m_data = nullptr;
    std::size_t m_capacity = 0;
};

}  // namespace rib
