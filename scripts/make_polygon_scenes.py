#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the bundled scenes that show the textbook's three weaknesses of interpolated shading
on polygons (scenes/polygons_*.json), and with --pictures the README's pictures of them
(docs/images/polygons_*.png, rendered by build/harness/slr and put together by oiiotool).

  scripts/make_polygon_scenes.py             # the scenes
  scripts/make_polygon_scenes.py --pictures  # and the pictures (needs a build and oiiotool)
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def tilted_normal(intensity):
    """A unit normal whose z component is the intensity: lit head-on by a directional light
    along -z with kd 1 and no ambient, the vertex's Gouraud colour is exactly that."""
    return [round(math.sqrt(1 - intensity * intensity), 12), 0, intensity]


def rotated_quads():
    """One square quad, its corners of four different intensities, rotated on screen by 0, 30, 60
    and 90 degrees: scanned, its shading changes with the rotation (the direction of
    interpolation); as a fan it would only turn with it."""
    objects = []
    intensities = [0.9, 0.1, 0.6, 0.3]
    for k, degrees in enumerate([0, 30, 60, 90]):
        cx = -3 + 2 * k
        vertices, normals = [], []
        for c in range(4):
            a = math.radians(45 + 90 * c + degrees)
            vertices.append([round(cx + 0.8 * math.cos(a), 12), round(0.8 * math.sin(a), 12), 0])
            normals.append(tilted_normal(intensities[c]))
        objects.append({"polygon": {"vertices": vertices, "normals": normals}, "material": "white",
                        "normals": "file"})
    return {
        "version": 1,
        "image": {"width": 480, "height": 120},
        "background": [0.02, 0.02, 0.03],
        "camera": {"projection": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                   "height": 2, "near": 1, "far": 10},
        "ambient": [0, 0, 0],
        "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": [1, 1, 1]}],
        "materials": {"white": {"ka": [0, 0, 0], "kd": [1, 1, 1], "ks": 0, "n": 1}},
        "objects": objects,
        "render": {"shading": "gouraud", "specular": "phong", "interpolation": "perspective", "two_sided": True,
                   "polygons": "scan"},
    }


def long_quad():
    """A long quad on the ground receding from the camera, lit by a point light over its near
    end: Gouraud's vertex intensities interpolated in screen space put the far half's shading
    too near (the perspective non-uniformity); --interpolation screen shows it."""
    return {
        "version": 1,
        "image": {"width": 320, "height": 240},
        "background": [0.02, 0.02, 0.03],
        "camera": {"projection": "perspective", "eye": [0, 1.2, 3.5], "target": [0, 0, -3], "up": [0, 1, 0],
                   "fov_y_deg": 50, "near": 0.5, "far": 40},
        "ambient": [0.05, 0.05, 0.05],
        "lights": [{"type": "point", "position": [0, 1.5, 2.5], "intensity": [0.9, 0.85, 0.75]}],
        "materials": {"floor": {"ka": [1, 1, 1], "kd": [0.8, 0.7, 0.5], "ks": 0, "n": 1}},
        "objects": [{"polygon": {"vertices": [[-1.5, 0, 3], [1.5, 0, 3], [1.5, 0, -20], [-1.5, 0, -20]]},
                     "material": "floor"}],
        "render": {"shading": "gouraud", "specular": "phong", "interpolation": "perspective", "two_sided": True},
    }


def lowpoly_sphere():
    """A sphere of 10 x 6 quads (triangles at the poles), Gouraud-shaded by the scan: its
    silhouette stays a polygon however smooth the inside looks."""
    return {
        "version": 1,
        "image": {"width": 240, "height": 240},
        "background": [0.02, 0.02, 0.03],
        "camera": {"projection": "perspective", "eye": [0, 0.8, 4.2], "target": [0, 0, 0], "up": [0, 1, 0],
                   "fov_y_deg": 36, "near": 0.5, "far": 20},
        "ambient": [0.15, 0.15, 0.15],
        "lights": [{"type": "point", "position": [2.5, 3, 4], "intensity": [1, 1, 1]}],
        "materials": {"plastic": {"ka": [0.7, 0.3, 0.2], "kd": [0.8, 0.35, 0.2], "ks": 0.6, "n": 30}},
        "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1, "slices": 10, "stacks": 6, "quads": True},
                     "material": "plastic"}],
        "render": {"shading": "gouraud", "specular": "phong", "interpolation": "perspective", "two_sided": True},
    }


SCENES = {"polygons_rotated_quads": rotated_quads, "polygons_long_quad": long_quad,
          "polygons_lowpoly_sphere": lowpoly_sphere}


def render(slr, scene, out, *overrides):
    subprocess.run([slr, "render", scene, "-o", out, "--srgb", *overrides], check=True)


def pictures(slr):
    images = os.path.join(ROOT, "docs", "images")
    with tempfile.TemporaryDirectory() as tmp:
        def path(name):
            return os.path.join(tmp, name + ".png")
        # Rotated quads: scanned above, their fans below, then |scan - fan| (x4).
        quads = os.path.join(ROOT, "scenes", "polygons_rotated_quads.json")
        render(slr, quads, path("scan"))
        render(slr, quads, path("fan"), "--polygons", "triangulate")
        subprocess.run(["oiiotool", path("scan"), path("fan"), "--absdiff", "--mulc", "4", "-o", path("diff")],
                       check=True)
        subprocess.run(["oiiotool", path("scan"), path("fan"), path("diff"), "--mosaic:pad=4", "1x3",
                        "-o", os.path.join(images, "polygons_rotation.png")], check=True)
        # The long quad: screen, perspective interpolation; the low-poly sphere: scanned quads.
        longq = os.path.join(ROOT, "scenes", "polygons_long_quad.json")
        render(slr, longq, path("screen"), "--interpolation", "screen")
        render(slr, longq, path("perspective"))
        render(slr, os.path.join(ROOT, "scenes", "polygons_lowpoly_sphere.json"), path("sphere"))
        subprocess.run(["oiiotool", path("screen"), path("perspective"), "--mosaic:pad=4", "2x1",
                        "-o", os.path.join(images, "polygons_perspective.png")], check=True)
        subprocess.run(["oiiotool", path("sphere"), "-o", os.path.join(images, "polygons_lowpoly_sphere.png")],
                       check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pictures", action="store_true", help="also render the README's pictures")
    parser.add_argument("--slr", default=os.path.join(ROOT, "build", "harness", "slr"))
    args = parser.parse_args()
    for name, make in SCENES.items():
        with open(os.path.join(ROOT, "scenes", name + ".json"), "w") as f:
            json.dump(make(), f, indent=1)
            f.write("\n")
    if args.pictures:
        if not os.path.exists(args.slr):
            sys.exit(f"make_polygon_scenes.py: no slr at {args.slr} (build first, or --slr)")
        pictures(args.slr)


if __name__ == "__main__":
    main()
