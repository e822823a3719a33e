# SPDX-License-Identifier: MIT
# slr_oracle: what decides whether the SIMD renderer agrees with the reference: the error
# budget (a derived bound per pixel and channel), the shared-stage and polygon checks, the
# frame checks beyond the budget, the metamorphic checks, and their verdict.
add_library(slr_oracle STATIC
  error_budget.cpp
  agreement.cpp
  gouraud_budget.cpp
  shared_stage_check.cpp
  independent_geometry.cpp
  polygon_check.cpp
  frame_checks.cpp
  front_end_check.cpp
  metamorphic.cpp
  verdict.cpp
)
add_library(slr::oracle ALIAS slr_oracle)
target_link_libraries(slr_oracle PUBLIC slr_reference slr_simd)
