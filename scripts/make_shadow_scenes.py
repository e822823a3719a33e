#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes the shadow scenes of scenes/ that are variations of one another (the cow on the ground
# under one light, once per method; spheres and boxes; the concave staple and its mesh), so that
# they stay consistent. The hand-written shadow scenes (shadows_volume.json, ...) are the
# several-light versions. Run from anywhere: python3 scripts/make_shadow_scenes.py
import json
import os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes")

MATERIALS = {
    "ground": {"ka": [0.5, 0.5, 0.45], "kd": [0.55, 0.55, 0.5], "ks": 0.1, "n": 6},
    "hide": {"ka": [0.55, 0.5, 0.45], "kd": [0.7, 0.62, 0.55], "ks": 0.35, "n": 20},
    "red": {"ka": [0.6, 0.1, 0.1], "kd": [0.75, 0.15, 0.12], "ks": 0.6, "n": 50},
    "teal": {"ka": [0.1, 0.4, 0.4], "kd": [0.15, 0.55, 0.5], "ks": 0.5, "n": 80},
    "gold": {"ka": [0.5, 0.4, 0.1], "kd": [0.7, 0.55, 0.15], "ks": 0.5, "n": 40},
    "slate": {"ka": [0.3, 0.32, 0.4], "kd": [0.4, 0.42, 0.55], "ks": 0.2, "n": 12},
}

GROUND = {"quad": [[-6, 0, -6], [-6, 0, 6], [6, 0, 6], [6, 0, -6]], "material": "ground", "receiver": True}
COW = {"mesh": "meshes/cow.off", "material": "hide",
       "transform": {"scale": 1.8, "rotate": {"axis": [0, 1, 0], "deg": 30}, "translate": [0.3, 0.6, 0.1]}}
CAMERA = {"projection": "perspective", "eye": [0.4, 2.4, 5.2], "target": [0, 0.4, 0], "up": [0, 1, 0],
          "fov_y_deg": 42, "near": 0.1, "far": 60}
KEY_LIGHT = {"type": "point", "position": [2.2, 4.0, 2.0], "intensity": [0.95, 0.9, 0.85]}
SHADOWS = {
    "projected": {"method": "projected"},
    # bias 0.05: above the ground's derived acne threshold sqrt(2)(pcf + 1/2) texel tan(theta)
    # (harness/povray/pov_shadows.h) at 1024 texels, small beside the cow's 0.6 leg height.
    "map": {"method": "map", "map_size": 1024, "bias": 0.05, "pcf": 1},
    "volume": {"method": "volume"},
}


def box(lo, hi, material):
    """A closed box (12 outward triangles) as a triangles object with shared vertices."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    p = [[x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1], [x0, y0, z0], [x1, y0, z0], [x1, y0, z1],
         [x0, y0, z1]]
    idx = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7],
           [2, 7, 6], [3, 0, 4], [3, 4, 7]]
    return {"triangles": {"positions": p, "indices": idx}, "material": material, "normals": "face"}


def sphere(centre, radius, material):
    return {"sphere": {"center": centre, "radius": radius, "slices": 32, "stacks": 16}, "material": material}


def scene(lights, objects, shadows, materials, camera=CAMERA, size=(320, 240)):
    return {
        "version": 1,
        "image": {"width": size[0], "height": size[1]},
        "background": [0.04, 0.05, 0.08],
        "camera": camera,
        "ambient": [0.15, 0.15, 0.15],
        "lights": lights,
        "materials": {k: MATERIALS[k] for k in materials},
        "objects": objects,
        "render": {"shading": "phong", "specular": "blinn", "interpolation": "perspective", "two_sided": True,
                   "shadows": shadows},
    }


def staple_off():
    """A closed U-shaped prism (concave: its arms shadow its floor), outward faces, OFF text."""
    profile = [(0, 0), (3, 0), (3, 2), (2.4, 2), (2.4, 0.5), (0.6, 0.5), (0.6, 2), (0, 2)]  # CCW
    cap = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (0, 4, 5), (0, 5, 7), (5, 6, 7)]  # ear-clipped, CCW
    n = len(profile)
    verts = [(x, y, 0.8) for x, y in profile] + [(x, y, -0.8) for x, y in profile]
    faces = [c for c in cap] + [(a + n, c + n, b + n) for a, b, c in cap]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, i + n, j + n), (i, j + n, j)]
    lines = ["OFF", "# slr's own concave test mesh (scripts/make_shadow_scenes.py); public domain",
             f"{len(verts)} {len(faces)} 0"]
    lines += [f"{x:g} {y:g} {z:g}" for x, y, z in verts]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def write(name, data):
    with open(os.path.join(ROOT, name), "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


def main():
    for method, shadows in SHADOWS.items():
        write(f"shadows_cow_one_light_{method}.json",
              scene([KEY_LIGHT], [GROUND, COW], shadows, ["ground", "hide"]))

    # Spheres and boxes casting on each other and on the ground, two point lights (volumes: exact).
    objects = [GROUND, box([-2.2, 0, -1.0], [-1.0, 1.2, 0.2], "slate"), box([0.2, 0, 0.6], [0.9, 0.5, 1.3], "teal"),
               box([-0.6, 1.6, -0.6], [0.4, 1.8, 0.4], "gold"), sphere([-1.6, 1.75, -0.4], 0.5, "red"),
               sphere([-0.1, 0.62, -0.1], 0.6, "red"), sphere([1.4, 0.37, 0.2], 0.35, "gold")]
    lights = [{"type": "point", "position": [1.5, 5.0, 2.5], "intensity": [0.6, 0.55, 0.5]},
              {"type": "point", "position": [-3.5, 3.5, 1.5], "intensity": [0.35, 0.4, 0.5]}]
    write("shadows_spheres_boxes.json", scene(lights, objects, {"method": "volume"},
                                              ["ground", "slate", "teal", "gold", "red"]))

    # The staple: its left arm shadows its own floor and inner wall (a closed concave mesh).
    with open(os.path.join(ROOT, "meshes", "staple.off"), "w") as f:
        f.write(staple_off())
    staple = {"mesh": "meshes/staple.off", "material": "gold", "normals": "face",
              "transform": {"rotate": {"axis": [0, 1, 0], "deg": -20}, "translate": [-1.4, 0, 0]}}
    camera = dict(CAMERA, eye=[0.6, 3.2, 5.6], target=[0, 0.7, 0])
    lights = [{"type": "point", "position": [-4.0, 4.5, 1.5], "intensity": [0.9, 0.85, 0.8]}]
    write("shadows_concave.json", scene(lights, [GROUND, staple], {"method": "volume"}, ["ground", "gold"],
                                        camera=camera))


if __name__ == "__main__":
    main()
