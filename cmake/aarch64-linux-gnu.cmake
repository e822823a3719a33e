# SPDX-License-Identifier: MIT
# Cross build for AArch64 (the neon64 target) with Debian's g++-aarch64-linux-gnu, its tests run
# under qemu-user (CTest and gtest_discover_tests go through CMAKE_CROSSCOMPILING_EMULATOR).
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# scripts/test-aarch64.sh installs what it needs and runs it.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR /usr/bin/qemu-aarch64 -L /usr/aarch64-linux-gnu)

# Libraries: the arm64 packages (libgtest-dev:arm64 in /usr/lib/aarch64-linux-gnu) and the cross
# sysroot. Header-only packages (GLM, xsimd, nlohmann-json, CLI11) are the host's: their
# headers are in /usr/include, searched after the sysroot's (so the sysroot's C library headers
# win), and xsimd's config sits in the amd64 library folder.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(xsimd_DIR /usr/lib/x86_64-linux-gnu/cmake/xsimd CACHE PATH "header-only; the amd64 package's config")
set(CMAKE_CXX_FLAGS_INIT "-idirafter /usr/include")

# What the cross build leaves out: OpenImageIO (its arm64 package cannot be installed beside the
# amd64 one) and with it the report's zlib, Google Benchmark (not installed for arm64); tinyobjloader is compiled from the
# host's header (its arm64 package would upgrade the host's libc).
set(SLR_WITH_OPENIMAGEIO OFF CACHE BOOL "")
set(SLR_WITH_ZLIB OFF CACHE BOOL "")
set(SLR_WITH_GL OFF CACHE BOOL "")  # the GL leg is checked natively: llvmpipe is the host's  # the report it cannot write anyway, without OpenImageIO
set(SLR_BUILD_BENCHMARKS OFF CACHE BOOL "")
# The Highway example kernel (examples/): checked natively; the cross build checks slr's own neon64.
set(SLR_BUILD_EXAMPLES OFF CACHE BOOL "")
set(SLR_TINYOBJLOADER_FROM_HEADER ON CACHE BOOL "")
