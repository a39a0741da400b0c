#!/usr/bin/env python3
"""Writes the hand-designed scenes in scenes/ (run from anywhere; output is committed).

The scenes are plain JSON in the native format; this script only saves typing
the checkerboards and the icosahedron."""
import json, math, os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes")


def checker(n, size, y, origin=(0.0, 0.0)):
    """Two meshes (even and odd squares) of an n x n checkerboard centred on origin at height y."""
    meshes = ([], []), ([], [])
    half = n * size / 2
    for i in range(n):
        for j in range(n):
            pos, idx = meshes[(i + j) % 2]
            x0, z0 = origin[0] - half + i * size, origin[1] - half + j * size
            b = len(pos) // 3
            pos += [x0, y, z0, x0 + size, y, z0, x0 + size, y, z0 + size, x0, y, z0 + size]
            idx += [b, b + 3, b + 2, b, b + 2, b + 1]  # counter-clockwise seen from +y
    return meshes


def icosahedron_obj(path):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    s = 1 / math.sqrt(1 + t * t)
    with open(path, "w") as out:
        out.write("# Regular icosahedron, unit circumradius (written by scripts/make_scenes.py)\n")
        for p in v:
            out.write("v %.9f %.9f %.9f\n" % tuple(c * s for c in p))
        for a, b, c in f:
            out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def write(name, scene):
    with open(os.path.join(ROOT, name), "w") as out:
        json.dump(scene, out, indent=1)
        out.write("\n")


def showcase():
    (ep, ei), (op, oi) = checker(10, 1.0, 0.0)
    return {
        "camera": {"type": "perspective", "eye": [0.0, 2.6, 7.8], "look_at": [0.0, 0.9, 0.0],
                   "up": [0, 1, 0], "fov_y_deg": 38},
        "image": {"width": 640, "height": 480},
        "render": {"max_depth": 8, "background": [0.45, 0.6, 0.85], "ambient": [0.12, 0.12, 0.14]},
        "materials": {
            "tile_a": {"diffuse": [0.85, 0.85, 0.8], "specular": [0.2, 0.2, 0.2], "shininess": 60,
                       "reflective": 0.08},
            "tile_b": {"diffuse": [0.12, 0.25, 0.5], "specular": [0.2, 0.2, 0.2], "shininess": 60,
                       "reflective": 0.08},
            "mirror": {"diffuse": [0.02, 0.02, 0.02], "specular": [0.9, 0.9, 0.9], "shininess": 300,
                       "reflective": 0.9},
            "glass": {"diffuse": [0, 0, 0], "specular": [1, 1, 1], "shininess": 400,
                      "transmissive": 0.95, "reflective": 0.0, "ior": 1.5, "fresnel": True},
            "copper": {"diffuse": [0.7, 0.35, 0.2], "specular": [0.6, 0.4, 0.3], "shininess": 80,
                       "reflective": 0.25, "specular_model": "blinn"},
            "jade": {"diffuse": [0.2, 0.6, 0.35], "specular": [0.4, 0.4, 0.4], "shininess": 50},
            "gold": {"diffuse": [0.75, 0.55, 0.15], "specular": [0.9, 0.8, 0.5], "shininess": 120,
                     "reflective": 0.35},
            "plum": {"diffuse": [0.55, 0.15, 0.45], "specular": [0.5, 0.5, 0.5], "shininess": 90}
        },
        "lights": [
            {"type": "point", "position": [-4.0, 6.0, 5.0], "color": [1.0, 0.95, 0.9], "intensity": 0.85},
            {"type": "directional", "direction": [0.6, -1.0, -0.4], "color": [0.9, 0.95, 1.0],
             "intensity": 0.45}
        ],
        "objects": [
            {"type": "mesh", "positions": ep, "indices": ei, "material": "tile_a"},
            {"type": "mesh", "positions": op, "indices": oi, "material": "tile_b"},
            {"type": "sphere", "center": [-1.5, 1.0, -0.6], "radius": 1.0, "material": "mirror"},
            {"type": "sphere", "center": [0.55, 0.8, 1.3], "radius": 0.8, "material": "glass"},
            {"type": "cylinder", "base": [2.3, 0.0, -0.9], "axis": [0, 1.6, 0], "radius": 0.5,
             "capped": True, "material": "copper"},
            {"type": "cone", "base": [-3.2, 0.0, 1.2], "axis": [0, 1.5, 0], "radius": 0.55,
             "capped": True, "material": "jade"},
            {"type": "ellipsoid", "center": [1.9, 0.45, 1.5], "radii": [0.6, 0.45, 0.35],
             "material": "gold", "transform": {"rotate_deg": [0, 35, 0]}},
            {"type": "mesh", "file": "meshes/icosahedron.obj", "material": "plum",
             "transform": {"scale": 0.55, "rotate_deg": [20, 30, 0], "translate": [-0.3, 0.5, 2.4]}}
        ]
    }


def cornell():
    def quad(a, b, c, d):
        return {"positions": a + b + c + d, "indices": [0, 1, 2, 0, 2, 3]}
    walls = [
        ("white", quad([-1, 0, -1], [-1, 0, 1], [1, 0, 1], [1, 0, -1])),      # floor, normal +y
        ("white", quad([-1, 2, -1], [1, 2, -1], [1, 2, 1], [-1, 2, 1])),      # ceiling, normal -y
        ("white", quad([-1, 0, -1], [1, 0, -1], [1, 2, -1], [-1, 2, -1])),    # back, normal +z
        ("red", quad([-1, 0, -1], [-1, 2, -1], [-1, 2, 1], [-1, 0, 1])),      # left, normal +x
        ("green", quad([1, 0, -1], [1, 0, 1], [1, 2, 1], [1, 2, -1])),        # right, normal -x
    ]
    objects = [dict(type="mesh", material=m, **q) for m, q in walls]
    objects += [
        {"type": "sphere", "center": [-0.4, 0.4, -0.3], "radius": 0.4, "material": "mirror"},
        {"type": "sphere", "center": [0.45, 0.35, 0.35], "radius": 0.35, "material": "glass"},
    ]
    return {
        "camera": {"type": "perspective", "eye": [0, 1, 3.9], "look_at": [0, 1, 0], "up": [0, 1, 0],
                   "fov_y_deg": 39},
        "image": {"width": 512, "height": 512},
        "render": {"max_depth": 8, "background": [0, 0, 0], "ambient": [0.08, 0.08, 0.08]},
        "materials": {
            "white": {"diffuse": [0.75, 0.75, 0.75]},
            "red": {"diffuse": [0.7, 0.12, 0.1]},
            "green": {"diffuse": [0.15, 0.6, 0.12]},
            "mirror": {"diffuse": [0, 0, 0], "specular": [0.8, 0.8, 0.8], "shininess": 200, "reflective": 0.9},
            "glass": {"diffuse": [0, 0, 0], "specular": [1, 1, 1], "shininess": 300, "transmissive": 0.95,
                      "ior": 1.5, "fresnel": True}
        },
        "lights": [{"type": "point", "position": [0, 1.9, 0.2], "intensity": 1.2, "attenuation": [1, 0, 0.3]}],
        "objects": objects
    }


def whitted1980():
    (ep, ei), (op, oi) = checker(16, 1.0, 0.0, origin=(0.0, -6.0))
    return {
        "camera": {"type": "perspective", "eye": [0.0, 1.6, 4.5], "look_at": [0.3, 1.0, -2.0],
                   "up": [0, 1, 0], "fov_y_deg": 45},
        "image": {"width": 640, "height": 480},
        "render": {"max_depth": 6, "background": [0.25, 0.45, 0.95], "ambient": [0.15, 0.15, 0.15]},
        "materials": {
            "red": {"diffuse": [0.9, 0.1, 0.05], "specular": [0.2, 0.2, 0.2], "shininess": 20},
            "yellow": {"diffuse": [0.95, 0.85, 0.1], "specular": [0.2, 0.2, 0.2], "shininess": 20},
            "glass": {"diffuse": [0.0, 0.0, 0.0], "specular": [0.9, 0.9, 0.9], "shininess": 200,
                      "reflective": 0.1, "transmissive": 0.85, "ior": 1.1},
            "mirror": {"diffuse": [0.1, 0.1, 0.1], "specular": [0.8, 0.8, 0.8], "shininess": 100,
                       "reflective": 0.8}
        },
        "lights": [{"type": "point", "position": [3.0, 8.0, 5.0], "intensity": 0.9},
                   {"type": "point", "position": [-6.0, 6.0, 2.0], "intensity": 0.3}],
        "objects": [
            {"type": "mesh", "positions": ep, "indices": ei, "material": "red"},
            {"type": "mesh", "positions": op, "indices": oi, "material": "yellow"},
            {"type": "sphere", "center": [0.35, 1.45, 0.6], "radius": 0.75, "material": "glass"},
            {"type": "sphere", "center": [-1.0, 1.0, -2.2], "radius": 0.9, "material": "mirror"}
        ]
    }


def diffuse_spheres():
    """25 diffuse spheres, no reflection or transmission: what RenderPlan's skips
    are measured on (bench/plan-skips.sh)."""
    mats = {"clay": {"diffuse": [0.75, 0.35, 0.25]},
            "sage": {"diffuse": [0.35, 0.6, 0.4], "specular": [0.3, 0.3, 0.3], "shininess": 40},
            "slate": {"diffuse": [0.3, 0.35, 0.6]}}
    names = list(mats)
    objects = []
    for i in range(5):
        for j in range(5):
            objects.append({"type": "sphere",
                            "center": [-3 + 1.5 * i, -3 + 1.5 * j, -0.5 * ((i + j) % 3)],
                            "radius": 0.6, "material": names[(5 * i + j) % 3]})
    return {
        "camera": {"type": "perspective", "eye": [0, 0, 9], "look_at": [0, 0, 0], "fov_y_deg": 45},
        "image": {"width": 320, "height": 240},
        "render": {"max_depth": 8, "background": [0.1, 0.1, 0.12], "ambient": [0.05, 0.05, 0.05]},
        "materials": mats,
        "lights": [{"type": "point", "position": [5, 6, 8]},
                   {"type": "directional", "direction": [-0.4, -0.3, -1], "intensity": 0.6}],
        "objects": objects,
    }


if __name__ == "__main__":
    icosahedron_obj(os.path.join(ROOT, "meshes", "icosahedron.obj"))
    write("showcase.json", showcase())
    write("cornell.json", cornell())
    write("whitted1980.json", whitted1980())
    write("diffuse-spheres.json", diffuse_spheres())
