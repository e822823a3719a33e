# SPDX-License-Identifier: MIT
# slr_harness: scene I/O, image I/O and comparison, POV-Ray, fuzzer, report; and the `slr` CLI.
add_library(slr_harness STATIC
  # io/: scene files, meshes, images and their comparison.
  io/scene_io.cpp
  io/scene_fields.cpp
  io/scene_write.cpp
  io/mesh_io.cpp
  io/image_io.cpp
  io/image_compare.cpp
  # povray/: the scene as POV-Ray renders it, the runs, the shadow masks.
  povray/povray.cpp
  povray/pov_shadows.cpp
  # gl/: Mesa's llvmpipe as the coverage oracle.
  gl/gl_raster.cpp
  gl/egl_llvmpipe.cpp
  # crosscheck/: the main job, every bundled scene through every renderer.
  crosscheck/crosscheck.cpp
  crosscheck/scene_check.cpp
  crosscheck/pov_compare.cpp
  # fuzz/: generate -> check -> reduce -> record; isolated children for foreign kernels.
  fuzz/random_shapes.cpp
  fuzz/generate.cpp
  fuzz/check_case.cpp
  fuzz/planted_faults.cpp
  fuzz/reduce.cpp
  fuzz/summary.cpp
  fuzz/crash_recorder.cpp
  fuzz/run.cpp
  fuzz/isolated.cpp
  # campaign/: shards of one campaign and their merge.
  campaign/shards.cpp
  campaign/merge.cpp
  # report/: the HTML report, its data, JUnit, summary files.
  report/report.cpp
  report/report_json.cpp
  report/report_data.cpp
  report/report_files.cpp
  report/junit.cpp
  report/summary_file.cpp
  # cli/: the `slr` command line and its man page.
  cli/cli.cpp
  cli/commands.cpp
  cli/man_page.cpp
)
add_library(slr::harness ALIAS slr_harness)
# The report page's style and script, written as files, embedded as strings.
set(_assets ${CMAKE_CURRENT_SOURCE_DIR}/report/assets)
file(READ ${_assets}/page.css SLR_REPORT_PAGE_CSS)
file(READ ${_assets}/report.js SLR_REPORT_SCRIPT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_assets}/page.css ${_assets}/report.js)
configure_file(${_assets}/report_assets.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/harness/report/report_assets.h @ONLY)
target_include_directories(slr_harness PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(slr_harness PRIVATE SLR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLR_VERSION="${PROJECT_VERSION}")
target_link_libraries(slr_harness
  PUBLIC slr_oracle
  PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11 tinyobjloader::tinyobjloader_double)
if(SLR_WITH_OPENIMAGEIO)
  target_link_libraries(slr_harness PRIVATE OpenImageIO::OpenImageIO)
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_OPENIMAGEIO=1)
else()
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_OPENIMAGEIO=0)
endif()
if(SLR_WITH_GL)
  target_link_libraries(slr_harness PRIVATE OpenGL::OpenGL OpenGL::EGL)
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_GL=1)
else()
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_GL=0)
endif()
if(SLR_WITH_ZLIB)
  target_link_libraries(slr_harness PRIVATE ZLIB::ZLIB)
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_ZLIB=1)
else()
  target_compile_definitions(slr_harness PRIVATE SLR_WITH_ZLIB=0)
endif()
target_link_libraries(slr_harness PUBLIC nlohmann_json::nlohmann_json)

add_executable(slr cli/main.cpp)
target_link_libraries(slr PRIVATE slr_harness)
