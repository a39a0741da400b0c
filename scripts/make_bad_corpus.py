#!/usr/bin/env python3
"""Writes tests/data/bad/: malformed, truncated, absurd and hostile inputs in
every format whitted reads, one concept each. tests/app/bad_corpus_test.cpp
renders each and checks exit 2, no output, and the expected error line listed
in tests/data/bad/expected.tsv (FILE <TAB> text the error must contain).
Re-run after changing a case; the expected lines are kept by hand."""
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "bad")
CAM = '"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0]}'
SPHERE = '{"type": "sphere", "center": [0,0,0], "radius": 1}'


def scene(objects=SPHERE, extra=""):
    return "{" + CAM + (", " + extra if extra else "") + ', "objects": [' + objects + "]}"


cases = {
    # --- JSON scenes -------------------------------------------------------
    "empty.json": b"",
    "whitespace.json": b"  \n\t \n",
    "truncated.json": b'{"camera": {"type": "perspective", "eye": [0,0',
    "top-array.json": b"[1, 2, 3]",
    "unknown-top-key.json": scene(extra='"lamps": []'),
    "camera-string.json": b'{"camera": "front", "objects": []}',
    "camera-type.json": b'{"camera": {"type": "fisheye", "eye": [0,0,5], "look_at": [0,0,0]}, "objects": []}',
    "fov-zero.json": b'{"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "fov_y_deg": 0}, "objects": []}',
    "fov-180.json": b'{"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "fov_y_deg": 180}, "objects": []}',
    "eye-equals-target.json": b'{"camera": {"type": "perspective", "eye": [0,0,0], "look_at": [0,0,0]}, "objects": []}',
    "nan-literal.json": scene('{"type": "sphere", "center": [NaN,0,0], "radius": 1}'),
    "huge-number.json": scene('{"type": "sphere", "center": [0,0,0], "radius": 1e400}'),
    "radius-string.json": scene('{"type": "sphere", "center": [0,0,0], "radius": "big"}'),
    "radius-negative.json": scene('{"type": "sphere", "center": [0,0,0], "radius": -2}'),
    "center-short.json": scene('{"type": "sphere", "center": [0,0], "radius": 1}'),
    "object-type.json": scene('{"type": "torus", "center": [0,0,0]}'),
    "object-no-type.json": scene('{"center": [0,0,0], "radius": 1}'),
    "objects-object.json": ("{" + CAM + ', "objects": {"a": 1}}'),
    "material-missing.json": scene('{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "gold"}'),
    "material-bad-ior.json": scene(extra='"materials": {"g": {"transmissive": 1, "ior": 0}}'),
    "color-length.json": scene(extra='"materials": {"m": {"diffuse": [1, 0]}}'),
    "light-type.json": scene(extra='"lights": [{"type": "laser", "position": [0,1,0]}]'),
    "image-huge.json": scene(extra='"image": {"width": 100000, "height": 100000}'),
    "image-zero.json": scene(extra='"image": {"width": 0, "height": 10}'),
    "spp-zero.json": scene(extra='"render": {"spp": 0}'),
    "max-depth-absurd.json": scene(extra='"render": {"max_depth": 100000}'),
    "mesh-index-range.json": scene('{"type": "mesh", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, 7]}'),
    "mesh-positions-ragged.json": scene('{"type": "mesh", "positions": [0,0,0, 1,0], "indices": [0, 1, 2]}'),
    "mesh-file-missing.json": scene('{"type": "mesh", "file": "no-such-mesh.obj"}'),
    "texture-missing.json": scene(
        '{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "t"}',
        '"materials": {"t": {"diffuse_texture": "no-such-texture.png"}}'),
    "include-missing.json": scene('{"type": "include", "file": "no-such-include.json"}'),
    "include-cycle-a.json": scene('{"type": "include", "file": "include-cycle-b.json"}'),
    "include-cycle-b.json": scene('{"type": "include", "file": "include-cycle-a.json"}'),
    "plane-zero-normal.json": scene('{"type": "plane", "point": [0,0,0], "normal": [0,0,0]}'),
    "quadric-short.json": scene('{"type": "quadric", "coefficients": [1, 1, 1]}'),
    "deep-nesting.json": ("{" + CAM + ', "objects": [' + "[" * 50000 + "]" * 50000 + "]}"),
    "invalid-utf8.json": ("{" + CAM + ', "objects": [{"type": "sph\xffere"}]}').encode("latin-1"),
    "utf16.json": ("{" + CAM + ', "objects": []}').encode("utf-16"),
    "trailing-garbage.json": scene() + "}}}",
    # --- NFF -----------------------------------------------------------------
    "empty.nff": b"",
    "truncated-sphere.nff": b"v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 1\nresolution 64 64\ns 0 0",
    "bad-number.nff": b"s zero 0 0 1\n",
    "unknown-command.nff": b"q 1 2 3\n",
    "nan-sphere.nff": b"s nan 0 0 1\n",
    "inf-sphere.nff": b"s 1e400 0 0 1\n",
    "zero-radius.nff": b"s 0 0 0 0\n",
    "polygon-huge-count.nff": b"p 1000000000\n0 0 0\n1 0 0\n0 1 0\n",
    "polygon-short.nff": b"p 4\n0 0 0\n1 0 0\n0 1 0\n",
    "polygon-two.nff": b"p 2\n0 0 0\n1 0 0\n",
    "resolution-zero.nff": b"v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 1\nresolution 0 64\n",
    "viewpoint-angle.nff": b"v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 200\nhither 1\nresolution 64 64\n",
    "binary-garbage.nff": bytes(range(256)) * 4,
    # --- OBJ / MTL ---------------------------------------------------------
    "empty.obj": b"",
    "face-two-vertices.obj": b"v 0 0 0\nv 1 0 0\nf 1 2\n",
    "face-index-zero.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    "face-index-huge.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4000000000\n",
    "face-negative-range.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n",
    "vertex-letters.obj": b"v 0 zero 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "vertex-nan.obj": b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "only-vertices.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\n",
    "binary-garbage.obj": bytes(range(256)) * 4,
    # --- PLY -----------------------------------------------------------------
    "empty.ply": b"",
    "bad-magic.ply": b"plx\nformat ascii 1.0\nend_header\n",
    "no-end-header.ply": b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
    "unknown-format.ply": b"ply\nformat ebcdic 1.0\nelement vertex 0\nend_header\n",
    "vertex-count-huge.ply": (b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                              b"property float x\nproperty float y\nproperty float z\n"
                              b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)),
    "binary-truncated.ply": (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                             b"property float x\nproperty float y\nproperty float z\n"
                             b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             + struct.pack("<5f", 0, 0, 0, 1, 0)),
    "face-index-range.ply": (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             b"property float y\nproperty float z\nelement face 1\n"
                             b"property list uchar int vertex_indices\nend_header\n"
                             b"0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"),
    "ascii-letters.ply": (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                          b"property float y\nproperty float z\nelement face 1\n"
                          b"property list uchar int vertex_indices\nend_header\n"
                          b"0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
    # --- glTF ----------------------------------------------------------------
    "empty.gltf": b"",
    "not-json.gltf": b"glTF? no.",
    "no-asset.gltf": b'{"scenes": [{"nodes": []}]}',
    "buffer-missing.gltf": (b'{"asset": {"version": "2.0"}, "buffers": [{"uri": "no-such.bin", '
                            b'"byteLength": 36}]}'),
    "accessor-range.gltf": (b'{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], '
                            b'"nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": '
                            b'{"POSITION": 0}}]}], "accessors": [{"bufferView": 0, "componentType": '
                            b'5126, "count": 1000, "type": "VEC3"}], "bufferViews": [{"buffer": 0, '
                            b'"byteLength": 36}], "buffers": [{"byteLength": 36, "uri": '
                            b'"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}'),
    "glb-truncated.glb": b"glTF\x02\x00\x00\x00\x00\x10\x00\x00",
    "glb-bad-magic.glb": b"gLTF\x02\x00\x00\x00\x14\x00\x00\x00\x00\x00\x00\x00JSON",
    "glb-length-lies.glb": (b"glTF\x02\x00\x00\x00" + struct.pack("<I", 1 << 30)
                            + struct.pack("<I", 1 << 29) + b"JSON{}"),
}

os.makedirs(OUT, exist_ok=True)
for name, content in cases.items():
    data = content.encode("utf-8") if isinstance(content, str) else content
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)
print(f"wrote {len(cases)} files to {os.path.normpath(OUT)}")
