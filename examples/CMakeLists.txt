# SPDX-License-Identifier: MIT
# Kernels that slr did not write, built as kernel libraries of its C ABI (include/slr/kernel_abi.h)
# and loaded with --kernel: the Google Highway example (Debian's libhwy-dev), and a copy of it
# with a planted fault that the fuzzer must find (tests/CMakeLists.txt, KernelCli).
find_package(hwy CONFIG REQUIRED)

function(slr_add_hwy_kernel name planted_fault)
  add_library(${name} SHARED hwy_kernel/hwy_span_kernel.cpp)
  # What a kernel author builds with: the ABI header and Highway, nothing else of slr's.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/hwy_kernel)
  target_link_libraries(${name} PRIVATE hwy::hwy)
  target_compile_definitions(${name} PRIVATE SLR_HWY_PLANTED_FAULT=${planted_fault})
  target_compile_options(${name} PRIVATE -Wall -Wextra -ffp-contract=off ${SLR_KERNEL_DEBUG_OPTIONS})
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
endfunction()
slr_add_hwy_kernel(slr_hwy_kernel 0)
slr_add_hwy_kernel(slr_hwy_kernel_faulty 1)
