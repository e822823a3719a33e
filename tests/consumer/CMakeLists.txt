# SPDX-License-Identifier: MIT
# A kernel author's project, out of slr's tree: it builds the Highway example kernel against an
# installed slr (find_package only; no path into slr's sources) and registers its checks as
# CTest tests. scripts/test-install.sh builds it against a prefix install and the .deb.
cmake_minimum_required(VERSION 3.20)
project(slr_consumer LANGUAGES CXX)
enable_testing()

find_package(slr 0.2 REQUIRED)
find_package(hwy CONFIG REQUIRED)

# CONSUMER_CASES: the fuzz campaign per kernel (slr_add_kernel_test's default is 20000).
set(CONSUMER_CASES 1000 CACHE STRING "cases of each kernel's fuzz test")

function(add_hwy_kernel name planted_fault)
  add_library(${name} SHARED ${SLR_EXAMPLES_DIR}/hwy_kernel/hwy_span_kernel.cpp)
  # The example re-includes itself once per Highway target (foreach_target.h).
  target_include_directories(${name} PRIVATE ${SLR_EXAMPLES_DIR}/hwy_kernel)
  target_link_libraries(${name} PRIVATE slr::kernel_abi hwy::hwy)
  target_compile_definitions(${name} PRIVATE SLR_HWY_PLANTED_FAULT=${planted_fault})
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

add_hwy_kernel(my_kernel 0)
slr_add_kernel_test(NAME my_kernel LIBRARY my_kernel CASES ${CONSUMER_CASES}
                    JUNIT ${CMAKE_BINARY_DIR}/junit/my_kernel.xml
                    CROSSCHECK ${SLR_SCENES_DIR}/lowpoly_phong.json ${SLR_SCENES_DIR}/shadows_map.json)

# The same kernel with its planted fault (point lights attenuated by 1/(r^2 + l)): its test must
# fail, and its JUnit file name the failing case (checked by scripts/test-install.sh).
add_hwy_kernel(my_kernel_faulty 1)
slr_add_kernel_test(NAME my_kernel_faulty LIBRARY my_kernel_faulty CASES ${CONSUMER_CASES}
                    JUNIT ${CMAKE_BINARY_DIR}/junit/my_kernel_faulty.xml LABELS planted-fault)
