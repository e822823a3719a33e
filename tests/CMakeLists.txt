# SPDX-License-Identifier: MIT
include(GoogleTest)
