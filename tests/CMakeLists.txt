# SPDX-License-Identifier: MIT
# One GoogleTest binary per folder under test, registered with CTest.
include(GoogleTest)

function(slr_add_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE slr_harness GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE SLR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

slr_add_test_binary(slr_tests_reference
  reference/analytic_test.cpp
  reference/geometry_test.cpp
  reference/raster_test.cpp
  reference/scanline_test.cpp
)
slr_add_test_binary(slr_tests_harness
  harness/scene_io_test.cpp
  harness/mesh_io_test.cpp
)
