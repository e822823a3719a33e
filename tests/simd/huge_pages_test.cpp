// SPDX-License-Identifier: MIT
#include "simd/huge_pages.h"

#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

#include <gtest/gtest.h>

namespace slr::simd {
namespace {

std::uintptr_t Address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// From a megabyte on, whole 2 MB pages (what transparent huge pages need), every byte
// writable and the mapping zero-filled; below it, 64-byte lines; both freed without error
// (a wrong size given to munmap would leave pages behind or unmap a neighbour's).
TEST(HugePages, LargeArraysStartOnTwoMegabyteBoundariesAndAreWritable) {
    for (std::size_t bytes :
         {std::size_t(1) << 20, (std::size_t(2) << 20) - 8, (std::size_t(2) << 20) + 8, std::size_t(17) << 20}) {
        void* p = AllocateHugePages(bytes);
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(Address(p) % (std::size_t(2) << 20), 0u) << bytes << " bytes";
        const auto* bytesIn = static_cast<const unsigned char*>(p);
        EXPECT_EQ(bytesIn[0], 0);
        EXPECT_EQ(bytesIn[bytes - 1], 0);
        std::memset(p, 0xAB, bytes);
        EXPECT_EQ(bytesIn[bytes - 1], 0xAB);
        FreeHugePages(p, bytes);
    }
}

TEST(HugePages, SmallArraysStartOnCacheLines) {
    for (std::size_t bytes : {std::size_t(1), std::size_t(100), (std::size_t(1) << 20) - 1}) {
        void* p = AllocateHugePages(bytes);
        EXPECT_EQ(Address(p) % 64, 0u) << bytes << " bytes";
        std::memset(p, 1, bytes);
        FreeHugePages(p, bytes);
    }
}

// A size whose rounding up to whole pages would wrap past zero is refused, not mapped small.
TEST(HugePages, ASizeBeyondTheAddressSpaceIsRefused) {
    EXPECT_THROW(AllocateHugePages(~std::size_t(0)), std::bad_alloc);
    EXPECT_THROW(AllocateHugePages(~std::size_t(0) - (std::size_t(1) << 20)), std::bad_alloc);
}

TEST(HugePages, VectorsGrowAndKeepTheirElements) {
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> v;
    for (std::uint32_t k = 0; k < (1u << 20); ++k) v.push_back(k * 7u);  // through both kinds of memory
    EXPECT_EQ(Address(v.data()) % (std::size_t(2) << 20), 0u);
    for (std::uint32_t k = 0; k < (1u << 20); k += 4099) ASSERT_EQ(v[k], k * 7u);
}

}  // namespace
}  // namespace slr::simd
