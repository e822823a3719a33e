// SPDX-License-Identifier: MIT
// Sub-commands of `slr`, parsed with CLI11.
#include "harness/cli.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "harness/errors.h"
#include "harness/image_io.h"
#include "harness/scene_io.h"
#include "reference/renderer.h"
#include "simd/dispatch.h"
#include "simd/renderer.h"

namespace slr {
namespace {

constexpr int kExitPass = 0;
constexpr int kExitBadInput = 2;

void AddOverrideOptions(CLI::App* cmd, SceneOverrides& o) {
    cmd->add_option("--shading", o.shading, "override render.shading: flat | gouraud | phong");
    cmd->add_option("--specular", o.specular, "override render.specular: phong | blinn");
    cmd->add_option("--interpolation", o.interpolation, "override render.interpolation: screen | perspective");
    cmd->add_option("--cull", o.cull, "override render.cull: none | back");
    cmd->add_option("--shadows", o.shadows, "override render.shadows.method: none | projected | map | volume");
    cmd->add_option("--two-sided", o.twoSided, "override render.two_sided: true | false");
    cmd->add_option("--width", o.width, "override image.width");
    cmd->add_option("--height", o.height, "override image.height");
}

struct RenderOptions {
    std::string scene, output, backend = "reference", arch = "best";
    bool srgb = false;
    SceneOverrides overrides;
};

simd::Target ParseTargetOption(const std::string& name) {
    const auto target = simd::ParseTarget(name);
    if (!target) throw InputError("--arch: '" + name + "' is not one of best | scalar | sse2 | sse4.2 | avx2 | avx512");
    if (!simd::Info(*target).available)
        throw InputError(std::string("--arch: this CPU cannot run the ") + simd::Info(*target).name + " target");
    return *target;
}

int RunArchs() {
    std::printf("%-8s %-10s %-10s %s\n", "target", "xsimd", "this CPU", "");
    const simd::Target best = simd::BestTarget();
    for (const auto& t : simd::Targets())
        std::printf("%-8s %-10s %-10s %s\n", t.name, t.archName, t.available ? "runs" : "cannot run",
                    t.target == best ? "(best: used by --arch best)" : "");
    return kExitPass;
}

int RunRender(const RenderOptions& opt) {
    Scene scene = LoadSceneFile(opt.scene);
    ApplyOverrides(scene, opt.overrides);
    const auto t0 = std::chrono::steady_clock::now();
    Image image;
    std::string what = opt.backend;
    if (opt.backend == "reference") {
        image = ref::Render(scene);
    } else if (opt.backend == "simd") {
        const simd::Target target = ParseTargetOption(opt.arch);
        what += std::string(" ") + simd::Info(target).name;
        image = simd::Render(scene, target);
    } else {
        throw InputError("--backend: '" + opt.backend + "' is not one of reference | simd");
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WriteImage(image, opt.output, opt.srgb ? PngEncoding::kSrgb : PngEncoding::kLinear);
    std::fprintf(stderr, "slr: rendered %s (%dx%d, %s) in %.1f ms -> %s\n", opt.scene.c_str(),
                 scene.width, scene.height, what.c_str(), ms, opt.output.c_str());
    return kExitPass;
}

}  // namespace

int RunCommandLine(int argc, char** argv) {
    CLI::App app{"slr: a cross-checked SIMD reference test harness for the textbook illumination models"};
    app.require_subcommand(1);

    RenderOptions render;
    CLI::App* renderCmd = app.add_subcommand("render", "render a scene file to PNG or EXR");
    renderCmd->add_option("scene", render.scene, "scene file (JSON, format v1)")->required();
    renderCmd->add_option("-o,--output", render.output, "output image (.png: 16-bit linear, .exr: float RGBAZ)")
        ->required();
    renderCmd->add_option("--backend", render.backend, "reference | simd");
    renderCmd->add_option("--arch", render.arch, "simd target: best | scalar | sse2 | sse4.2 | avx2 | avx512");
    renderCmd->add_flag("--srgb", render.srgb, "encode PNG output as sRGB instead of linear");
    AddOverrideOptions(renderCmd, render.overrides);

    CLI::App* archsCmd = app.add_subcommand("archs", "list the SIMD targets compiled in and which this CPU runs");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "slr: %s (see slr --help)\n", e.what());
        return kExitBadInput;
    }
    try {
        if (renderCmd->parsed()) return RunRender(render);
        if (archsCmd->parsed()) return RunArchs();
    } catch (const InputError& e) {
        std::fprintf(stderr, "slr: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "slr: out of memory\n");
        return kExitBadInput;
    }
    return kExitBadInput;
}

}  // namespace slr
