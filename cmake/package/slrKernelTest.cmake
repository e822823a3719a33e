# SPDX-License-Identifier: MIT
# slr_add_kernel_test(NAME name LIBRARY target
#                     [CASES n] [SEED s] [JUNIT file] [TIMEOUT seconds] [ARCH targets]
#                     [CROSSCHECK scene-or-folder...] [POVRAY] [LABELS label...])
#
# Registers the CTest test NAME: `slr fuzz --kernel $<TARGET_FILE:LIBRARY>` on CASES seeded
# cases (default 20000, seed 1), every oracle on the library's targets beside slr's own (or on
# ARCH, e.g. "mykernel:avx2"), failing cases written and reduced under
# <build>/slr/NAME/fuzz, and the verdicts as JUnit XML in JUNIT if given. With CROSSCHECK, also
# NAME_crosscheck: `slr crosscheck --kernel` on those scene files or folders (relative paths are
# taken from the calling CMakeLists.txt's folder; SLR_SCENES_DIR is the bundled suite), without
# POV-Ray unless POVRAY is given (it checks the reference, not the kernel), its JUnit file
# JUNIT with "_crosscheck" before the extension. Labels: slr, slr-kernel, and LABELS. Default
# TIMEOUT: 300 s plus 50 ms a case, a kernel's isolated campaign being one case at a time.
function(slr_add_kernel_test)
  cmake_parse_arguments(PARSE_ARGV 0 SLR "POVRAY" "NAME;LIBRARY;CASES;SEED;JUNIT;TIMEOUT;ARCH"
                        "CROSSCHECK;LABELS")
  if(NOT SLR_NAME OR NOT SLR_LIBRARY)
    message(FATAL_ERROR "slr_add_kernel_test: NAME and LIBRARY are required")
  endif()
  if(SLR_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "slr_add_kernel_test(${SLR_NAME}): unknown arguments ${SLR_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET ${SLR_LIBRARY})
    message(FATAL_ERROR "slr_add_kernel_test(${SLR_NAME}): LIBRARY ${SLR_LIBRARY} is not a target")
  endif()
  if(NOT DEFINED SLR_CASES)
    set(SLR_CASES 20000)
  endif()
  if(NOT DEFINED SLR_SEED)
    set(SLR_SEED 1)
  endif()
  if(NOT DEFINED SLR_TIMEOUT)
    math(EXPR SLR_TIMEOUT "300 + ${SLR_CASES} / 20")
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/slr/${SLR_NAME})
  set(fuzz_args fuzz --kernel $<TARGET_FILE:${SLR_LIBRARY}> --seed ${SLR_SEED} --cases ${SLR_CASES}
                --out ${out}/fuzz)
  if(SLR_ARCH)
    list(APPEND fuzz_args --arch ${SLR_ARCH})
  endif()
  if(SLR_JUNIT)
    list(APPEND fuzz_args --junit ${SLR_JUNIT})
  endif()
  add_test(NAME ${SLR_NAME} COMMAND slr::slr ${fuzz_args})
  set_tests_properties(${SLR_NAME} PROPERTIES TIMEOUT ${SLR_TIMEOUT} LABELS "slr;slr-kernel;${SLR_LABELS}")

  if(SLR_CROSSCHECK)
    set(scenes "")
    foreach(scene IN LISTS SLR_CROSSCHECK)
      if(NOT IS_ABSOLUTE "${scene}")
        set(scene ${CMAKE_CURRENT_SOURCE_DIR}/${scene})
      endif()
      list(APPEND scenes ${scene})
    endforeach()
    set(cross_args crosscheck ${scenes} --kernel $<TARGET_FILE:${SLR_LIBRARY}> --report ${out}/crosscheck
                   --fuzz-seconds 0)
    if(NOT SLR_POVRAY)
      list(APPEND cross_args --no-povray)
    endif()
    if(SLR_JUNIT)
      get_filename_component(dir ${SLR_JUNIT} DIRECTORY)
      get_filename_component(stem ${SLR_JUNIT} NAME_WLE)
      get_filename_component(ext ${SLR_JUNIT} LAST_EXT)
      list(APPEND cross_args --junit ${dir}/${stem}_crosscheck${ext})
    endif()
    add_test(NAME ${SLR_NAME}_crosscheck COMMAND slr::slr ${cross_args})
    set_tests_properties(${SLR_NAME}_crosscheck PROPERTIES TIMEOUT ${SLR_TIMEOUT}
                         LABELS "slr;slr-kernel;${SLR_LABELS}")
  endif()
endfunction()
