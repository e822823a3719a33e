# SPDX-License-Identifier: MIT
# slr_simd: placeholder until the SIMD renderer lands.
add_library(slr_simd INTERFACE)
