# SPDX-License-Identifier: MIT
# slr_simd: the float32 renderer around one xsimd span kernel compiled for four x86 targets
# (or, in an AArch64 build, for neon64), and a one-lane scalar build of it.
#
# Global flags stay at the x86-64 baseline; each simd/arch/span_<target>.cpp gets its own ISA
# flags, so the sse2 object is real SSE2 code (checked by the arch_objects test).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  # AArch64: NEON is part of the base ISA, so neon64 needs no flag of its own.
  add_library(slr_simd_arch OBJECT
    arch/span_scalar.cpp
    arch/span_neon64.cpp
  )
  set(SLR_VECTOR_KERNEL_SOURCES arch/span_neon64.cpp)
else()
  add_library(slr_simd_arch OBJECT
    arch/span_scalar.cpp
    arch/span_sse2.cpp
    arch/span_sse4_2.cpp
    arch/span_avx2.cpp
    arch/span_avx512.cpp
  )
  set(SLR_VECTOR_KERNEL_SOURCES arch/span_sse2.cpp arch/span_sse4_2.cpp arch/span_avx2.cpp arch/span_avx512.cpp)
  set_source_files_properties(arch/span_sse4_2.cpp PROPERTIES COMPILE_OPTIONS "-msse4.2")
  set_source_files_properties(arch/span_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set(_avx512_flags -mavx512f -mavx512cd -mavx512dq -mavx512bw -mfma)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # g++ 12: false positives from _mm512_undefined_* in avx512fintrin.h (docs/design.md section 6).
    list(APPEND _avx512_flags -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
  set_source_files_properties(arch/span_avx512.cpp PROPERTIES COMPILE_OPTIONS "${_avx512_flags}")
endif()
target_link_libraries(slr_simd_arch PUBLIC slr_options xsimd)
set_source_files_properties(arch/span_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize")
# Kernel objects with line tables only (-g1): g++'s tracking of variable locations through the
# kernels' large always-inlined bodies was most of their compile time (docs/performance.md,
# "Build time"). Backtraces and profiles keep their lines; the code is the same at any -g level.
set(SLR_KERNEL_DEBUG_OPTIONS -g1 CACHE INTERNAL "")
set_property(SOURCE ${SLR_VECTOR_KERNEL_SOURCES} arch/span_scalar.cpp APPEND PROPERTY COMPILE_OPTIONS
             ${SLR_KERNEL_DEBUG_OPTIONS})

# Sanitizer builds: the vector kernels keep AddressSanitizer's checks of heap loads and stores
# (what could overrun a row) but drop its stack instrumentation, whose redzones around hundreds
# of batch temporaries sent g++ 12's register allocator into minutes per object (AVX-512:
# 272 s, 74% in IRA; 16 s without), and drop UBSan, which has nothing to check in intrinsics
# and doubled their compile time. The scalar build of the same kernel body keeps everything,
# so the body's plain C++ arithmetic and stack use are still checked.
set(SLR_VECTOR_KERNEL_SANITIZE_OPTIONS -fno-sanitize=undefined --param=asan-stack=0
    -fno-sanitize-address-use-after-scope CACHE INTERNAL "")
if(SLR_SANITIZE)
  foreach(_vector_kernel ${SLR_VECTOR_KERNEL_SOURCES})
    set_property(SOURCE ${_vector_kernel} APPEND PROPERTY COMPILE_OPTIONS ${SLR_VECTOR_KERNEL_SANITIZE_OPTIONS})
  endforeach()
endif()

add_library(slr_simd STATIC
  binning.cpp
  dispatch.cpp
  front_end.cpp
  huge_pages.cpp
  kernel_library.cpp
  renderer.cpp
  shadow_passes.cpp
  shadows.cpp
  span_walker.cpp
  thread_policy.cpp
  tiles.cpp
  triangle_setup.cpp
  vertex_lighting.cpp
  worker_pool.cpp
  $<TARGET_OBJECTS:slr_simd_arch>
)
add_library(slr::simd ALIAS slr_simd)
# slr_reference for the shadow maps only: both renderers look up the reference's maps.
target_link_libraries(slr_simd PUBLIC slr_core slr_reference xsimd Threads::Threads ${CMAKE_DL_LIBS})

# The arch objects, for the build check in tests/.
set(SLR_SIMD_ARCH_OBJECTS "$<TARGET_OBJECTS:slr_simd_arch>" PARENT_SCOPE)

# The renderer's stages at -O3 (with the baseline SSE2, so they stay safe on any x86-64 CPU):
# g++ 12's -O2 leaves the tile clears and stencil loops scalar, and frames of few, large
# triangles are then measurably slower (docs/performance-log.md, "-O3 for the stages").
set_source_files_properties(binning.cpp front_end.cpp renderer.cpp shadow_passes.cpp span_walker.cpp thread_policy.cpp tiles.cpp
                            triangle_setup.cpp vertex_lighting.cpp PROPERTIES COMPILE_OPTIONS "-O3")

# libslr_kernel.so: slr's own kernel as a kernel library of the C ABI (include/slr/kernel_abi.h),
# the same objects as slr_simd's; `--kernel` loads it like a user's. The arch objects are
# position-independent for it (on x86-64 the kernels' code is the same: RIP-relative already).
set_target_properties(slr_simd_arch PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(slr_kernel SHARED kernel_export.cpp dispatch.cpp $<TARGET_OBJECTS:slr_simd_arch>)
target_link_libraries(slr_kernel PRIVATE slr_options xsimd)
target_link_options(slr_kernel PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/kernel_export.map
                    -Wl,--no-undefined)
set_target_properties(slr_kernel PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernel_export.map)
