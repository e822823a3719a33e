// SPDX-License-Identifier: MIT
// Loading a kernel library of the C ABI (include/slr/kernel_abi.h) into the target list.
#include "simd/kernel_library.h"

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <dlfcn.h>

namespace slr::simd {
namespace {

std::map<std::string, std::vector<Target>>& Loaded() {  // by canonical path
    static std::map<std::string, std::vector<Target>> loaded;
    return loaded;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
    throw std::runtime_error("--kernel " + path + ": " + what);
}

}  // namespace

std::vector<Target> LoadKernelLibrary(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "no such file");
    const std::string canonical = std::filesystem::canonical(path, ec).string();
    if (auto it = Loaded().find(canonical); it != Loaded().end()) return it->second;
    // RTLD_LOCAL: the library's symbols stay its own (two libraries may both export
    // slr_kernel_describe); RTLD_NOW: a missing dependency fails here, not mid-campaign.
    void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
        const char* why = dlerror();
        Fail(path, std::string("cannot be loaded: ") + (why ? why : "dlopen failed"));
    }
    auto describe = reinterpret_cast<slr_kernel_describe_fn>(dlsym(handle, SLR_KERNEL_DESCRIBE_SYMBOL));
    if (describe == nullptr)
        Fail(path,
             "exports no " SLR_KERNEL_DESCRIBE_SYMBOL " (not a kernel library of slr's ABI: include/slr/kernel_abi.h)");
    const slr_kernel_description* d = describe(SLR_KERNEL_ABI_VERSION);
    if (d == nullptr) Fail(path, SLR_KERNEL_DESCRIBE_SYMBOL " returned no description");
    if (d->abi_version != SLR_KERNEL_ABI_VERSION)
        Fail(path, "built for kernel ABI version " + std::to_string(d->abi_version) + ", this slr has version " +
                       std::to_string(SLR_KERNEL_ABI_VERSION) + " (rebuild it against this slr's slr/kernel_abi.h)");
    const std::string name = d->name != nullptr ? d->name : "";
    if (name.empty() || name.find_first_of(": \t\n") != std::string::npos)
        Fail(path, "the description's name is empty or has a space or ':'");
    if (d->num_targets <= 0 || d->targets == nullptr) Fail(path, "the description lists no targets");
    if (d->num_targets > 64)
        Fail(path, "the description lists " + std::to_string(d->num_targets) + " targets (at most 64)");
    for (const auto& t : Targets())
        if (std::string(t.name).rfind(name + ":", 0) == 0)
            Fail(path, "a kernel named '" + name + "' is loaded already (from " + t.archName + ")");

    // Everything checked before any target is added: a bad library adds none.
    std::set<std::string> seen;
    std::vector<SpanFunction> entries;
    for (int k = 0; k < d->num_targets; ++k) {
        const slr_kernel_target& t = d->targets[k];
        const std::string target = t.name != nullptr ? t.name : "";
        if (target.empty() || target.find_first_of(": \t\n") != std::string::npos)
            Fail(path, "target " + std::to_string(k) + "'s name is empty or has a space or ':'");
        if (!seen.insert(target).second) Fail(path, "target '" + target + "' is listed twice");
        if (t.shade_symbol == nullptr) Fail(path, "target '" + target + "' names no shade entry");
        auto shade = reinterpret_cast<SpanFunction>(dlsym(handle, t.shade_symbol));
        if (shade == nullptr)
            Fail(path, "target '" + target + "': its shade entry " + t.shade_symbol + " is not exported");
        entries.push_back(shade);
    }
    std::vector<Target> added;
    for (int k = 0; k < d->num_targets; ++k) {
        const slr_kernel_target& t = d->targets[k];
        added.push_back(
            AddLibraryTarget(name + ":" + t.name, canonical, t.available, t.arithmetic, entries[std::size_t(k)]));
    }
    Loaded()[canonical] = added;
    return added;
}

std::vector<Target> LibraryTargets() {
    std::vector<Target> out;
    for (const auto& t : Targets())
        if (t.library && t.available) out.push_back(t.target);
    return out;
}

}  // namespace slr::simd
