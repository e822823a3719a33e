// SPDX-License-Identifier: MIT
// libFuzzer target: scene text -> ParseSceneText. Any outcome but success or InputError is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "harness/errors.h"
#include "harness/io/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // Mesh paths resolve against the test corpus, so the fuzzer can reach the mesh readers.
        slr::ParseSceneText(text, SLR_SOURCE_DIR "/tests/data/meshes");
    } catch (const slr::InputError&) {
    }
    return 0;
}
