# SPDX-License-Identifier: MIT
# Google Benchmark suites. Run them with benchmarks/run.sh (pinned, repetitions, JSON).
add_library(slr_bench_workloads STATIC workloads.cpp)
target_link_libraries(slr_bench_workloads PUBLIC slr_harness)

add_executable(slr_bench_span span_bench.cpp)
target_link_libraries(slr_bench_span PRIVATE slr_simd benchmark::benchmark)

add_executable(slr_bench_frame frame_bench.cpp)
target_link_libraries(slr_bench_frame PRIVATE slr_bench_workloads benchmark::benchmark)
target_compile_definitions(slr_bench_frame PRIVATE SLR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(slr_bench_fuzz fuzz_bench.cpp)
target_link_libraries(slr_bench_fuzz PRIVATE slr_harness benchmark::benchmark)

# The deterministic performance gate: callgrind instruction counts of the span kernel.
add_executable(slr_instr_count instruction_count.cpp)
target_link_libraries(slr_instr_count PRIVATE slr_simd)
if(SLR_BUILD_TESTS)
  add_test(NAME Perf.InstructionBudget
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-instructions.sh $<TARGET_FILE:slr_instr_count>
                   ${PROJECT_SOURCE_DIR}/benchmarks/baselines/instructions.txt)
endif()
