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
  reference/polygon_test.cpp
  reference/raster_test.cpp
  reference/scanline_test.cpp
  reference/segment_test.cpp
  reference/shadow_map_test.cpp
  reference/two_sided_test.cpp
)
slr_add_test_binary(slr_tests_core
  core/geometry_test.cpp
  core/vertex_stage_test.cpp
)
slr_add_test_binary(slr_tests_oracle
  oracle/error_budget_test.cpp
)
slr_add_test_binary(slr_tests_harness
  harness/scene_io_test.cpp
  harness/mesh_io_test.cpp
  harness/povray_test.cpp
  harness/pov_shadows_test.cpp
  harness/shards_test.cpp
  harness/merge_test.cpp
  harness/report_data_test.cpp
  harness/image_compare_test.cpp
  harness/image_io_test.cpp
)
# The GL leg against llvmpipe (where slr is built with EGL: not the sanitizer build, whose leak
# checker would report Mesa's own allocations).
if(SLR_WITH_GL)
  target_sources(slr_tests_harness PRIVATE harness/gl_raster_test.cpp)
  add_test(NAME Fuzz.GlLegShortCampaign
           COMMAND slr fuzz --seed 3 --cases 2000 --gl --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-gl)
  set_tests_properties(Fuzz.GlLegShortCampaign PROPERTIES
    PASS_REGULAR_EXPRESSION "2000 cases in [^\n]*, 0 failing.*GL leg \\(llvmpipe\\): 2000 cases")
endif()

# The cross-check report in headless Chromium through Selenium (Debian's chromium,
# chromium-driver, python3-selenium; /usr/bin/python3, which has the Debian module).
add_test(NAME Report.InARealBrowser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/report/report_browser_test.py --slr $<TARGET_FILE:slr>
                 --scenes ${PROJECT_SOURCE_DIR}/tests/data/report --out ${CMAKE_CURRENT_BINARY_DIR}/report-browser-test)
set_tests_properties(Report.InARealBrowser PROPERTIES TIMEOUT 300)
# The main job on the bundled suite, POV-Ray and the GL leg included: every scene passes, its
# coverage is llvmpipe's, its report within its size (not under the sanitizers: the build has no
# GL leg, and the run is several times slower).
if(NOT SLR_SANITIZE AND SLR_WITH_GL)
  add_test(NAME Crosscheck.BundledSuitePassesWithGlAndKeepsItsSize
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/report/bundled_suite_test.py --slr $<TARGET_FILE:slr>
                   --scenes ${PROJECT_SOURCE_DIR}/scenes --out ${CMAKE_CURRENT_BINARY_DIR}/bundled-suite-test)
  set_tests_properties(Crosscheck.BundledSuitePassesWithGlAndKeepsItsSize PROPERTIES TIMEOUT 600)
  # The real-mesh suite (public meshes, 48 scenes, about 5 minutes on two cores): not under the
  # sanitizers for the same reasons and its time.
  add_test(NAME Crosscheck.RealMeshSuitePassesWithNothingUnexplained
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/report/real_mesh_suite_test.py --slr $<TARGET_FILE:slr>
                   --scenes ${PROJECT_SOURCE_DIR}/scenes/real_meshes --out ${CMAKE_CURRENT_BINARY_DIR}/real-mesh-suite)
  set_tests_properties(Crosscheck.RealMeshSuitePassesWithNothingUnexplained PROPERTIES TIMEOUT 1500)
endif()

# --junit of fuzz, crosscheck and merge, read back with a real JUnit reader (Debian's
# python3-junitparser); and the command line's help, man page and README saying the same.
add_test(NAME Cli.JunitFilesReadByJunitparser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/harness/junit_test.py --slr $<TARGET_FILE:slr>
                 --scenes ${PROJECT_SOURCE_DIR}/tests/data/report --out ${CMAKE_CURRENT_BINARY_DIR}/junit-test)
set_tests_properties(Cli.JunitFilesReadByJunitparser PROPERTIES TIMEOUT 300)
# An --arch that names no target is refused (exit 2, one line) even by the reference backend.
add_test(NAME Cli.UnknownArchRefusedWhateverTheBackend
         COMMAND sh -c "\"$1\" render \"$2\" -o \"$3\" --backend reference --arch avx1024 2>&1; echo exit $?" sh
                 $<TARGET_FILE:slr> ${PROJECT_SOURCE_DIR}/scenes/lowpoly_flat.json
                 ${CMAKE_CURRENT_BINARY_DIR}/unknown-arch.png)
set_tests_properties(Cli.UnknownArchRefusedWhateverTheBackend PROPERTIES
  PASS_REGULAR_EXPRESSION "^slr: --arch: 'avx1024' is not one of [^\n]*\nexit 2\n$")
add_test(NAME Cli.HelpManPageAndReadmeAgree
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/harness/cli_docs_test.py --slr $<TARGET_FILE:slr>
                 --readme ${PROJECT_SOURCE_DIR}/README.md --man ${PROJECT_BINARY_DIR}/slr.1 --version ${PROJECT_VERSION})

# libFuzzer targets (clang only: g++ has no -fsanitize=fuzzer). Configure a separate build with
#   CXX=clang++ cmake -B build-fuzz -DSLR_BUILD_FUZZERS=ON -DSLR_SANITIZE=ON
# and see scripts/fuzz-loader.sh.
if(SLR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SLR_BUILD_FUZZERS needs clang (libFuzzer)")
  endif()
  foreach(fuzzer scene_loader_fuzzer mesh_reader_fuzzer)
    add_executable(${fuzzer} fuzz/${fuzzer}.cpp)
    target_link_libraries(${fuzzer} PRIVATE slr_harness)
    target_compile_definitions(${fuzzer} PRIVATE SLR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

slr_add_test_binary(slr_tests_simd
  simd/agreement_test.cpp
  simd/binning_test.cpp
  simd/clear_tile_test.cpp
  simd/dispatch_test.cpp
  simd/huge_pages_test.cpp
  simd/lanes_test.cpp
  simd/pow_test.cpp
  simd/shadows_test.cpp
  simd/span_walker_test.cpp
  simd/tile_spans_test.cpp
  simd/vertex_projection_test.cpp
  simd/worker_pool_test.cpp
)

# The sse2 and sse4.2 objects must be real SSE code (no VEX/EVEX encodings, so no SIGILL on a
# CPU without AVX), and every arch object may define only the span kernel instantiations.
add_test(NAME ArchObjects.NoLeaksBetweenTargets
         COMMAND ${CMAKE_COMMAND} -E env OBJDUMP=${CMAKE_OBJDUMP} NM=${CMAKE_NM}
                 ${PROJECT_SOURCE_DIR}/scripts/check-arch-objects.sh ${SLR_SIMD_ARCH_OBJECTS})

# The kernel with planted faults: a whole kernel per fault, one translation unit each, so that
# they compile side by side instead of one after another at the end of the build;
# position-independent, for the faulty kernel library below as well.
set(SLR_FAULTY_SPAN_SOURCES fuzz/faulty_span_drop_attenuation.cpp fuzz/faulty_span_span_end.cpp
    fuzz/faulty_span_no_renormalize.cpp fuzz/faulty_span_lane_mask.cpp fuzz/faulty_span_depth_tie.cpp)
set(SLR_FAULTY_KERNEL_SOURCES fuzz/faulty_kernel.cpp ${SLR_FAULTY_SPAN_SOURCES})
set_property(SOURCE ${SLR_FAULTY_KERNEL_SOURCES} APPEND PROPERTY COMPILE_OPTIONS ${SLR_KERNEL_DEBUG_OPTIONS})
add_library(slr_faulty_spans OBJECT ${SLR_FAULTY_SPAN_SOURCES})
target_link_libraries(slr_faulty_spans PRIVATE slr_options xsimd)
set_target_properties(slr_faulty_spans PROPERTIES POSITION_INDEPENDENT_CODE ON)
slr_add_test_binary(slr_tests_crosscheck
  crosscheck/fuzz_test.cpp
  fuzz/faulty_kernel.cpp
  $<TARGET_OBJECTS:slr_faulty_spans>
)
if(SLR_SANITIZE)  # vector kernel builds: sanitized as simd/CMakeLists.txt's
  set_property(SOURCE ${SLR_FAULTY_KERNEL_SOURCES} APPEND PROPERTY COMPILE_OPTIONS ${SLR_VECTOR_KERNEL_SANITIZE_OPTIONS})
endif()

# The mutation score's catalogue (scripts/mutation_score.py) must still apply to the code: each
# planted fault's text occurs once in its file.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME MutationCatalogue.AppliesToTheCode
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutation_score.py --check)

# Every C++ source follows .clang-format (clang-format 14, Debian's).
find_program(SLR_CLANG_FORMAT NAMES clang-format clang-format-14 REQUIRED)
file(GLOB_RECURSE SLR_FORMATTED_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/core/*.h ${PROJECT_SOURCE_DIR}/core/*.cpp
     ${PROJECT_SOURCE_DIR}/reference/*.h ${PROJECT_SOURCE_DIR}/reference/*.cpp
     ${PROJECT_SOURCE_DIR}/simd/*.h ${PROJECT_SOURCE_DIR}/simd/*.cpp
     ${PROJECT_SOURCE_DIR}/oracle/*.h ${PROJECT_SOURCE_DIR}/oracle/*.cpp
     ${PROJECT_SOURCE_DIR}/harness/*.h ${PROJECT_SOURCE_DIR}/harness/*.cpp
     ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp
     ${PROJECT_SOURCE_DIR}/benchmarks/*.h ${PROJECT_SOURCE_DIR}/benchmarks/*.cpp
     ${PROJECT_SOURCE_DIR}/include/*.h ${PROJECT_SOURCE_DIR}/tests/*.c ${PROJECT_SOURCE_DIR}/examples/*.h
     ${PROJECT_SOURCE_DIR}/examples/*.cpp ${PROJECT_SOURCE_DIR}/examples/*.c)
# Each product source one concept, each function one step: at most 500 lines a file, 120 a
# function (scripts/check-sizes.py: how functions are found).
add_test(NAME Style.FilesAndFunctionsWithinTheirSizes
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-sizes.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.FuzzingMutationTableIsTheCatalogue
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/style/mutation_table_test.py)
add_test(NAME Style.SizeCheckFindsWhatIsOver COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/style/check_sizes_test.py)
add_test(NAME Format.SourcesFollowClangFormat
         COMMAND ${SLR_CLANG_FORMAT} --dry-run -Werror --style=file ${SLR_FORMATTED_SOURCES})

# Kernel libraries of the C ABI (include/slr/kernel_abi.h) loaded with --kernel: slr's own
# (simd/libslr_kernel.so), one with planted faults, and malformed ones in C that must be refused.
enable_language(C)
add_library(slr_faulty_kernel SHARED kernel_abi/faulty_kernel_library.cpp $<TARGET_OBJECTS:slr_faulty_spans>)
target_link_libraries(slr_faulty_kernel PRIVATE slr_options xsimd)
# slr's kernel at its declared errors (SSE2 lanes: x86 only): at slr's own (division 1u, 1/sqrt
# 9u), and at 6144u for one of them (its terms then dominate the budget, which it nearly
# reaches), against which a budget shrunk by that term fails. Not in the sanitizer build: they
# check the budget's arithmetic, which the release build's run checks alike, and their campaigns
# were half of that build's test time.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT SLR_SANITIZE)
  set_property(SOURCE kernel_abi/perturbed_kernel_library.cpp APPEND PROPERTY COMPILE_OPTIONS ${SLR_KERNEL_DEBUG_OPTIONS})
  foreach(_variant "perturbed:1:9" "perturbed_division:6144:9" "perturbed_inv_sqrt:1:6144")
    string(REPLACE ":" ";" variant "${_variant}")
    list(GET variant 0 _name)
    list(GET variant 1 _division)
    list(GET variant 2 _inv_sqrt)
    add_library(slr_${_name}_kernel SHARED kernel_abi/perturbed_kernel_library.cpp)
    target_link_libraries(slr_${_name}_kernel PRIVATE slr_options xsimd)
    target_compile_definitions(slr_${_name}_kernel PRIVATE SLR_PERTURBED_NAME="${_name}"
      SLR_PERTURBED_DIVISION=${_division} SLR_PERTURBED_INV_SQRT=${_inv_sqrt})
  endforeach()
endif()
set(SLR_MALFORMED_KERNELS version no_entry no_targets twice none_runs)
set(_kind 1)
foreach(malformed ${SLR_MALFORMED_KERNELS})
  add_library(slr_malformed_${malformed} SHARED kernel_abi/malformed_kernel.c)
  target_include_directories(slr_malformed_${malformed} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(slr_malformed_${malformed} PRIVATE SLR_MALFORMED_KIND=${_kind})
  target_compile_options(slr_malformed_${malformed} PRIVATE -std=c99 -Wall -Wextra -Wpedantic -Werror)
  math(EXPR _kind "${_kind} + 1")
endforeach()
add_library(slr_misbehaving_kernel SHARED kernel_abi/misbehaving_kernel.c)
target_include_directories(slr_misbehaving_kernel PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(slr_misbehaving_kernel PRIVATE -std=c99 -Wall -Wextra -Werror)
slr_add_test_binary(slr_tests_kernel_abi kernel_abi/kernel_library_test.cpp)
add_dependencies(slr_tests_kernel_abi slr_misbehaving_kernel)
add_dependencies(slr_tests_kernel_abi slr_kernel slr_faulty_kernel)
if(TARGET slr_perturbed_kernel)
  add_dependencies(slr_tests_kernel_abi slr_perturbed_kernel slr_perturbed_division_kernel slr_perturbed_inv_sqrt_kernel)
  target_compile_definitions(slr_tests_kernel_abi PRIVATE SLR_PERTURBED_KERNEL_LIBRARY="$<TARGET_FILE:slr_perturbed_kernel>"
    SLR_PERTURBED_DIVISION_KERNEL_LIBRARY="$<TARGET_FILE:slr_perturbed_division_kernel>"
    SLR_PERTURBED_INV_SQRT_KERNEL_LIBRARY="$<TARGET_FILE:slr_perturbed_inv_sqrt_kernel>")
endif()
target_compile_definitions(slr_tests_kernel_abi PRIVATE
  SLR_OWN_KERNEL_LIBRARY="$<TARGET_FILE:slr_kernel>" SLR_FAULTY_KERNEL_LIBRARY="$<TARGET_FILE:slr_faulty_kernel>"
  SLR_MALFORMED_KERNEL_DIR="$<TARGET_FILE_DIR:slr_malformed_version>"
  SLR_MISBEHAVING_KERNEL_LIBRARY="$<TARGET_FILE:slr_misbehaving_kernel>")
foreach(malformed ${SLR_MALFORMED_KERNELS})
  add_dependencies(slr_tests_kernel_abi slr_malformed_${malformed})
endforeach()
# The command line: slr's own kernel fuzzed through the ABI beside the built-in target; a
# planted fault in a loaded kernel found, with a repro that loads the library; a malformed
# library refused in one line.
add_test(NAME KernelCli.FuzzSlrsOwnKernelThroughTheAbi
         COMMAND slr fuzz --kernel $<TARGET_FILE:slr_kernel> --arch slr:sse2,sse2 --cases 100
                 --out ${CMAKE_CURRENT_BINARY_DIR}/kernel-cli-own)
add_test(NAME KernelCli.PlantedFaultFoundWithARepro
         COMMAND slr fuzz --kernel $<TARGET_FILE:slr_faulty_kernel> --arch faulty:span-end --cases 200 --stop-after 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/kernel-cli-faulty)
set_tests_properties(KernelCli.PlantedFaultFoundWithARepro PROPERTIES
  PASS_REGULAR_EXPRESSION "1 failing.*--arch faulty:span-end --kernel [^ ]*libslr_faulty_kernel.so")
add_test(NAME KernelCli.MalformedLibraryRefused COMMAND slr archs --kernel $<TARGET_FILE:slr_malformed_version>)
set_tests_properties(KernelCli.MalformedLibraryRefused PROPERTIES
  PASS_REGULAR_EXPRESSION "slr: --kernel [^ ]*libslr_malformed_version.so: built for kernel ABI version 3, this slr has version 2")
# The Highway example (examples/): fuzzed on every target Highway compiles for here, beside
# slr's own; its copy with a planted fault (1/(r^2 + l) attenuation) found and reduced.
if(TARGET slr_hwy_kernel)
  add_test(NAME KernelCli.HighwayExampleOnEveryTarget
           COMMAND slr fuzz --kernel $<TARGET_FILE:slr_hwy_kernel> --cases 300
                   --out ${CMAKE_CURRENT_BINARY_DIR}/kernel-cli-hwy)
  add_test(NAME KernelCli.HighwayPlantedFaultFoundAndReduced
           COMMAND slr fuzz --kernel $<TARGET_FILE:slr_hwy_kernel_faulty> --cases 1000 --stop-after 1
                   --out ${CMAKE_CURRENT_BINARY_DIR}/kernel-cli-hwy-faulty)
  set_tests_properties(KernelCli.HighwayPlantedFaultFoundAndReduced PROPERTIES
    PASS_REGULAR_EXPRESSION "colour beyond its bound / hwy-faulty:[a-z0-9_]+.*reduced to [1-3] triangle\\(s\\), 1 light\\(s\\).*--kernel [^ ]*libslr_hwy_kernel_faulty.so")
endif()
# A kernel that crashes: with --kernel the campaign runs in child processes, reports the crash
# as a failing case with its scene on disk, and goes on to the end.
add_test(NAME KernelCli.CrashingKernelIsAFailingCase
         COMMAND slr fuzz --kernel $<TARGET_FILE:slr_misbehaving_kernel> --arch misbehaving:crash --cases 3
                 --out ${CMAKE_CURRENT_BINARY_DIR}/kernel-cli-crash)
set_tests_properties(KernelCli.CrashingKernelIsAFailingCase PROPERTIES
  PASS_REGULAR_EXPRESSION "3 cases in [^\n]*3 failing.*kernel crashed \\(signal 11, Segmentation fault\\) / misbehaving:crash")
