# SPDX-License-Identifier: MIT
# What `cmake --install` puts under the prefix, the CMake package that a kernel author's project
# finds with find_package(slr), and the Debian package that `cpack -G DEB` makes of the same:
#   bin/slr (and bin/slr_bench_* where built)
#   include/slr/kernel_abi.h               slr::kernel_abi (INTERFACE: the ABI header)
#   lib/slr/libslr_kernel.so               slr::kernel (slr's own kernel, loadable with --kernel)
#   lib/cmake/slr/                         slrConfig.cmake, its version file, slr_add_kernel_test()
#   share/slr/scenes/                      the bundled suite (slr crosscheck's default)
#   share/slr/examples/hwy_kernel/         the Highway example kernel's source
#   share/man/man1/slr.1                   made from the command line's own help (slr help --man)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SLR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/slr)
set(SLR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/slr)

# The ABI header as a target of its own: a kernel library links slr::kernel_abi and nothing else.
add_library(slr_kernel_abi INTERFACE)
add_library(slr::kernel_abi ALIAS slr_kernel_abi)
target_include_directories(slr_kernel_abi INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slr_kernel_abi PROPERTIES EXPORT_NAME kernel_abi)
set_target_properties(slr_kernel PROPERTIES EXPORT_NAME kernel)
set_target_properties(slr PROPERTIES EXPORT_NAME slr)

install(TARGETS slr slr_kernel_abi slr_kernel EXPORT slrTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/slr)
install(FILES ${PROJECT_SOURCE_DIR}/include/slr/kernel_abi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/slr)
foreach(_bench slr_bench_span slr_bench_frame slr_bench_fuzz)
  if(TARGET ${_bench})
    install(TARGETS ${_bench} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${SLR_INSTALL_DATADIR}/scenes)
install(FILES ${PROJECT_SOURCE_DIR}/examples/hwy_kernel/hwy_span_kernel.cpp
        DESTINATION ${SLR_INSTALL_DATADIR}/examples/hwy_kernel)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The man page, from the same text as `slr SUBCOMMAND --help` (run through the emulator in a
# cross build).
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/slr.1
                   COMMAND slr help --man > ${PROJECT_BINARY_DIR}/slr.1
                   DEPENDS slr VERBATIM)
add_custom_target(slr_man_page ALL DEPENDS ${PROJECT_BINARY_DIR}/slr.1)
install(FILES ${PROJECT_BINARY_DIR}/slr.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

install(EXPORT slrTargets NAMESPACE slr:: DESTINATION ${SLR_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/package/slrConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/slrConfig.cmake
                              INSTALL_DESTINATION ${SLR_INSTALL_CMAKEDIR}
                              PATH_VARS SLR_INSTALL_DATADIR CMAKE_INSTALL_INCLUDEDIR)
# SameMinorVersion: before 1.0 a minor version may change the ABI's or the CLI's meaning.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/slrConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/slrConfig.cmake ${PROJECT_BINARY_DIR}/slrConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/package/slrKernelTest.cmake
        DESTINATION ${SLR_INSTALL_CMAKEDIR})

# `cpack -G DEB` in the build tree: slr_VERSION_ARCH.deb, installed under /usr. The libraries'
# packages come from dpkg-shlibdeps; POV-Ray is run, not linked, so it is named here.
set(CPACK_PACKAGE_NAME slr)
set(CPACK_PACKAGE_VENDOR "the slr developers")
set(CPACK_PACKAGE_CONTACT "the slr developers <slr@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "cross-checked SIMD reference test harness for rendering (Phong, Blinn, Gouraud, shadows)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "slr renders scenes with a double-precision reference renderer, its xsimd float32 renderer on every "
       "SIMD target and POV-Ray, and compares them within derived error budgets; it fuzzes SIMD span "
       "kernels, including ones loaded from libraries of its C ABI, and reduces failing cases.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # the build's debug info stays in the build tree
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "povray")
# What a kernel author's project builds with (slr_add_kernel_test), and the example's library.
# Mesa's EGL and llvmpipe: the GL leg (skipped, with the reason, without them).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "cmake, g++, libhwy-dev, libegl-mesa0, libgl1-mesa-dri")
include(CPack)
