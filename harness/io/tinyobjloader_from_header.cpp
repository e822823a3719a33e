// SPDX-License-Identifier: MIT
// tinyobjloader's implementation from its installed header, for builds that cannot link its
// library (the AArch64 cross build: the arm64 package would replace the host's C library).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
