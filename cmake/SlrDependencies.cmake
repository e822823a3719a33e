# SPDX-License-Identifier: MIT
# Finds every dependency (all Debian packages) and works around two Debian 12 packaging bugs.
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)            # glm::glm
find_package(xsimd CONFIG REQUIRED)          # xsimd (no namespace)
find_package(nlohmann_json CONFIG REQUIRED)  # nlohmann_json::nlohmann_json
find_package(CLI11 CONFIG REQUIRED)          # CLI11::CLI11
option(SLR_WITH_OPENIMAGEIO "Read, write and compare image files with OpenImageIO (OFF: slr cannot)" ON)
option(SLR_WITH_GL "Hold coverage to Mesa's llvmpipe through EGL (OFF: the GL leg is skipped, with the reason)" ON)
if(SLR_WITH_GL)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)  # OpenGL::OpenGL, OpenGL::EGL (GLVND)
endif()
option(SLR_WITH_ZLIB "Deflate the report's pixel data and .pov files with zlib (OFF: slr cannot write a report)" ON)
if(SLR_WITH_ZLIB)
  find_package(ZLIB REQUIRED)                  # ZLIB::ZLIB
endif()
option(SLR_TINYOBJLOADER_FROM_HEADER "Compile tinyobjloader from its header, not link its library" OFF)
if(SLR_TINYOBJLOADER_FROM_HEADER)
  find_path(SLR_TINYOBJLOADER_INCLUDE tiny_obj_loader.h REQUIRED)
  add_library(slr_tinyobjloader STATIC ${PROJECT_SOURCE_DIR}/harness/io/tinyobjloader_from_header.cpp)
  target_include_directories(slr_tinyobjloader SYSTEM PUBLIC ${SLR_TINYOBJLOADER_INCLUDE})
  target_compile_definitions(slr_tinyobjloader PUBLIC TINYOBJLOADER_USE_DOUBLE)
  add_library(tinyobjloader::tinyobjloader_double ALIAS slr_tinyobjloader)
else()
  find_package(tinyobjloader CONFIG REQUIRED)  # tinyobjloader::tinyobjloader_double
endif()
if(SLR_WITH_OPENIMAGEIO)
  find_package(OpenImageIO CONFIG REQUIRED)    # OpenImageIO::OpenImageIO
endif()

# Debian bug 1: libxsimd-dev's target links "xtl", which its config never finds, so the link
# line gets -lxtl and fails. xtl is needed only for XSIMD_ENABLE_XTL_COMPLEX, which we don't use.
if(NOT TARGET xtl)
  set_target_properties(xsimd PROPERTIES INTERFACE_LINK_LIBRARIES "")
endif()

# Debian bug 2: OpenImageIO::OpenImageIO lists /usr/include/opencv4, which exists only when
# libopencv-core-dev is installed; CMake's generate step rejects a missing include directory.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  if(NOT SLR_WITH_OPENIMAGEIO)
    break()
  endif()
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_keep "")
    foreach(_d IN LISTS _dirs)
      if(EXISTS "${_d}")
        list(APPEND _keep "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_keep}")
  endif()
endforeach()

if(SLR_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)        # GTest::gtest, GTest::gtest_main
endif()
if(SLR_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)    # benchmark::benchmark
endif()
