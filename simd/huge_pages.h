// SPDX-License-Identifier: MIT
// Memory for the renderer's large arrays on transparent huge pages.
#pragma once

#include <cstddef>

namespace slr::simd {

// Arrays of a megabyte or more (a frame's set-up records, the shadow maps, the frame's planes)
// on 2 MB pages where the kernel grants them: the tiles read the set-up records in bin order
// and the shadow lookups read the maps at every lane's own texel, both scattered over
// megabytes, and on 4 KB pages most of those reads would first miss the TLB. Where the kernel
// gives no huge pages (transparent_hugepage "never") the memory is the same, on 2 MB
// boundaries. Smaller arrays come from operator new on 64-byte boundaries.
void* AllocateHugePages(std::size_t bytes);
void FreeHugePages(void* p, std::size_t bytes);  // bytes: as allocated

template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(AllocateHugePages(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) { FreeHugePages(p, n * sizeof(T)); }
    friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) { return true; }
    friend bool operator!=(const HugePageAllocator&, const HugePageAllocator&) { return false; }
};

}  // namespace slr::simd
