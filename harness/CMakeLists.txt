# SPDX-License-Identifier: MIT
# slr_harness: scene I/O, image I/O and comparison, POV-Ray, fuzzer, report; and the `slr` CLI.
add_library(slr_harness STATIC
  cli.cpp
  crosscheck.cpp
  fuzz.cpp
  fuzz_isolated.cpp
  gl_raster.cpp
  image_compare.cpp
  image_io.cpp
  junit.cpp
  man_page.cpp
  merge.cpp
  mesh_io.cpp
  pov_shadows.cpp
  povray.cpp
  report.cpp
  report_data.cpp
  report_files.cpp
  scene_io.cpp
  shards.cpp
  summary_file.cpp
)
add_library(slr::harness ALIAS slr_harness)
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

add_executable(slr main.cpp)
target_link_libraries(slr PRIVATE slr_harness)
