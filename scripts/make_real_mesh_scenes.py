#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes scenes/real_meshes/: public test meshes (scenes/meshes/PROVENANCE.md) each standing on a
# ground quad, once per shadow method (projected, map, volumes, and soft: an area light), the
# lights, shadings and specular models rotated over the meshes so that every mesh meets several
# shadings and every light type. Each mesh is scaled to a common height and set on the ground
# from its own bounding box, so that one camera frames them all.
# Run from anywhere: python3 scripts/make_real_mesh_scenes.py
import json
import math
import os

SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes")
OUT = os.path.join(SCENES, "real_meshes")

# name, file, rotation (axis, degrees) that stands it upright facing the camera, height, lift
# above the ground (so that thin parts cast on the ground, not only on themselves).
MESHES = [
    ("bunny", "stanford-bunny.obj", None, 1.5, 0.0),
    ("nefertiti", "nefertiti.obj", ([1, 0, 0], -90), 1.7, 0.0),
    ("armadillo", "armadillo.off", ([0, 1, 0], 180), 1.6, 0.0),
    ("elephant", "elephant-with-holes.off", ([1, 0, 0], -90), 1.3, 0.0),
    ("fandisk", "fandisk.off", ([0, 1, 0], 30), 1.2, 0.3),
    ("rocker_arm", "rocker-arm.off", ([0, 1, 0], 60), 0.9, 0.35),
    ("spot", "spot.obj", ([0, 1, 0], 150), 1.5, 0.0),
    ("teapot", "teapot.obj", ([0, 1, 0], -20), 1.1, 0.0),
    ("suzanne", "suzanne.obj", None, 1.3, 0.25),
    ("beetle", "beetle.obj", ([0, 1, 0], 60), 1.0, 0.0),
    ("shark_part", "mech-holes-shark.off", ([0, 1, 0], 30), 0.9, 0.3),
    ("cow", "cow.off", ([0, 1, 0], 30), 1.3, 0.0),
]

MATERIALS = {
    "ground": {"ka": [0.5, 0.5, 0.45], "kd": [0.55, 0.55, 0.5], "ks": 0.1, "n": 6},
    "clay": {"ka": [0.55, 0.45, 0.4], "kd": [0.72, 0.58, 0.5], "ks": 0.35, "n": 24},
}
GROUND = {"quad": [[-6, 0, -6], [-6, 0, 6], [6, 0, 6], [6, 0, -6]], "material": "ground", "receiver": True}
CAMERA = {"projection": "perspective", "eye": [0.5, 1.9, 3.7], "target": [0, 0.75, 0], "up": [0, 1, 0],
          "fov_y_deg": 40, "near": 0.1, "far": 60}
LIGHTS = {
    "point": {"type": "point", "position": [2.2, 4.2, 2.4], "intensity": [0.95, 0.9, 0.85]},
    "directional": {"type": "directional", "direction": [-0.45, -1.0, -0.35], "intensity": [0.9, 0.88, 0.84]},
    "area": {"type": "area", "center": [2.0, 4.0, 2.2], "u": [0.9, 0, 0], "v": [0, 0, 0.9], "samples": [3, 3],
             "intensity": [0.95, 0.9, 0.85]},
}
FILL = {"type": "point", "position": [-3.5, 3.0, 1.0], "intensity": [0.25, 0.28, 0.34], "attenuation": 2.0}
# The methods; map: bias 0.05 is above the ground's acne threshold sqrt(2)(pcf + 1/2) texel tan(theta)
# at 1024 texels (harness/povray/pov_shadows.h), small beside the lifts and thin parts.
METHODS = [
    ("projected", {"method": "projected"}),
    ("map", {"method": "map", "map_size": 1024, "bias": 0.05, "pcf": 1}),
    ("volume", {"method": "volume"}),
    # An area light: volumes around a closed mesh (its silhouette: one volume per light sample);
    # a map for an open one, whose volumes are one per triangle and light sample.
    ("soft", None),
]
SHADINGS = ["phong", "flat", "gouraud"]
LIGHT_ORDER = ["point", "directional", "area"]


def rotate(p, rotation):
    if rotation is None:
        return p
    (ax, ay, az), deg = rotation
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    x, y, z = p
    if ax:
        return (x, c * y - s * z, s * y + c * z)
    if ay:
        return (c * x + s * z, y, -s * x + c * z)
    return (c * x - s * y, s * x + c * y, z)


def positions(path):
    with open(path) as f:
        if path.endswith(".off"):
            lines = [l for l in f.read().split("\n") if l.strip() and not l.startswith("#")]
            n = int(lines[1].split()[0])
            return [tuple(map(float, l.split()[:3])) for l in lines[2:2 + n]]
        return [tuple(map(float, l.split()[1:4])) for l in f if l.startswith("v ")]


def is_closed(file):
    """Every edge, by its end positions, shared by exactly two faces: the volumes' silhouette case."""
    path = os.path.join(SCENES, "meshes", file)
    pts = positions(path)
    with open(path) as f:
        if file.endswith(".off"):
            lines = [l for l in f.read().split("\n") if l.strip() and not l.startswith("#")]
            faces = [[int(x) for x in l.split()[1:]] for l in lines[2 + len(pts):]]
        else:
            faces = [[int(x.split("/")[0]) - 1 for x in l.split()[1:]] for l in f if l.startswith("f ")]
    edges = {}
    for face in faces:
        for a, b in zip(face, face[1:] + face[:1]):
            key = tuple(sorted((pts[a], pts[b])))
            edges[key] = edges.get(key, 0) + 1
    return all(n == 2 for n in edges.values())


def placement(file, rotation, height, lift):
    """The transform that gives the mesh the height and stands it at lift above the origin."""
    pts = [rotate(p, rotation) for p in positions(os.path.join(SCENES, "meshes", file))]
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    s = height / (hi[1] - lo[1])
    t = [-s * (lo[0] + hi[0]) / 2, lift - s * lo[1], -s * (lo[2] + hi[2]) / 2]
    transform = {"scale": round(s, 9)}
    if rotation is not None:
        transform["rotate"] = {"axis": rotation[0], "deg": rotation[1]}
    transform["translate"] = [round(v, 9) for v in t]
    return transform


def scene(light, mesh_object, shadows, shading, specular, fill=True):
    return {
        "version": 1,
        "image": {"width": 320, "height": 240},
        "background": [0.04, 0.05, 0.08],
        "camera": CAMERA,
        "ambient": [0.15, 0.15, 0.15],
        "lights": [LIGHTS[light]] + ([FILL] if fill else []),
        "materials": MATERIALS,
        "objects": [GROUND, mesh_object],
        "render": {"shading": shading, "specular": specular, "interpolation": "perspective", "two_sided": True,
                   "shadows": shadows},
    }


def main():
    os.makedirs(OUT, exist_ok=True)
    for i, (name, file, rotation, height, lift) in enumerate(MESHES):
        obj = {"mesh": "../meshes/" + file, "material": "clay",
               "transform": placement(file, rotation, height, lift)}
        closed = is_closed(file)
        for j, (method, shadows) in enumerate(METHODS):
            if method == "soft":
                light = "area"
                shadows = {"method": "volume"} if closed else dict(METHODS[1][1])
            else:
                light = LIGHT_ORDER[(i + j) % 2]  # point or directional, alternating
            shading = SHADINGS[(2 * i + j) % len(SHADINGS)]  # every mesh meets all three
            specular = "blinn" if (i + j) % 3 else "phong"
            with open(os.path.join(OUT, f"{name}_{method}.json"), "w") as f:
                # Per-triangle volumes of an open mesh cost a light each: one light there.
                fill = closed or shadows["method"] != "volume"
                json.dump(scene(light, obj, shadows, shading, specular, fill), f, indent=1)
                f.write("\n")


if __name__ == "__main__":
    main()
