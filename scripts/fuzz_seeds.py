#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (fuzz/): small valid files that reach every
feature of each parser, the bad-input corpus (tests/data/bad), the project's own
scenes and meshes, and small slices of ../shared/scenes (valid prefixes, not
copies). Usage: fuzz_seeds.py OUT_DIR  (writes OUT_DIR/<target>/...)."""
import base64
import glob
import json
import os
import struct
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared", "scenes"))
MAX_SEED = 16384


def put(out, target, name, data):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data[:MAX_SEED])


def files(pattern):
    return sorted(p for p in glob.glob(pattern) if os.path.getsize(p) <= MAX_SEED)


def line_prefix(path, limit):
    """The longest prefix of whole lines within `limit` bytes."""
    with open(path, "rb") as f:
        data = f.read(limit)
    return data[: data.rfind(b"\n") + 1]


def json_seeds(out):
    for p in files(os.path.join(ROOT, "scenes", "*.json")) + files(
            os.path.join(ROOT, "tests", "data", "bad", "*.json")):
        put(out, "json", os.path.basename(p), open(p, "rb").read())
    cam = {"type": "perspective", "eye": [0, 1, 5], "look_at": [0, 0, 0], "fov_y_deg": 50}
    every = {
        "camera": cam,
        "image": {"width": 8, "height": 6},
        "render": {"max_depth": 4, "min_contribution": 0.001, "spp": 2, "background": [0.1, 0.2, 0.3],
                   "ambient": [0.1, 0.1, 0.1], "transmissive_shadows": True, "error_color": [0, 1, 0]},
        "materials": {
            "red": {"diffuse": [0.8, 0.1, 0.1], "specular": [0.3, 0.3, 0.3], "shininess": 40,
                    "specular_model": "blinn"},
            "glass": {"diffuse": [0, 0, 0], "transmissive": 0.9, "ior": 1.5, "fresnel": True},
            "mirror": {"reflective": [0.9, 0.8, 0.7]},
            "check": {"diffuse_checker": {"colors": [[1, 1, 1], [0, 0, 0]], "size": 0.5, "space": "uv",
                                          "uv_scale": 2, "uv_offset": [0.1, 0.2], "uv_rotate_deg": 30}},
        },
        "lights": [
            {"type": "point", "position": [0, 3, 2], "intensity": 1.2, "attenuation": [1, 0, 0.3]},
            {"type": "directional", "direction": [0.6, -1, -0.4], "color": [0.9, 0.95, 1]},
            {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "inner_deg": 20, "outer_deg": 30},
        ],
        "objects": [
            {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass"},
            {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "check"},
            {"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "red"},
            {"type": "mesh", "positions": [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], "indices": [0, 1, 2, 0, 2, 3],
             "normals": [0, 0, 1] * 4, "uvs": [0, 0, 1, 0, 1, 1, 0, 1], "material": "mirror",
             "transform": {"scale": [2, 1, 1], "rotate_deg": [0, 0, 30], "translate": [0, 1, -2]}},
            {"type": "quadric", "coefficients": [1, 1, 0, 0, 0, 0, 0, 0, 0, -1],
             "clip": {"min": [-1, -1, 0], "max": [1, 1, 2]}},
            {"type": "ellipsoid", "center": [0, 0.45, 0], "radii": [0.6, 0.45, 0.35],
             "transform": {"matrix": [1, 0, 0, 2, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}},
            {"type": "cylinder", "base": [2, 0, -1], "axis": [0, 1.6, 0], "radius": 0.5, "capped": True},
            {"type": "cone", "base": [0, 0, 0], "axis": [0, 1.5, 0], "radius": 0.55, "top_radius": 0.2,
             "capped": True},
            {"type": "paraboloid", "base": [0, 0, 0], "axis": [0, 1, 0], "radius": 0.8},
            {"type": "hyperboloid", "base": [0, 0, 0], "axis": [0, 2, 0], "radius": 0.3, "end_radius": 0.7,
             "capped": True},
            {"type": "include", "file": "other.json", "transform": {"translate": [0, 0, -3]}},
        ],
    }
    put(out, "json", "every-feature.json", json.dumps(every))
    no_include = dict(every, objects=every["objects"][:-1])
    put(out, "json", "no-include.json", json.dumps(no_include, indent=1))
    ortho = {"camera": {"type": "orthographic", "eye": [0, 1, 5], "look_at": [0, 0, 0], "height": 3}, "lights": [],
             "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]}
    put(out, "json", "ortho.json", json.dumps(ortho))


NFF_EVERY = """v
from 0 1 5
at 0 0 0
up 0 1 0
angle 40
hither 0.01
resolution 8 6
b 0.1 0.2 0.3
l 2 4 3
l -2 4 3 0.5 0.5 0.5
f 0.8 0.1 0.1 0.7 0.3 20 0.2 1.5
s 0 0 0 1
c 0 0 0 0.5 0 1 0 0.2
p 3
-1 -1 0
1 -1 0
0 1 0
pp 3
-1 -1 1 0 0 1
1 -1 1 0 0 1
0 1 1 0 0 1
p 5
0 0 0
2 0 0
1 0.5 0
2 2 0
0 2 0
"""


def nff_seeds(out):
    put(out, "nff", "every-command.nff", NFF_EVERY)
    for p in files(os.path.join(ROOT, "tests", "data", "bad", "*.nff")):
        put(out, "nff", os.path.basename(p), open(p, "rb").read())
    for p in sorted(glob.glob(os.path.join(SHARED, "spd", "*.nff"))):
        put(out, "nff", "slice-" + os.path.basename(p), line_prefix(p, 3000))


OBJ_EVERY = """mtllib m.mtl
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
g front
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
usemtl glass
f -4//1 -2//1 -1//1
s 1
f 1 2 3
"""
MTL_EVERY = """newmtl red
Ka 0.1 0.1 0.1
Kd 0.8 0.1 0.1
Ks 0.3 0.3 0.3
Ns 40
illum 2
newmtl glass
Kd 0 0 0
Ks 1 1 1
Tf 0.9 0.9 0.9
Ni 1.5
d 0.2
illum 7
"""


def obj_head(path, n_vertices):
    """The first n vertices of an OBJ and the faces that use only them."""
    verts, faces = [], []
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith("v ") and len(verts) < n_vertices:
                verts.append(line)
            elif line.startswith("f "):
                idx = [int(t.split("/")[0]) for t in line.split()[1:] if t.split("/")[0].lstrip("-").isdigit()]
                if idx and all(0 < i <= n_vertices for i in idx):
                    faces.append(line)
    return "".join(verts + faces[:200])


def obj_seeds(out):
    put(out, "obj", "every-statement.obj", OBJ_EVERY + "\n#%mtl\n" + MTL_EVERY)
    for p in files(os.path.join(ROOT, "tests", "data", "*.obj")) + files(
            os.path.join(ROOT, "scenes", "meshes", "*.obj")) + files(
            os.path.join(ROOT, "tests", "data", "bad", "*.obj")):
        data = open(p, "rb").read()
        mtl = os.path.join(os.path.dirname(p), "quad.mtl")
        if b"mtllib" in data and os.path.exists(mtl):
            data = data.replace(b"quad.mtl", b"m.mtl") + b"\n#%mtl\n" + open(mtl, "rb").read()
        put(out, "obj", os.path.basename(p), data)
    for p in sorted(glob.glob(os.path.join(SHARED, "meshes", "*.obj"))):
        put(out, "obj", "slice-" + os.path.basename(p), obj_head(p, 80))


PLY_VERTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
PLY_FACES = [(0, 1, 2, 3), (0, 2, 3)]


def ply(encoding):
    head = ["ply", "format %s 1.0" % encoding, "comment whitted fuzz seed",
            "element vertex %d" % len(PLY_VERTS), "property float x", "property float y",
            "property float z", "property float nx", "property float ny", "property float nz",
            "property uchar red", "element face %d" % len(PLY_FACES),
            "property list uchar int vertex_indices", "element extra 1", "property double w",
            "end_header"]
    body = b""
    if encoding == "ascii":
        text = "".join("%g %g %g 0 0 1 200\n" % v for v in PLY_VERTS)
        text += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in PLY_FACES)
        body = (text + "3.5\n").encode()
    else:
        e = "<" if encoding == "binary_little_endian" else ">"
        for v in PLY_VERTS:
            body += struct.pack(e + "6fB", *v, 0, 0, 1, 200)
        for f in PLY_FACES:
            body += struct.pack(e + "B%di" % len(f), len(f), *f)
        body += struct.pack(e + "d", 3.5)
    return ("\n".join(head) + "\n").encode() + body


def ply_seeds(out):
    for enc in ("ascii", "binary_little_endian", "binary_big_endian"):
        put(out, "ply", enc + ".ply", ply(enc))
    put(out, "ply", "vertex_index.ply", ply("ascii").replace(b"vertex_indices", b"vertex_index"))
    for p in files(os.path.join(ROOT, "tests", "data", "bad", "*.ply")):
        put(out, "ply", os.path.basename(p), open(p, "rb").read())


def gltf_asset():
    pos = [0, 0, 0, 1, 0, 0, 0, 1, 0]
    nrm = [0, 0, 1] * 3
    uv = [0, 0, 1, 0, 0, 1]
    idx = [0, 1, 2]
    blob = struct.pack("<9f", *pos) + struct.pack("<9f", *nrm) + struct.pack("<6f", *uv) + struct.pack("<3H", *idx)
    blob += b"\0" * (-len(blob) % 4)
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
             {"buffer": 0, "byteOffset": 72, "byteLength": 24}, {"buffer": 0, "byteOffset": 96, "byteLength": 6}]
    acc = [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
           {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
           {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
           {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"}]
    asset = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                           "KHR_materials_volume"],
        "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"mesh": 0, "rotation": [0, 0, 0, 1], "scale": [1, 2, 1], "children": [3]},
                  {"camera": 0, "translation": [0.3, 0.3, 3], "name": "cam"},
                  {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 2, 2]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "aspectRatio": 1.5}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
                                    "material": 0}, {"attributes": {"POSITION": 0}, "material": 1}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.2, 1], "metallicFactor": 0.1,
                                                "roughnessFactor": 0.4}},
                      {"pbrMetallicRoughness": {"metallicFactor": 0},
                       "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.9},
                                      "KHR_materials_ior": {"ior": 1.4},
                                      "KHR_materials_volume": {"thicknessFactor": 0.5, "attenuationDistance": 2,
                                                               "attenuationColor": [0.9, 0.5, 0.5]}}}],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 5},
                                                          {"type": "spot", "spot": {"outerConeAngle": 0.5}},
                                                          {"type": "directional", "color": [1, 0.9, 0.8]}]}},
        "accessors": acc, "bufferViews": views,
    }
    return asset, blob


def glb(asset, blob):
    js = json.dumps(asset).encode()
    js += b" " * (-len(js) % 4)
    chunks = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(blob), 0x004E4942) + blob
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def gltf_seeds(out):
    asset, blob = gltf_asset()
    embedded = dict(asset, buffers=[{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                                     base64.b64encode(blob).decode()}])
    put(out, "gltf", "embedded.gltf", json.dumps(embedded))
    put(out, "gltf", "binary.glb", glb(dict(asset, buffers=[{"byteLength": len(blob)}]), blob))
    external = dict(asset, buffers=[{"byteLength": len(blob), "uri": "scene.bin"}])
    put(out, "gltf", "external-buffer.gltf", json.dumps(external))
    for p in files(os.path.join(ROOT, "tests", "data", "bad", "*.gl*")):
        put(out, "gltf", os.path.basename(p), open(p, "rb").read())


CLI_SEEDS = [
    ["@", "-o", "out.png"],
    ["@", "-o", "out.exr", "--width", "4", "--height", "3", "--spp", "4", "--max-depth", "3"],
    ["@", "-o", "out.png", "--aa", "adaptive", "--aa-threshold", "0.1", "--aa-depth", "2"],
    ["@", "-o", "out.png", "--aa", "none", "--accel", "list", "--threads", "2", "--seed", "7"],
    ["@", "-o", "out.png", "--spd-sampling", "--accel", "bvh", "--accel-opt", "bvh.bins=8"],
    ["@", "-o", "out.exr", "--aov", "cost", "--versus", "kdtree", "--width", "3", "--height", "2"],
    ["@", "-o", "out.png", "--reference", "--width", "1", "--height", "1"],
    ["@", "-o", "out.png", "--numerics", "textbook", "--min-contribution", "0.01", "--error-color", "0,1,0"],
    ["@", "-o", "out.png", "--plan-off", "shadow-rays,reflection", "--embree-spheres", "user", "--accel", "embree"],
    ["@", "-o", "out.png", "--stats", "s.json", "-q", "--accel", "grid", "--accel-opt", "grid.resolution=4"],
]


def cli_seeds(out):
    for i, words in enumerate(CLI_SEEDS):
        put(out, "render_cli", "args-%02d" % i, b"\0".join(w.encode() for w in words))


def main():
    out = sys.argv[1]
    json_seeds(out)
    nff_seeds(out)
    obj_seeds(out)
    ply_seeds(out)
    gltf_seeds(out)
    cli_seeds(out)
    for t in sorted(os.listdir(out)):
        print("%-10s %d seeds" % (t, len(os.listdir(os.path.join(out, t)))))


if __name__ == "__main__":
    main()
