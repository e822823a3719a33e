# SPDX-License-Identifier: MIT
# slr_reference: the scalar, double-precision textbook renderer (lighting, exact coverage, the
# scanline walk, z-buffer, shadows). Never optimised: it is the definition the others meet.
add_library(slr_reference STATIC
  lighting.cpp
  raster.cpp
  renderer.cpp
  scanline.cpp
  shadows.cpp
)
add_library(slr::reference ALIAS slr_reference)
target_link_libraries(slr_reference PUBLIC slr_core)
