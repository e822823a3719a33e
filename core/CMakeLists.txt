# SPDX-License-Identifier: MIT
# slr_core: what every renderer shares: the scene model, the camera, world geometry, the image,
# and the vertex stage (transform, clip, snap) whose screen triangles both renderers draw.
add_library(slr_core STATIC
  camera.cpp
  geometry.cpp
  vertex_stage.cpp
  polygon_scan.cpp
)
add_library(slr::core ALIAS slr_core)
target_link_libraries(slr_core PUBLIC slr_options glm::glm)
