// SPDX-License-Identifier: MIT
#include "simd/huge_pages.h"

#include <cstdint>
#include <limits>
#include <new>

#include <sys/mman.h>

namespace slr::simd {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20, kHugePageMinimum = std::size_t(1) << 20;
std::size_t HugePageRounded(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
}  // namespace

// Whole 2 MB pages from mmap (the part of the mapping before the first boundary and after the
// last page returned at once), so that the kernel can back each with one huge page. (Kernels
// from 6.7 on place large anonymous mappings on such boundaries themselves; older ones do not.)
void* AllocateHugePages(std::size_t bytes) {
    if (bytes < kHugePageMinimum) return ::operator new(bytes, std::align_val_t(64));
    if (bytes > std::numeric_limits<std::size_t>::max() / 2) throw std::bad_alloc();  // (rounding would wrap)
    const std::size_t size = HugePageRounded(bytes);
    void* mapped = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(mapped);
    const std::uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > start) munmap(mapped, aligned - start);
    munmap(reinterpret_cast<void*>(aligned + size), start + kHugePage - aligned);  // (never empty)
    void* p = reinterpret_cast<void*>(aligned);
    madvise(p, size, MADV_HUGEPAGE);  // (advice: where it is refused the pages stay small)
    return p;
}

void FreeHugePages(void* p, std::size_t bytes) {
    if (bytes < kHugePageMinimum)
        ::operator delete(p, std::align_val_t(64));
    else
        munmap(p, HugePageRounded(bytes));
}

}  // namespace slr::simd
