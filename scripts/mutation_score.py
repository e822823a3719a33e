#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The fuzzer's mutation score.

Plants each fault of the catalogue below in the source, one at a time, rebuilds only what the
fault touches (the `slr` target), runs `slr fuzz` on the faulty build and reports whether the
fuzzer caught it, after how many cases, and what the failing case was reduced to.

  scripts/mutation_score.py                      # every fault, in a scratch copy (out/mutants)
  scripts/mutation_score.py --only ID,ID --cases 3000
  scripts/mutation_score.py --in-place --build-dir build --only ...   # this checkout (CI smoke)
  scripts/mutation_score.py --check              # every fault still applies to the code

A scratch copy (the default) copies the working tree, changes included, and builds it once
(a few minutes); --in-place changes this checkout's files and restores each one after its run,
also on Ctrl-C, then rebuilds. Exit status: 0 every fault caught, 1 some survived (or did not
compile), 2 the catalogue no longer applies to the code, or bad usage.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@dataclass
class Fault:
    id: str
    stage: str  # kernel, walker, set-up, tiles, threads, shadows, resolve, shared stage
    path: str  # relative to the source root
    find: str  # must occur exactly once in the file
    replace: str
    what: str
    # Set for a fault in an oracle (which no renderer fault would show): the test of that
    # oracle's teeth (a gtest filter of slr_tests_crosscheck), which must then fail.
    test: str = ""
    binary: str = "slr_tests_crosscheck"  # the test binary that holds `test`
    # Set for a fault in one target's own arithmetic: it only means something in a build
    # that compiles that target, fuzzed with --arch that target (else it is left out, said so).
    target: str = ""
    # Set for a fault in code both renderers share that only an external rasterizer sees: the
    # campaign runs with the GL leg (slr fuzz --gl; --no-gl runs it without, to show that
    # nothing else catches it).
    gl: bool = False


# Ordered by file, so that consecutive builds recompile as little as possible.
CATALOGUE = [
    # The span kernel (every target's object is rebuilt: the slow ones).
    Fault("kernel_depth_tie", "kernel", "simd/kernel/shade.h",
          "pass = pass & (z < load(planes.z));", "pass = pass & (z <= load(planes.z));",
          "an exact depth tie goes to the later triangle (shading pass)"),
    Fault("kernel_packed_segment_offset", "kernel", "simd/kernel/shade.h",
          "offset[segments] = span.y * stride + span.x0 - lanes;",
          "offset[segments] = span.y * stride + span.x0 - lanes + 1;",
          "packed short spans (AVX-512) read and written a pixel to the right of their samples"),
    Fault("kernel_packed_lane_index", "kernel", "simd/kernel/shade.h",
          "t[lanes + i] = float(i), b1[lanes + i] = span.b1", "t[lanes + i] = float(lanes + i), b1[lanes + i] = span.b1",
          "packed short spans (AVX-512) interpolated from the batch's lane, not the sample's place in its span"),
    Fault("kernel_packed_start_barycentrics", "kernel", "simd/kernel/shade.h",
          "b1[lanes + i] = span.b1, b2[lanes + i] = span.b2;", "b1[lanes + i] = spans[first].b1, b2[lanes + i] = span.b2;",
          "packed short spans (AVX-512) all start from the first span's barycentric"),
    Fault("kernel_map_gather_lanes", "kernel", "simd/kernel/shade.h",
          "attenuation * MapVisibility<A>(maps, l, p, pass)",
          "attenuation * MapVisibility<A>(maps, l, p, pass & (lane < B(8.0f)))",
          "shadow-map taps fetched for the first 8 lanes of a batch only (AVX-512's masked gather)"),
    Fault("kernel_depth_only_tie", "kernel", "simd/kernel/shade.h",
          ": z < stored);", ": z <= stored);",
          "an exact depth tie goes to the later triangle (the volumes' depth-only pass)"),
    Fault("vertex_lighting_back_lit_front", "kernel", "simd/kernel/vertex_lighting.h",
          "params.lights, m, p, {-normal.x, -normal.y, -normal.z}, v, -nDotV, pass, always);",
          "params.lights, m, p, normal, v, nDotV, pass, always);",
          "Gouraud's back vertex colours lit with the front's normal"),
    Fault("vertex_lighting_one_material", "kernel", "simd/kernel/vertex_lighting.h",
          "while (end < in.count && in.material[end] == material) ++end;", "while (end < in.count) ++end;",
          "every vertex of a chunk lit with its first vertex's material"),
    # The vectorised vertex stage (front-end oracle: bit for bit against the shared scalar stage).
    Fault("front_end_row_order", "front end", "simd/kernel/vertex_projection.h",
          "return (D(m[r]) * x + D(m[4 + r]) * y) + (D(m[8 + r]) * z + D(m[12 + r]));",
          "return ((D(m[r]) * x + D(m[4 + r]) * y) + D(m[8 + r]) * z) + D(m[12 + r]);",
          "the vectorised transform sums in another order than GLM's (rounding only)"),
    Fault("front_end_guard_lenient", "front end", "simd/kernel/vertex_projection.h",
          "(L::Abs(cy) <= guard * cw);", "(L::Abs(cy) <= D(2.0) * guard * cw);",
          "vertices up to twice the guard band above or below taken as needing no clipping"),
    # The lane operations themselves (tests/simd/lanes_test.cpp checks each on every target).
    Fault("lanes_masked_store_keeps_the_value", "kernel", "simd/kernel/lanes.h",
          "            xsimd::select(m, v, F::load_unaligned(p)).store_unaligned(p);",
          "            xsimd::select(m, F::load_unaligned(p), v).store_unaligned(p);",
          "a masked store writes the lanes outside its mask, and keeps those inside (targets without masked stores)",
          test="Targets/KernelArithmetic.EveryLanesOperationOnEveryLane/sse2", binary="slr_tests_simd"),
    Fault("lanes_avx512_store_lanes_or", "kernel", "simd/kernel/lanes.h",
          "_mm512_mask_storeu_ps(p, static_cast<__mmask16>(m) & static_cast<__mmask16>(bits), v);",
          "_mm512_mask_storeu_ps(p, static_cast<__mmask16>(m) | static_cast<__mmask16>(bits), v);",
          "AVX-512's lane store writes the lanes of its mask or of its bits, not of both",
          test="Targets/KernelArithmetic.EveryLanesOperationOnEveryLane/avx512", binary="slr_tests_simd"),
    Fault("kernel_attenuation_r2", "kernel", "simd/kernel/lighting.h",
          "L::Div(B(1.0f), r2 * invR + B(lights.attenuation[l]))", "L::Div(B(1.0f), r2 + B(lights.attenuation[l]))",
          "attenuation 1/(r^2 + l) instead of 1/(r + l)"),
    Fault("kernel_blinn_unnormalised", "kernel", "simd/kernel/lighting.h",
          "Dot(n, h) * InvSqrt<A>(h2)", "Dot(n, h)",
          "Blinn's half vector not normalised"),
    Fault("kernel_two_sided_flip", "kernel", "simd/kernel/shade.h",
          "const auto away = nDotV < B(0.0f);", "const auto away = nDotV > B(0.0f);",
          "two-sided lighting flips the side that faces the viewer"),
    Fault("kernel_map_bias_sign", "kernel", "simd/kernel/shadow_map_lookup.h",
          "depth = depth - B(maps.bias);", "depth = depth + B(maps.bias);",
          "shadow-map bias applied the wrong way"),
    Fault("resolve_rgba8_truncates", "resolve", "simd/kernel/resolve.h",
          "L::ToInt(clamped * B(255.0f) + B(0.5f))", "L::ToInt(clamped * B(255.0f))",
          "the RGBA8 resolve truncates instead of rounding"),
    Fault("resolve_tail_full_batch", "resolve", "simd/kernel/resolve.h",
          "if (i < cols) piece(i, cols - i);", "if (i < cols) piece(i, std::integral_constant<int, kLanes>{});",
          "a tile row's last batch written whole, over the next tile's first pixels"),
    Fault("resolve_head_whole_batch", "resolve", "simd/kernel/resolve.h",
          "if (i > 0) piece(0, i);", "if (i > 0) piece(0, std::integral_constant<int, kLanes>{});",
          "a tile row that starts inside a batch has its first piece written as a whole batch"),
    Fault("resolve_whole_batches_skipped", "resolve", "simd/kernel/resolve.h",
          "for (; i + kLanes <= cols; i += kLanes) piece(i, std::integral_constant<int, kLanes>{});",
          "for (; i + kLanes <= cols; i += 2 * kLanes) piece(i, std::integral_constant<int, kLanes>{});",
          "the resolve's loop of whole batches writes every other batch"),
    Fault("tile_spans_exact_range_wide", "walker", "simd/span_walker.cpp",
          "return c > -(std::int64_t(1) << 24) && c < (std::int64_t(1) << 24);",
          "return c > -(std::int64_t(1) << 27) && c < (std::int64_t(1) << 27);",
          "TileSpansKernel's double division used to 2^27 subpixels, beyond the 2^24 where it is exact"),
    Fault("clear_tile_last_batch", "tiles", "simd/kernel/resolve.h",
          "for (int i = 0; i < in.cols; i += kLanes) {", "for (int i = 0; i + kLanes < in.cols; i += kLanes) {",
          "a tile's depth and ids not cleared in each row's last batch (the previous tile's left there)"),
    Fault("resolve_empty_tile_colour", "resolve", "simd/kernel/resolve.h",
          "detail::PutLanes<Arch>(rgba + dst + i, bg8, n);", "detail::PutLanes<Arch>(rgba + dst + i, none, n);",
          "a tile without triangles written to the RGBA8 frame without its background colour"),
    # The span walker.
    Fault("walker_last_row", "walker", "simd/span_walker.cpp",
          "floorDiv(maxY - kHalf, kOne) + 1;", "floorDiv(maxY - kHalf, kOne);",
          "the last sample row of every triangle never walked"),
    Fault("walker_top_left_horizontal", "walker", "simd/span_walker.cpp",
          "const bool topLeft = IsTopLeftEdge(e.dx, e.dy);",
          "const bool topLeft = IsTopLeftEdge(e.dy == 0 ? -e.dx : e.dx, e.dy);",
          "the SIMD walker's top-left rule takes bottom edges for top edges (the reference keeps the rule)"),
    Fault("walker_bottom_edge_threshold", "walker", "simd/span_walker.cpp",
          "floorDiv(e.y0 - kHalf - e.threshold, kOne) + 1", "floorDiv(e.y0 - kHalf, kOne) + 1",
          "a horizontal bottom edge folded into the rows without its tie-break threshold"),
    Fault("walker_step_quotient_16bit", "walker", "simd/span_walker.cpp",
          "FloorDivMod(kOne * e.dx, b.den, b.stepQuotient, b.stepRemainder);",
          "FloorDivMod(kOne * e.dx, b.den, b.stepQuotient, b.stepRemainder), b.stepQuotient = std::int16_t(b.stepQuotient);",
          "an edge's step quotient cut to 16 bits (long, nearly horizontal edges)"),
    # The span kernel's rows (TileSpansKernel).
    Fault("tile_spans_truncated_bound", "walker", "simd/kernel/tile_spans.h",
          "const D q = L::Floor(", "const D q = L::Trunc(",
          "the kernel's row bounds truncated toward zero instead of floored (negative numerators)"),
    Fault("tile_spans_batch_last_row", "walker", "simd/kernel/tile_spans.h",
          "const int rows = in.rowEnd - row < kLanes ? in.rowEnd - row : kLanes;",
          "const int rows = in.rowEnd - row < kLanes ? in.rowEnd - row : kLanes - 1;",
          "the last row of every full batch of rows dropped (triangles taller than a batch)"),
    Fault("tile_spans_batch_one_pixel", "walker", "simd/kernel/tile_spans.h",
          "first, last, _CMP_LE_OQ);", "first, last, _CMP_LT_OQ);",
          "AVX-512's batch stores drop every row whose span is a single pixel"),
    Fault("tile_spans_batch_interleave", "walker", "simd/kernel/tile_spans.h",
          "t.high[j][l] = (field - 4) * 8 + span;", "t.high[j][l] = (field - 4) * 8 + (span + 1) % 8;",
          "AVX-512's batch stores give each span the next one's second barycentric and steps"),
    Fault("tile_spans_tie_break", "walker", "simd/kernel/tile_spans.h",
          "- 128 * std::int64_t(e.dy) - e.threshold));", "- 128 * std::int64_t(e.dy)));",
          "the kernel's row bounds without the top-left rule's threshold"),
    Fault("front_end_floor_exact", "front end", "simd/span_walker.cpp",
          "q -= double(q) > quotient;", "q -= double(q) >= quotient;",
          "the double-quotient floor division steps down at exact quotients too"),
    Fault("walker_switch_early", "walker", "simd/span_walker.cpp",
          "int((std::int64_t(meeting.y0) - kHalf + kOne - 1) >> 8);", "int((std::int64_t(meeting.y0) - kHalf - 1) >> 8);",
          "a side's lower edge takes over a row early where the shared vertex is between sample rows"),
    Fault("walker_tile_first_row", "tiles", "simd/span_walker.cpp",
          "row_ = int(std::clamp<std::int64_t>(setup.firstRow, y0, y1));",
          "row_ = int(std::clamp<std::int64_t>(setup.firstRow, y0 + 1, y1));",
          "a tile's first row never walked"),
    Fault("walker_tile_first_column", "tiles", "simd/span_walker.cpp",
          "xMin_(x0), xMax_(x1 - 1)", "xMin_(x0 + 1), xMax_(x1 - 1)",
          "a tile's first column never walked"),
    # Triangle set-up, tiles and binning, threads, shadow passes (the renderer's stage files).
    Fault("vertex_lighting_chunk_count", "threads", "simd/vertex_lighting.cpp",
          "in.count = int(chunk.vertexEnd - v0);", "in.count = int(chunk.vertexEnd - v0) - (v0 > 0);",
          "a later chunk's last vertex never lit (multi-thread Gouraud frames)"),
    Fault("tiles_bounds_first_row_only", "tiles", "simd/binning.h",
          "tile(py0), tile(py1) + 1}", "tile(py0), tile(py0) + 1}",
          "a triangle binned into its first row of tiles only"),
    Fault("tiles_bounds_reciprocal_low", "tiles", "simd/binning.h",
          "const std::uint64_t m = ((std::uint64_t(1) << 32) + std::uint64_t(tileSize) - 1) / std::uint64_t(tileSize);",
          "const std::uint64_t m = (std::uint64_t(1) << 32) / std::uint64_t(tileSize);",
          "the tile size's reciprocal rounded down: a box ending on a tile's first column binned a tile short"),
    # (Scenes beyond the loader's 2^14 pixels a side: only code builds them, so a unit test.)
    Fault("tiles_bounds_large_side", "tiles", "simd/binning.h",
          "return {int(px0) / tileSize, int(px1) / tileSize + 1, int(py0) / tileSize, int(py1) / tileSize + 1};",
          "return {int(px0) / tileSize, int(px1) / tileSize, int(py0) / tileSize, int(py1) / tileSize + 1};",
          "beyond 2^14 pixels a side, a triangle's last column of tiles left out",
          test="TileBounds.BeyondTheLoadersSidesAreDivided", binary="slr_tests_simd"),
    Fault("front_end_clipped_facing", "front end", "simd/front_end.cpp",
          "{{std::uint32_t(k), 0, 0}, clipped.source, clipped.backFacing, clipped.snappedInterpolation, true});",
          "{{std::uint32_t(k), 0, 0}, clipped.source, false, clipped.snappedInterpolation, true});",
          "a clipped triangle's pieces recorded front-facing whatever their facing"),
    Fault("front_end_corner_order", "front end", "simd/front_end.cpp",
          "std::array<std::uint32_t, 3>{v[0], v[2], v[1]} : v;", "std::array<std::uint32_t, 3>{v[0], v[1], v[2]} : v;",
          "front-facing triangles' corners not reordered to a positive area"),
    Fault("tiles_count_stride", "tiles", "simd/front_end.cpp",
          "++count[std::size_t(ty) * std::size_t(state.tilesX) + std::size_t(tx)];",
          "++count[std::size_t(ty) * std::size_t(state.tilesY) + std::size_t(tx)];",
          "tile counts indexed with the grid's height for its width"),
    Fault("tiles_one_triangle_is_empty", "tiles", "simd/tiles.cpp",
          "if (state.bins.start[bin] == state.bins.start[bin + 1]) {  // no triangle",
          "if (state.bins.start[bin] + 1 >= state.bins.start[bin + 1]) {  // no triangle",
          "a tile with one triangle drawn as the background"),
    Fault("tiles_origin_row_from_column", "tiles", "simd/tiles.cpp",
          "TileScratch& s) {\n    const int x0 = tileX * state.tileSize, y0 = tileY * state.tileSize;",
          "TileScratch& s) {\n    const int x0 = tileX * state.tileSize, y0 = tileX * state.tileSize;",
          "a tile's first row computed from its column"),
    Fault("tiles_local_span_end", "tiles", "simd/triangle_setup.cpp",
          "{span.y - y0, span.x0 - x0, span.x1 - x0,", "{span.y - y0, span.x0 - x0, span.x1 - y0,",
          "tile-local span ends measured from the tile's row origin"),
    Fault("tiles_resolve_stride", "tiles", "simd/tiles.cpp",
          "const std::size_t out = std::size_t(y0) * state.frame.stride + std::size_t(x0);",
          "const std::size_t out = std::size_t(y0) * std::size_t(state.scene.width) + std::size_t(x0);",
          "a tile resolved into the frame at the image width's stride, not the frame's"),
    Fault("tiles_empty_never_drawn", "tiles", "simd/tiles.cpp",
          "        drain(schedule.empty, schedule.next[workers].next);\n", "",
          "empty tiles never resolved to the background"),
    Fault("tiles_record_neighbour", "tiles", "simd/tiles.cpp",
          "kSetUpPrefetchDistance]);\n            const int n = state.triangleSpans(state, state.setUp.triangles[t].walk,",
          "kSetUpPrefetchDistance]);\n            const int n = state.triangleSpans(state, state.setUp.triangles[t - (t > 0)].walk,",
          "a binned triangle walked by the set-up record before its own"),
    Fault("tiles_depth_candidates_neighbour", "tiles", "simd/tiles.cpp",
          "const int n = state.triangleSpans(state, state.setUp.triangles[t].walk, x0, x1, y0, y1, s);\n        for (int si",
          "const int n = state.triangleSpans(state, state.setUp.triangles[t - (t > 0)].walk, x0, x1, y0, y1, s);\n        for (int si",
          "the depth-tie oracle's own depths walked from the record before the triangle's"),
    # (Memory, not pixels: no frame shows it, so its unit test.)
    Fault("huge_pages_rounded_down", "tiles", "simd/huge_pages.cpp",
          "return (bytes + kHugePage - 1) / kHugePage * kHugePage;",
          "return bytes / kHugePage * kHugePage;",
          "a large array's mapping rounded down to whole 2 MB pages (its end not mapped)",
          test="HugePages.LargeArraysStartOnTwoMegabyteBoundariesAndAreWritable", binary="slr_tests_simd"),
    Fault("facing_flat_normal_kept", "set-up", "simd/triangle_setup.cpp",
          "const double side = backFacing && FlipsBackFaces(state.scene.render) ? -1.0 : 1.0;",
          "const double side = backFacing && FlipsBackFaces(state.scene.render) ? 1.0 : 1.0;",
          "two_sided facing: a back face's flat normal not negated in the SIMD set-up"),
    Fault("facing_projected_normals_kept", "front end", "simd/triangle_setup.cpp",
          "const double normalWeight = backFacing && FlipsBackFaces(state.scene.render) ? -weight : weight;",
          "const double normalWeight = weight;",
          "two_sided facing: a back face's projected corners keep their normals (Phong)"),
    # The reference's shadow maps handed to the SIMD shadow geometry (the fuzzer's one world):
    # reordered into the kernel's light order (directional samples first).
    Fault("shared_maps_reference_order", "shadows", "simd/renderer.cpp",
          "if (samples[l].directional == (pass == 0)) ordered.push_back(&maps[l]);",
          "if (pass == 0) ordered.push_back(&maps[l]);",
          "the reference's shadow maps handed on in its own light order, not the kernel's"),
    Fault("facing_kernel_flips_per_sample", "set-up", "simd/renderer.cpp",
          "params.twoSided = FlipsPerSample(scene.render);", "params.twoSided = scene.render.twoSided;",
          "two_sided facing: the kernel still flips each sample's normal toward the viewer"),
    Fault("front_end_phong_normals", "front end", "simd/triangle_setup.cpp",
          "if (reads(kSlotNormal))", "if (reads(kSlotNormal + 3))",
          "the projected corners' set-up without their vertex normals (Phong)"),
    Fault("front_end_back_colour", "front end", "simd/triangle_setup.cpp",
          "backFacing && colours.back ? colours.back : colours.front;", "colours.front;",
          "two-sided Gouraud: back-facing triangles take the front colours"),
    Fault("setup_projected_unweighted", "set-up", "simd/triangle_setup.cpp",
          "values[k][kSlotPosition + c] = state.world.positions[i][c] * weight;",
          "values[k][kSlotPosition + c] = state.world.positions[i][c];",
          "the projected corners' positions not premultiplied by 1/w (perspective interpolation)"),
    Fault("setup_piece_depth_plane", "set-up", "simd/triangle_setup.cpp",
          "piece->dz2 = values[2][kSlotZ] - values[0][kSlotZ];", "piece->dz2 = values[2][kSlotZ] - values[1][kSlotZ];",
          "a scanned polygon's fan triangle given the wrong depth plane (its second difference)"),
    Fault("setup_slot_difference", "set-up", "simd/triangle_setup.cpp",
          "tc.d2[s] = float(values[2][s] - values[0][s]);", "tc.d2[s] = float(values[2][s] - values[1][s]);",
          "a slot's second difference taken from the wrong vertex"),
    Fault("setup_barycentric_step", "set-up", "simd/triangle_setup.cpp",
          "w.db2 = float(-w.ey1 * w.invArea);", "w.db2 = float(w.ey1 * w.invArea);",
          "the second barycentric's step with the wrong sign"),
    # Scanned polygons: the SIMD renderer's per-span constants.
    Fault("polygon_pieces_as_triangles", "set-up", "simd/tiles.cpp",
          "state.setUp.pieces[t].polygon != WorldGeometry::kNoPolygon) {\n"
          "                // A scanned polygon's piece",
          "state.setUp.pieces[t].polygon != WorldGeometry::kNoPolygon && false) {\n"
          "                // A scanned polygon's piece",
          "a scanned polygon's pieces drawn with their fan triangles' interpolation"),
    Fault("polygon_span_row", "set-up", "simd/triangle_setup.cpp",
          "const int frameX = span.x0 + x0, frameY = span.y + y0;",
          "const int frameX = span.x0 + x0, frameY = std::max(span.y + y0 - 1, rows.RowBegin());",
          "a polygon span takes the row above's start values and steps"),
    Fault("polygon_depth_step", "set-up", "simd/triangle_setup.cpp",
          "out.d1[kSlotZ] = float((w.ey2 * piece.dz1 - w.ey1 * piece.dz2) * w.invArea);",
          "out.d1[kSlotZ] = float((w.ey2 * piece.dz1 + w.ey1 * piece.dz2) * w.invArea);",
          "a polygon span's depth step per pixel of the wrong plane"),
    Fault("setup_span_start_centre", "set-up", "simd/triangle_setup.cpp",
          "const double dx = span.x0 + 0.5 - w.p0x", "const double dx = span.x0 - w.p0x",
          "span-start barycentrics at the pixel's corner, not its centre"),
    Fault("threads_chunk_split", "threads", "simd/thread_policy.cpp",
          "c.worldBegin = std::size_t(triangles * double(state.world.triangles.size()));",
          "c.worldBegin = std::size_t(triangles * double(state.world.triangles.size())) + 1;",
          "each front-end chunk of a multi-thread frame starts a triangle late"),
    Fault("front_end_chunk_end_early", "threads", "simd/front_end.cpp",
          "                AssembleTriangle(state, job, stage, part, counts, t);\n            chunk.localEnd = part.kept.size();",
          "                {}\n            chunk.localEnd = part.kept.size();\n            for (std::size_t t = chunk.worldBegin; t < chunk.worldEnd; ++t)\n                AssembleTriangle(state, job, stage, part, counts, t);",
          "a multi-thread frame's chunk ends where it began (its triangles never set up)"),
    Fault("front_end_counts_merge", "threads", "simd/front_end.cpp",
          "v.degenerate += p.degenerate, v.outside += p.outside;", "v.degenerate += p.degenerate;",
          "the vectorised front end's off-screen counts are not summed over its threads"),
    Fault("threads_scatter_end", "threads", "simd/front_end.cpp",
          "            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin);\n            for (std::size_t t = chunk.first; t < end; ++t) {\n                const auto& b = state.bins.bounds[t];\n                for (int ty = b[2]; ty < b[3]; ++ty)\n                    for (int tx = b[0]; tx < b[1]; ++tx)\n                        state.bins.tris",
          "            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin) - (chunk.first > 0);\n            for (std::size_t t = chunk.first; t < end; ++t) {\n                const auto& b = state.bins.bounds[t];\n                for (int ty = b[2]; ty < b[3]; ++ty)\n                    for (int tx = b[0]; tx < b[1]; ++tx)\n                        state.bins.tris",
          "a later chunk's last triangle never scattered into its bins"),
    Fault("volume_near_cap_behind", "shadows", "simd/shadow_passes.cpp",
          "behind = !tri.backFacing;", "behind = true;",
          "a closed mesh's near cap counted behind its own surface even seen from inside the volume"),
    Fault("volume_depth_compare", "shadows", "simd/shadow_passes.cpp",
          "behind = a0 + b1 * d1 + b2 * d2 >= s.z[idx];", "behind = a0 + b1 * d1 + b2 * d2 <= s.z[idx];",
          "volume faces in front of the surface counted (z-pass: wrong with the camera inside a volume)"),
    Fault("volume_depth_compare_loosened", "shadows", "simd/shadow_passes.cpp",
          "behind = a0 + b1 * d1 + b2 * d2 >= s.z[idx];",
          "behind = a0 + b1 * d1 + b2 * d2 >= s.z[idx] * (1.0f - 4 * 0x1p-24f);",
          "the volume's depth compare loosened by 4 ulps: faces just in front of the surface count as behind"),
    Fault("projected_light_plane", "shadows", "simd/shadow_passes.cpp",
          "TilePlane<float>& vis = s.vis[std::size_t(plane) * lights + l];",
          "TilePlane<float>& vis = s.vis[std::size_t(plane) * lights];",
          "every light's projected shadows drawn into the first light's mask"),
    # Shadow geometry (simd/shadows.cpp).
    Fault("volume_light_inside_mesh", "shadows", "simd/shadows.cpp",
          " && !aroundLight[std::size_t(tri.object)];", ";",
          "a closed mesh around the light keeps its (empty) silhouette volume"),
    Fault("volume_solid_angle_halved", "shadows", "simd/shadows.cpp",
          "return 2 * std::atan2(numerator, denominator);", "return std::atan2(numerator, denominator);",
          "the solid angle halved: a light inside a closed mesh is taken for one outside it"),
    Fault("volume_short_reach", "shadows", "simd/shadows.cpp",
          "reach = 2 * farthest / std::max(cMin, kMinCapCosine);", "reach = 0.5 * farthest;",
          "far caps that fall short of the scene"),
    Fault("volume_silhouette_vertex", "shadows", "simd/shadows.cpp",
          "l.position - world.positions[other.v[0]];", "l.position - world.positions[tri.v[0]];",
          "a neighbour's facing tested from the other triangle's vertex"),
    # The thread pool.
    Fault("pool_steal_front", "threads", "simd/worker_pool.cpp",
          "item = lists[w][front ? first : last - 1];", "item = lists[w][front ? first : first];",
          "a stolen item taken from the front of the list its end was taken from"),
    Fault("pool_caller_returns_early", "threads", "simd/worker_pool.cpp",
          "    wait([&] { return (state_.load(std::memory_order_acquire) & kInsideMask) == 0; });\n", "",
          "the caller returns from a job while a helper is still inside it"),
    Fault("pool_joins_closed_job", "threads", "simd/worker_pool.cpp",
          "while ((s & kOpen) && std::uint32_t(s >> 32) == seen)", "while (std::uint32_t(s >> 32) == seen)",
          "a helper joins a job the caller has closed (and may have finished)"),
    # The fuzzer's own oracles: a lenient oracle passes every correct renderer, so it is the
    # oracle's test (a planted renderer fault it must name) that has to fail.
    Fault("oracle_depth_outcomes_lenient", "oracle", "oracle/frame_checks.cpp",
          "        if (img.triangle[p] != expected) {", "        if (false) {",
          "the kernel-depth decision of ambiguous pixels accepts any winner",
          test="Faults/FuzzFindsPlantedFault.AndReducesIt/DepthTieToLater"),
    Fault("oracle_rgba8_lenient", "oracle", "harness/fuzz/check_case.cpp",
          "if (FuzzFailure f = CheckDisplayFrame(scene, img, display.ToImage(), name); f.Failed()) return f;",
          "(void)CheckDisplayFrame;",
          "the RGBA8 display frame never compared with the float frame",
          test="Faults/FuzzFindsPlantedFault.AndReducesIt/TruncatingResolve"),
    # The shared shadow map: both renderers look up the same map, so no renderer difference
    # shows a fault in making it; the acne test against exact shadows does.
    Fault("map_slope_bias_sign", "shadows", "reference/shadows.cpp",
          "texel = std::min(texel, float(d + offset));", "texel = std::min(texel, float(d - offset));",
          "the slope bias moves stored depths towards the light (more acne, not less)",
          test="ShadowMapAcne.TheDefaultSlopeBiasLeavesAPlainSceneClean", binary="slr_tests_reference"),
    # The reference's segment queries: the textbook's test and the cross-check's ambiguity.
    Fault("bvh_skips_right_child", "shadows", "reference/shadows.cpp",
          "            stack.push_back(node.right);\n            continue;\n        }\n        for (std::uint32_t k = node.first; k < node.first + node.count; ++k)\n            if (tris_[k] != exclude",
          "            continue;\n        }\n        for (std::uint32_t k = node.first; k < node.first + node.count; ++k)\n            if (tris_[k] != exclude",
          "the segment test's tree walk never visits a node's second child",
          test="TriangleBvh.AgreesWithTestingEveryTriangle", binary="slr_tests_reference"),
    Fault("segment_near_miss_ignored", "shadows", "reference/shadows.cpp",
          "if (d <= tolerance) nearMiss = true;", "if (d < 0) nearMiss = true;",
          "a segment passing within the tolerance of an edge it misses is called certain",
          test="TriangleBvh.AnAnswerWithinTheToleranceOfAnEdgeIsAmbiguous", binary="slr_tests_reference"),
    # neon64's own arithmetic (lanes.h: what xsimd 8.1 does not give AArch64). Only an AArch64
    # build has it: scripts/test-aarch64.sh's build, run with --arch neon64 and --emulator.
    Fault("neon_rsqrt_estimate_only", "kernel", "simd/kernel/lanes.h",
          "            y = e * F(vrsqrtsq_f32(x * e, e));", "            y = e;",
          "neon64's reciprocal square root keeps frsqrte's 2^-8 estimate, without its frsqrts step",
          target="neon64"),
    Fault("neon_division_estimate", "kernel", "simd/kernel/lanes.h",
          "            return F(vdivq_f32(a, b));", "            return a / b;",
          "neon64 divides by xsimd 8.1's reciprocal estimate and Newton steps (2.85u)", target="neon64",
          # The frames' budget has room for it (3000 fuzz cases pass): the operation's own test.
          test="Targets/KernelArithmetic.DivisionIsCorrectlyRounded/neon64", binary="slr_tests_simd"),
    Fault("neon_to_int_saturates", "kernel", "simd/kernel/lanes.h",
          "            return xsimd::select(xsimd::bool_cast(inRange), I(vcvtq_s32_f32(x)), I(INT32_MIN));",
          "            return (void)inRange, I(vcvtq_s32_f32(x));",
          "neon64's float-to-int saturates and maps NaN to 0 (x86 gives INT_MIN)", target="neon64",
          # Only a lookup with w near 0 meets it (3000 fuzz cases pass): the operation's own test.
          test="Targets/KernelArithmetic.FloorAndTruncationAgreeWithX86AtTheEdges/neon64", binary="slr_tests_simd"),
    # The budget's own arithmetic: a bound a little too tight or loose passes every frame
    # comparison for a while; the steps' hand-computed bounds see it at once.
    Fault("budget_rv_roundoffs", "oracle", "oracle/error_budget.cpp",
          "baseErr = 2 * nlErr + 2 * nvErr + (lErr + vErr + 4 * u) + 9 * u;",
          "baseErr = 2 * nlErr + 2 * nvErr + (lErr + vErr + 4 * u) + 8 * u;",
          "step 5's R.V bound forgets one rounding",
          test="ErrorBudget.LitHeadOnPhongMatchesTheHandDerivation", binary="slr_tests_oracle"),
    Fault("budget_shadow_slant_of_the_normal", "oracle", "oracle/error_budget.cpp",
          "std::abs(glm::dot(source.faceNormal, v)), 1e-3)", "std::abs(glm::dot(n, v)), 1e-3)",
          "step 13's shadow tolerance divided by the interpolated normal's slant, not the face's (seed 53)",
          test="ErrorBudget.AnEdgeOnSliversShadowToleranceIsItsFacesNotItsNormals", binary="slr_tests_oracle"),
    Fault("budget_grazing_light_dropped", "oracle", "oracle/error_budget.cpp",
          "if (ip > 0 && (kd > 0 || ks > 0)) out.ambiguous = true;", "if (ip < 0) out.ambiguous = true;",
          "step 9 stops counting a grazing light's samples as ambiguous",
          test="ErrorBudget.AGrazingLightAllowsItsWholeTermAndIsAmbiguous", binary="slr_tests_oracle"),
    Fault("reducer_compacts_blindly", "harness", "harness/fuzz/reduce.cpp",
          "if (stillFails(compact)) cur = std::move(compact);", "cur = std::move(compact);",
          "the reducer drops unused vertices even when the case then passes (the repro on disk passes)",
          test="Faults/FuzzFindsPlantedFault.AndReducesIt/GouraudVertexLaneMask"),
    Fault("pov_map_slope_allowance", "harness", "harness/povray/pov_shadows.cpp",
          "settings.bias + slopeOffset + step + r", "settings.bias + 0 * slopeOffset + step + r",
          "the POV-Ray shadow rule forgets the slope bias in its peter-panning allowance",
          test="ShadowMasks.PeterPanningOfTheSlopeBiasIsExplained", binary="slr_tests_harness"),
    # The harness's own paths that no renderer fault reaches: the campaign's threads, the merge
    # of shards, the report's data, the loader's error places. Each names the test that sees it.
    Fault("jobs_stats_lose_covered", "harness", "oracle/verdict.cpp",
          "cases += o.cases, failures += o.failures, covered += o.covered;",
          "cases += o.cases, failures += o.failures;",
          "--jobs: the checking threads' covered-sample counts lost when added up",
          test="Merge.TheCampaignCountsWhatItsCasesCount",
          binary="slr_tests_harness"),
    Fault("jobs_claim_skips_cases", "harness", "harness/fuzz/run.cpp",
          "        ++claimed;", "        claimed += 2;",
          "--jobs: the shard's case counter skips every other case",
          test="Merge.FourFuzzShardsEqualTheCampaignRunWhole", binary="slr_tests_harness"),
    Fault("gl_tie_across_a_shared_edge", "harness", "harness/gl/gl_raster.cpp",
          "if (d[0] * e[1] == d[1] * e[0] && d[0] * e[0] + d[1] * e[1] < 0) return false;",
          "if (d[0] * e[1] == d[1] * e[0] && d[0] * e[0] + d[1] * e[1] < 0 && false) return false;",
          "the GL leg excuses a depth tie between neighbours across an edge, where the fill rule decides",
          test="GlRaster.TheOtherRuleForHorizontalEdgesDiffersAtTheirSamples", binary="slr_tests_harness"),
    Fault("merge_largest_repro", "harness", "harness/campaign/merge.cpp",
          "        if (ka != kb) return ka < kb;", "        if (ka != kb) return ka > kb;",
          "merge keeps the largest reduced repro of a signature",
          test="Merge.KeepsTheSmallestReproOfASignatureAndAddsItsCases", binary="slr_tests_harness"),
    Fault("merge_incomplete_unlisted", "harness", "harness/campaign/merge.cpp",
          "        if (!s.complete) incomplete.push_back(s.index);", "",
          "merge does not list the shards that stopped early",
          test="Merge.MissingStoppedAndCrashedShardsAreListed", binary="slr_tests_harness"),
    Fault("report_half_truncates", "harness", "harness/report/report_data.cpp",
          "return sign | std::uint16_t(half + (rest > 0x1000 || (rest == 0x1000 && (half & 1))));",
          "return sign | std::uint16_t(half + 0 * rest);",
          "the readout's half floats truncate instead of rounding to nearest even",
          test="ReportData.HalfFloatsAsIeeeBinary16", binary="slr_tests_harness"),
    Fault("report_bound_code_truncates", "harness", "harness/report/report_data.cpp",
          "return std::uint16_t(kept + (rest > mid || (rest == mid && (kept & 1))));",
          "return std::uint16_t(kept + 0 * rest * mid);",
          "the report's bounds truncated to their stored bits instead of rounded",
          test="ReportData.BFloat16AndBoundCodes", binary="slr_tests_harness"),
    Fault("report_filter_channel_residual", "harness", "harness/report/report_data.cpp",
          "const std::uint32_t r = predict && k >= n ? (spatial[k] - spatial[k - n]) & mask : spatial[k];",
          "const std::uint32_t r = spatial[k];",
          "the pixel data's filter leaves out the channel before's residual that its inverse adds back",
          test="ReportData.PlanarFilterUndone", binary="slr_tests_harness"),
    Fault("report_ratio_against_stored_bound", "harness", "harness/report/report_data.cpp",
          "const double q = delta / exactBound * kRatioScale;",
          "const double q = delta / bound[k] * kRatioScale;",
          "the readout's error/bound taken against the rounded bound it stores, not the comparison's",
          test="ReportData.PixelScriptReadBack", binary="slr_tests_harness"),
    Fault("loader_overflow_column", "harness", "harness/io/scene_fields.cpp",
          "const std::size_t column = lineStart == std::string::npos ? end : end - lineStart - 1;",
          "const std::size_t column = lineStart == std::string::npos ? end : end - lineStart;",
          "a number out of range placed one column off",
          test="SceneText.NonFiniteNumbersAreRejected", binary="slr_tests_harness"),
    # The stage both renderers share: only the independent projection (and POV-Ray) see these.
    Fault("clip_crossing_from_outside", "shared stage", "core/clip.h",
          "lerp(a, b, da / (da - db))", "lerp(a, b, db / (db - da))",
          "the one clipper places a crossing from the wrong end of its edge (near plane, guard band, "
          "projected shadow polygons)"),
    Fault("shared_camera_aspect", "shared stage", "core/camera.cpp",
          "const double aspect = double(width) / double(height);",
          "const double aspect = double(height) / double(width);",
          "the camera's aspect ratio inverted"),
    Fault("shared_near_plane", "shared stage", "core/camera.cpp",
          "aspect, camera.nearPlane,", "aspect, 2 * camera.nearPlane,",
          "the projection's near plane twice the scene's"),
    Fault("normals_area_mode_unweighted", "shared stage", "core/geometry.cpp",
          "const Vec3 contribution = areaWeighted ? 0.5 * glm::cross(b - a, c - a) : unit;",
          "const Vec3 contribution = unit;",
          "normals: \"area\" averages its triangles' unit normals, unweighted (only the normals oracle sees it)"),
    Fault("normals_polygon_as_its_fan", "shared stage", "core/geometry.cpp",
          "std::fill_n(inPolygon.begin() + p.firstTriangle, p.v.size() - 2, 1);", "continue;",
          "normals: a polygon counted as its fan's triangles, not as one face"),
    Fault("shared_world_translation", "shared stage", "core/geometry.cpp",
          "worldMesh.positions.push_back(Vec3(m * Vec4(p, 1.0)));",
          "worldMesh.positions.push_back(Vec3(m * Vec4(p, 0.0)));",
          "object transforms lose their translation"),
    Fault("shared_fill_rule_bottom_edges", "shared stage", "core/fill_rule.h",
          "return (dy == 0 && dx > 0) || dy < 0;", "return (dy == 0 && dx < 0) || dy < 0;",
          "the fill rule's horizontal edges: bottom edges own their samples, not top edges (both renderers)",
          gl=True),
    Fault("facing_back_normals_kept", "shared stage", "core/vertex_stage.cpp",
          "        if (back && colours.negateBackNormals)\n", "        if (false)\n",
          "two_sided facing: the shared stage leaves back faces' normals as they are (both renderers)"),
    Fault("shared_half_pixel", "shared stage", "core/vertex_stage.cpp",
          "s.sx = (xNdc * 0.5 + 0.5) * camera.width;", "s.sx = (xNdc * 0.5 + 0.5) * camera.width + 0.5;",
          "screen x half a pixel off"),
    Fault("polygon_rows_x_not_stepped", "shared stage", "core/polygon_scan.cpp",
          "                x += dx;\n", "                x += 0 * dx;\n",
          "the edge walk never steps its crossing's x from row to row (only the rows' oracle sees it)"),
    Fault("polygon_rows_value_step", "shared stage", "core/polygon_scan.cpp",
          "dValue[std::size_t(k)] = (i2[k] - i1[k]) / (y2 - y1);",
          "dValue[std::size_t(k)] = (i2[k] - i1[k]) / (y2 - y1 + 1.0 / 256);",
          "the edge walk's value step per row a little short"),
    Fault("polygon_rows_left_right", "shared stage", "core/polygon_scan.cpp",
          "        if (row[0] > row[1]) {", "        if (false) {",
          "the edge walk does not put the left crossing first"),
    Fault("polygon_convexity_lenient", "shared stage", "core/polygon_scan.cpp",
          "if (Sign(cross) == -sign) return ScreenPolygon::Fate::kNotConvex;",
          "if (Sign(cross) == -sign && false) return ScreenPolygon::Fate::kNotConvex;",
          "an outline bent by snapping is scanned as if convex",
          test="ScannedPolygon.FansAreDrawnWhereTheScanDoesNotApplyAndCounted", binary="slr_tests_reference"),
    Fault("shared_snap_truncates", "shared stage", "core/vertex_stage.cpp",
          "std::nearbyint(pixels * double(kSubpixelScale))", "std::trunc(pixels * double(kSubpixelScale))",
          "snapping truncates instead of rounding"),
    Fault("shared_longest_edge", "shared stage", "core/vertex_stage.h",
          "std::sqrt(ab > bc ? (ab > ca ? ab : ca) : (bc > ca ? bc : ca))",
          "std::sqrt(ab > bc ? (ab > ca ? ab : ab) : (bc > ca ? bc : bc))",
          "the exact-or-snapped choice ignores the third edge's length"),
    Fault("shared_cull_front", "shared stage", "core/vertex_stage.h",
          "if (cull == Cull::kBack && verdict.backFacing) {", "if (cull == Cull::kBack && !verdict.backFacing) {",
          "back-face culling removes the front faces"),
    Fault("shared_count_outside", "shared stage", "core/vertex_stage.h",
          "            ++stats.outside;\n            return false;", "            ++stats.degenerate;\n            return false;",
          "a triangle off screen or beyond the far plane counted as degenerate (both renderers share the count)"),
    Fault("shared_view_depth", "shared stage", "core/vertex_stage.cpp",
          "v.viewDepth = glm::dot(p - camera.eye, camera.forward);", "v.viewDepth = glm::dot(p, camera.forward);",
          "view depth measured from the origin, not the eye"),
    # A budget shrunk by one term of a declared error: slr's own kernels never spend it, the
    # perturbed kernels at 6144u do (tests/kernel_abi/perturbed_kernel_library.cpp).
    Fault("budget_division_dropped_perspective", "oracle", "oracle/error_budget.cpp",
          "(arithmetic_.divisionError + 1) * u);", "2 * u);",
          "step 3's perspective division taken as correctly rounded whatever the kernel declares",
          test="PerturbedKernel.AtALargeDeclaredDivisionErrorNearlyReachesItsBudget", binary="slr_tests_kernel_abi"),
    Fault("budget_division_dropped_attenuation", "oracle", "oracle/error_budget.cpp",
          "+ arithmetic.divisionError * u * att;", "+ u * att;",
          "step 7's attenuation 1/(r + l) taken as correctly rounded whatever the kernel declares",
          test="PerturbedKernel.AtALargeDeclaredDivisionErrorNearlyReachesItsBudget", binary="slr_tests_kernel_abi"),
    Fault("budget_inv_sqrt_dropped", "oracle", "oracle/error_budget.h",
          "return std::ceil(invSqrtError + 2.5);", "return std::ceil(9 + 2.5);",
          "step 4's unit vectors at slr's own 1/sqrt error whatever the kernel declares",
          test="PerturbedKernel.AtALargeDeclaredInverseSquareRootErrorNearlyReachesItsBudget",
          binary="slr_tests_kernel_abi"),
    Fault("budget_blinn_half_vector_fixed", "oracle", "oracle/error_budget.cpp",
          "(arithmetic.invSqrtError + 6) * u", "15 * u",
          "step 5's half vector normalised at slr's own 1/sqrt error (the budget before issue 36)",
          test="PerturbedKernel.AtALargeDeclaredInverseSquareRootErrorNearlyReachesItsBudget",
          binary="slr_tests_kernel_abi"),
    Fault("budget_highlight_cap_fixed", "oracle", "oracle/error_budget.cpp",
          "const double specCap = std::pow(baseMax, material.n) * (1 + arithmetic.PowRelative(1, float(material.n)));",
          "const double specCap = baseMax > 0 ? 1.1 : 1.1;",
          "step 6's highlight capped at 1.1 whatever the unit vectors' error (the budget before issue 36)",
          test="PerturbedKernel.AtALargeDeclaredInverseSquareRootErrorNearlyReachesItsBudget",
          binary="slr_tests_kernel_abi"),
    # Gouraud with shadows (issue 36): each light's term interpolated apart and shadowed.
    Fault("gouraud_kernel_shadow_ignored", "kernel", "simd/kernel/shade.h",
          "r = L::Fma(visible, interpolated(c, 0), r);", "r = r + interpolated(c, 0);",
          "Gouraud's red light terms ignore their light's visibility"),
    Fault("gouraud_kernel_term_d2_dropped", "kernel", "simd/kernel/shade.h",
          "const B v = L::Fma(b1, B(c[3 + k]), L::Fma(b2, B(c[6 + k]), B(c[k])));",
          "const B v = L::Fma(b1, B(c[3 + k]), B(c[k]));",
          "a light term's change toward vertex 2 left out of its interpolation"),
    Fault("gouraud_kernel_map_position", "kernel", "simd/kernel/shade.h",
          "p = {position(kSlotPosition), position(kSlotPosition + 1), position(kSlotPosition + 2)};",
          "p = {position(kSlotPosition), position(kSlotPosition + 1), position(kSlotPosition + 1)};",
          "Gouraud's shadow-map lookup at a position whose z is its y"),
    Fault("gouraud_vertex_terms_one_light", "set-up", "simd/vertex_lighting.cpp",
          "alone.lights.x = all.x + l, alone.lights.y = all.y + l, alone.lights.z = all.z + l;",
          "alone.lights.x = all.x, alone.lights.y = all.y, alone.lights.z = all.z;",
          "every light's vertex term lit from the first light's direction or position"),
    Fault("gouraud_setup_back_terms", "set-up", "simd/triangle_setup.cpp",
          "const bool back = backFacing && state.scene.render.twoSided;", "const bool back = false;",
          "a back-facing triangle's light terms taken from its front-lit vertices"),
    Fault("gouraud_setup_clipped_terms", "set-up", "simd/triangle_setup.cpp",
          "const ScreenGeometry& g = part.lightClipped[l];", "const ScreenGeometry& g = part.clipped;",
          "a clipped triangle's light terms are its ambient colours"),
    Fault("gouraud_setup_polygon_term_step", "set-up", "simd/triangle_setup.cpp",
          "o[3 + c] = float(step[c])", "o[3 + c] = 0.0f",
          "a scanned polygon's light terms do not change along its spans"),
    Fault("gouraud_budget_slot_error_dropped", "oracle", "oracle/gouraud_budget.cpp",
          "const double err = vertexBound[c] + SlotError(tm, m[c], a[c], q) + visRounding * std::abs(a[c]);",
          "const double err = vertexBound[c] + 0 * m[c] + visRounding * std::abs(a[c]);",
          "the budget of a light term leaves out its interpolation's rounding (step 10b)",
          test="PerturbedKernel.AtALargeDeclaredDivisionErrorNearlyReachesItsBudget", binary="slr_tests_kernel_abi"),
    Fault("gouraud_reference_shadow_ignored", "reference", "reference/renderer.cpp",
          "for (std::size_t l = 0; l < vis.size(); ++l) colour += vis[l] * lightColours[l];",
          "for (std::size_t l = 0; l < vis.size(); ++l) colour += lightColours[l];",
          "the reference's Gouraud ignores the visibility it computed"),
    Fault("gouraud_reference_polygon_term_step", "reference", "reference/renderer.cpp",
          "span.lightStep[l][c] = step[std::size_t(c)];", "span.lightStep[l][c] = 0;",
          "the reference's scanned polygons keep each light term's span start across the span"),
]

# The CI smoke: one fault each of the classes the fuzzer could not see before issue 15, in files
# that rebuild quickly.
SMOKE = ["tiles_origin_row_from_column", "volume_near_cap_behind", "shared_half_pixel", "shared_fill_rule_bottom_edges"]


def check_applies(src, faults):
    problems = []
    for f in faults:
        with open(os.path.join(src, f.path)) as fh:
            n = fh.read().count(f.find)
        if n != 1:
            problems.append(f"{f.id}: {f.path} holds its text {n} times (must be once): update the catalogue")
    return problems


def run(cmd, log, cwd=None, timeout=None):
    with open(log, "w") as out:
        return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, timeout=timeout).returncode


def copy_tree(dest):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split("\n")
    for rel in files:
        if not rel or rel.startswith(("build", "out/")):
            continue
        src = os.path.join(ROOT, rel)
        if not os.path.isfile(src):
            continue
        target = os.path.join(dest, rel)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        if not os.path.exists(target) or open(src, "rb").read() != open(target, "rb").read():
            shutil.copy2(src, target)


def markdown_table(faults, score_path):
    """The catalogue as a Markdown table (docs/fuzzing.md holds it between its markers), with a
    run's verdicts (score.json) where given."""
    verdicts = {}
    if score_path:
        with open(score_path) as fh:
            for r in json.load(fh)["results"]:
                found = f" after {r['first_case'] + 1} cases" if r.get("first_case") is not None else ""
                verdicts[r["id"]] = r["verdict"] + found
    cells = lambda row: "| " + " | ".join(c.replace("|", "\\|") for c in row) + " |"
    header = ["fault", "stage", "file", "what it breaks", "caught by"] + (["verdict"] if score_path else [])
    lines = [cells(header), "|" + "---|" * len(header)]
    for f in faults:
        by = f"`{f.test}`" if f.test else ("`slr fuzz --gl`" if f.gl else "`slr fuzz`")
        if f.target:
            by += f" on {f.target}"
        row = [f"`{f.id}`", f.stage, f"`{f.path}`", f.what, by]
        if score_path:
            row.append(verdicts.get(f.id, "not run"))
        lines.append(cells(row))
    return "\n".join(lines)



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated fault ids (default: all)")
    ap.add_argument("--cases", type=int, default=10000, help="fuzz cases per fault, at most (default 10000)")
    ap.add_argument("--seed", type=int, default=1, help="fuzz seed (default 1)")
    ap.add_argument("--arch", default="", help="one SIMD target for the fuzz runs (default: all this CPU runs)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "mutants"), help="work folder (default out/mutants)")
    ap.add_argument("--in-place", action="store_true", help="mutate this checkout (restored after each fault)")
    ap.add_argument("--build-dir", help="with --in-place: the configured build folder to rebuild (e.g. build)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--emulator", default="",
                    help="a command that runs the build's binaries, e.g. 'qemu-aarch64 -L /usr/aarch64-linux-gnu'")
    ap.add_argument("--no-gl", action="store_true",
                    help="fuzz the GL leg's faults without --gl (to see that no other oracle catches them)")
    ap.add_argument("--list", action="store_true", help="print the catalogue and exit")
    ap.add_argument("--check", action="store_true", help="only check that every fault applies to the code")
    ap.add_argument("--table", nargs="?", const="", metavar="SCORE",
                    help="print the catalogue as docs/fuzzing.md's Markdown table, with a run's verdicts from "
                         "its score.json if given, and exit")
    args = ap.parse_args()

    faults = CATALOGUE
    if args.only:
        wanted = args.only.split(",") if args.only != "smoke" else SMOKE
        unknown = [w for w in wanted if w not in {f.id for f in CATALOGUE}]
        if unknown:
            print(f"mutation_score: unknown fault id(s): {', '.join(unknown)} (see --list)", file=sys.stderr)
            return 2
        faults = [f for f in CATALOGUE if f.id in wanted]
    if args.table is not None:
        print(markdown_table(faults, args.table))
        return 0
    if args.list:
        for f in faults:
            print(f"{f.id:32} {f.stage:13} {f.path:28} {f.what}")
        return 0
    problems = check_applies(ROOT, faults)
    if problems:
        for p in problems:
            print(f"mutation_score: {p}", file=sys.stderr)
        return 2
    if args.check:
        print(f"mutation_score: all {len(faults)} faults apply to the code")
        return 0

    os.makedirs(args.out, exist_ok=True)
    leftover = os.path.join(args.out, "restore.json")
    if os.path.exists(leftover):  # an earlier run was killed with a fault planted
        with open(leftover) as fh:
            for path, text in json.load(fh).items():
                print(f"mutation_score: restoring {path}, left mutated by an earlier run", file=sys.stderr)
                with open(path, "w") as out:
                    out.write(text)
        os.remove(leftover)
    if args.in_place:
        if not args.build_dir:
            print("mutation_score: --in-place needs --build-dir (a configured build folder)", file=sys.stderr)
            return 2
        src, build = ROOT, os.path.abspath(args.build_dir)
    else:
        src, build = os.path.join(args.out, "src"), os.path.join(args.out, "build")
        print(f"mutation_score: copying the working tree to {src} and building it (first time: minutes)", flush=True)
        copy_tree(src)
        if run(["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DSLR_BUILD_TESTS=OFF",
                "-DSLR_BUILD_BENCHMARKS=OFF"], os.path.join(args.out, "configure.log")) != 0:
            print(f"mutation_score: configuring failed: {args.out}/configure.log", file=sys.stderr)
            return 2
    emulator = args.emulator.split()
    left_out = [f for f in faults if f.target and f.target != args.arch]
    for f in left_out:
        print(f"mutation_score: {f.id} left out: a fault of the {f.target} target's own arithmetic "
              f"(an AArch64 build, --arch {f.target})", file=sys.stderr)
    faults = [f for f in faults if f not in left_out]
    slr = os.path.join(build, "harness", "slr")
    build_cmd = ["cmake", "--build", build, "--target", "slr", "-j", str(args.jobs)]
    def test_build_cmd(binary):
        return ["cmake", "--build", build, "--target", binary, "-j", str(args.jobs)]
    tests_mutated = set()
    if run(build_cmd, os.path.join(args.out, "build-clean.log")) != 0:
        print(f"mutation_score: the unmutated build failed: {args.out}/build-clean.log", file=sys.stderr)
        return 2

    # Restores the mutated file however the run ends; a journal beside the work folder restores
    # it at the next start even after a kill that no handler sees.
    current = {}
    journal = os.path.join(args.out, "restore.json")

    def restore():
        for path, text in list(current.items()):
            with open(path, "w") as fh:
                fh.write(text)
            del current[path]
        if os.path.exists(journal):
            os.remove(journal)

    def on_signal(signum, _):
        restore()
        sys.exit(128 + signum)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    results = []
    try:
        for n, f in enumerate(faults, 1):
            path = os.path.join(src, f.path)
            with open(path) as fh:
                original = fh.read()
            current[path] = original
            with open(journal, "w") as fh:
                json.dump(current, fh)
            with open(path, "w") as fh:
                fh.write(original.replace(f.find, f.replace, 1))
            t0 = time.time()
            log = os.path.join(args.out, f"{f.id}.build.log")
            print(f"[{n}/{len(faults)}] {f.id}: building ...", end="", flush=True)
            built = run(build_cmd, log) == 0
            build_s = time.time() - t0
            row = {"id": f.id, "stage": f.stage, "what": f.what, "build_s": round(build_s)}
            if built and f.test:
                built = run(test_build_cmd(f.binary), log) == 0
            if not built:
                row.update(caught=False, verdict=f"does not compile ({log})")
            elif f.test:
                print(" built; its test ...", end="", flush=True)
                t1 = time.time()
                code = subprocess.run(emulator + [os.path.join(build, "tests", f.binary), f"--gtest_filter={f.test}"],
                                      capture_output=True, text=True,
                                      timeout=3600).returncode
                row["fuzz_s"] = round(time.time() - t1, 1)
                tests_mutated.add(f.binary)
                if code != 0:
                    row.update(caught=True, signature=f"{f.test} failed", first_case=None, reduced_triangles=None,
                               reduced_lights=None, verdict="caught by its test")
                else:
                    row.update(caught=False, verdict=f"SURVIVED: {f.test} passed")
            else:
                out_dir = os.path.join(args.out, f.id)
                shutil.rmtree(out_dir, ignore_errors=True)
                cmd = emulator + [slr, "fuzz", "--seed", str(args.seed), "--cases", str(args.cases), "--out", out_dir,
                       "--stop-after", "1"] + (["--arch", args.arch] if args.arch else []) + \
                    (["--gl"] if f.gl and not args.no_gl else [])
                print(f" {build_s:.0f} s; fuzzing ...", end="", flush=True)
                t1 = time.time()
                try:
                    code = subprocess.run(cmd, capture_output=True, text=True, timeout=3600).returncode
                except subprocess.TimeoutExpired:
                    code = -1
                row["fuzz_s"] = round(time.time() - t1, 1)
                summary = {}
                try:  # the campaign's own summary (slr fuzz writes OUT/summary.json)
                    with open(os.path.join(out_dir, "summary.json")) as fh:
                        summary = json.load(fh)
                except (OSError, ValueError):
                    pass
                row["cases_run"] = summary.get("cases")
                failures = summary.get("failures", {})
                if failures:
                    signature, f = min(failures.items(), key=lambda kv: kv[1]["first_case"])
                    row.update(caught=True, signature=signature, first_case=f["first_case"],
                               reduced_triangles=f.get("reduced_triangles"), reduced_lights=f.get("reduced_lights"),
                               case_dir=f["first_case_dir"], verdict="caught")
                elif code < 0 and os.path.exists(os.path.join(out_dir, "crashed-case.txt")):
                    # Killed by the fault (memory corrupted, a misaligned store): the case is on
                    # disk, but the reducer runs in the process, so it is not reduced.
                    with open(os.path.join(out_dir, "crashed-case.txt")) as fh:
                        record = fh.read()
                    case = re.search(r"case (\d+) of seed", record)
                    if case:
                        row.update(caught=True, signature=record.splitlines()[0], verdict="crashed; case recorded",
                                   first_case=int(case.group(1)), reduced_triangles=None, reduced_lights=None,
                                   case_dir=out_dir)
                    else:  # a crash nobody can replay is not a catch
                        row.update(caught=False, verdict="crashed without recording its case")
                elif code < 0 or code > 1 or not summary.get("complete"):
                    row.update(caught=False, verdict=f"fuzzer crashed or timed out (exit {code})")
                else:
                    row.update(caught=False, verdict=f"SURVIVED {args.cases} cases")
            restore()
            results.append(row)
            print(f" {row['verdict']}" + (f" after {row['first_case'] + 1} cases: '{row['signature']}', "
                                          f"{row['reduced_triangles']} triangle(s), {row['reduced_lights']} light(s)"
                                          if row.get("caught") and row.get("first_case") is not None else ""),
                  flush=True)
    finally:
        restore()
        print("mutation_score: rebuilding the unmutated slr ...", flush=True)
        run(build_cmd, os.path.join(args.out, "build-restore.log"))
        for binary in sorted(tests_mutated):
            run(test_build_cmd(binary), os.path.join(args.out, f"build-restore-{binary}.log"))

    with open(os.path.join(args.out, "score.json"), "w") as fh:
        json.dump({"seed": args.seed, "cases": args.cases, "results": results}, fh, indent=1)
    print()
    print("| fault | stage | caught | first failing case | failure | reduced to |")
    print("|---|---|---|---|---|---|")
    for r in results:
        if r.get("caught") and r.get("verdict") == "caught by its test":
            print(f"| {r['id']} | {r['stage']} | yes (its test) | - | {r['signature']} | - |")
        elif r.get("caught") and r["reduced_triangles"] is None:
            print(f"| {r['id']} | {r['stage']} | yes (crash) | {r['first_case'] + 1} | {r['signature']} | "
                  f"not reduced (the process died) |")
        elif r.get("caught"):
            print(f"| {r['id']} | {r['stage']} | yes | {r['first_case'] + 1} | {r['signature']} | "
                  f"{r['reduced_triangles']} tri, {r['reduced_lights']} light |")
        else:
            print(f"| {r['id']} | {r['stage']} | **no** | - | {r['verdict']} | - |")
    caught = sum(1 for r in results if r.get("caught"))
    print(f"\n{caught} of {len(results)} faults caught within {args.cases} cases (seed {args.seed}); "
          f"table and details in {os.path.join(args.out, 'score.json')}")
    return 0 if caught == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
