# SPDX-License-Identifier: MIT
# slr_reference: the scene model, the shared vertex stage and the scalar reference renderer.
add_library(slr_reference STATIC
  camera.cpp
  geometry.cpp
  lighting.cpp
  raster.cpp
  renderer.cpp
  scanline.cpp
  shadows.cpp
  vertex_stage.cpp
)
add_library(slr::reference ALIAS slr_reference)
target_link_libraries(slr_reference PUBLIC slr_options glm::glm)
