// SPDX-License-Identifier: MIT
// libFuzzer target: the OFF and OBJ readers on arbitrary bytes (first byte picks the format).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "harness/errors.h"
#include "harness/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    try {
        if (data[0] & 1)
            slr::ReadObj(in, "fuzz.obj");
        else
            slr::ReadOff(in, "fuzz.off");
    } catch (const slr::InputError&) {
    }
    return 0;
}
