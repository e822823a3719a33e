# SPDX-License-Identifier: MIT
# Project-wide compile options, carried by the INTERFACE target slr_options.
#
# Global flags stay at the x86-64 baseline (SSE2): ISA flags are set per source file in simd/arch/,
# so that the sse2 objects really are SSE2 code and the binary runs on any x86-64 CPU.
# -ffp-contract=off: no silent a*b+c -> fma fusion, so that scalar code rounds the same in every
# translation unit (docs/design.md section 6, "one target per object"); the SIMD kernels use explicit xsimd::fma where they want it.
add_library(slr_options INTERFACE)
target_compile_options(slr_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off -fno-fast-math)
# include/: the public C header of the span-kernel ABI (slr/kernel_abi.h).
target_include_directories(slr_options INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
if(SLR_WARNINGS_AS_ERRORS)
  target_compile_options(slr_options INTERFACE -Werror)
endif()
if(SLR_SANITIZE)
  target_compile_options(slr_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(slr_options INTERFACE -fsanitize=address,undefined)
endif()
