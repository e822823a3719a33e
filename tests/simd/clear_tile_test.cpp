// SPDX-License-Identifier: MIT
// ClearTileKernel on every target: a tile's depth and id planes cleared over every pixel of its
// rows, and nothing written past the row padding's end or beyond the last row.
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "simd/dispatch.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

class ClearTile : public TargetTest {};

// Tiles of every width from 1 to two batches past a tile, in planes filled with a pattern
// (the previous tile's depths and ids): each pixel [0, cols) of rows [0, rows) must read depth 1
// and no triangle; a padding column may be written (the kernel's whole batches); the next row
// after the last, past the padding, must not.
TEST_P(ClearTile, ClearsEveryPixelOfTheTileAndNothingBeyondItsRows) {
    const simd::ClearTileFunction clear = simd::GetClearTileFunction(GetParam());
    constexpr int kMaxCols = 80, kRows = 5;
    constexpr std::ptrdiff_t kStride = kMaxCols + simd::kRowPadding;
    constexpr float kStale = 0.25f;
    constexpr std::uint32_t kStaleId = 7;
    for (int cols = 1; cols <= kMaxCols; ++cols) {
        for (int rows : {1, kRows}) {
            std::vector<float> z(std::size_t(kStride) * (kRows + 1), kStale);
            std::vector<std::uint32_t> id(z.size(), kStaleId);
            clear({z.data(), id.data(), cols, rows, kStride});
            for (int j = 0; j < rows; ++j) {
                for (int i = 0; i < cols; ++i) {
                    const std::size_t at = std::size_t(j * kStride + i);
                    ASSERT_EQ(z[at], 1.0f) << cols << " columns: depth at (" << i << ", " << j << ")";
                    ASSERT_EQ(id[at], simd::kResolveNoTriangle) << cols << " columns: id at (" << i << ", " << j << ")";
                }
            }
            for (std::size_t at = std::size_t(rows * kStride); at < z.size(); ++at) {
                ASSERT_EQ(z[at], kStale) << cols << " columns, " << rows << " rows: depth written past the rows";
                ASSERT_EQ(id[at], kStaleId) << cols << " columns, " << rows << " rows: id written past the rows";
            }
        }
    }
}

SLR_INSTANTIATE_FOR_ALL_TARGETS(ClearTile);

}  // namespace
}  // namespace slr::test
