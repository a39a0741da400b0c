"""The hostile cases, as data: one attack each, the files it needs (generated, never
checked in), the command line, the exit code and messages expected, and what must
hold afterwards. hostile.py runs them; README.md says how to add one."""

from __future__ import annotations

import base64
import json
import math
import os
import random
import signal
import stat
import struct
import subprocess
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Union

# --- what a case directory may hold ------------------------------------------------


@dataclass(frozen=True)
class Fifo:
    """A named pipe (nobody writes to it, nobody reads it unless the case drains it)."""


@dataclass(frozen=True)
class Dir:
    """An empty directory."""


@dataclass(frozen=True)
class Node:
    """A private character device 1,3 (a /dev/null of our own); needs root."""


@dataclass(frozen=True)
class Link:
    """A symbolic link to `target` (which need not exist)."""

    target: str


@dataclass(frozen=True)
class HardLink:
    """A second name for the file `target`, made earlier in the same case."""

    target: str


@dataclass(frozen=True)
class Sparse:
    """A regular file of `size` bytes that occupies no disk (os.truncate)."""

    size: int


@dataclass(frozen=True)
class Made:
    """Made by running the binary under test with `argv` in the case directory; the
    entry's path must exist afterwards."""

    argv: tuple[str, ...]


# bytes, text, a function returning either (for big inputs), or a special file.
Special = Union[Fifo, Dir, Node, Link, HardLink, Sparse, Made]
Content = Union[bytes, str, Callable[[], Union[bytes, str]], Special]


@dataclass
class Run:
    """What one run of the binary did, for a case's own `check`."""

    code: int
    stdout: str
    stderr: str
    seconds: float


@dataclass
class Case:
    name: str
    attack: str  # one line: what the input tries to do
    files: dict[str, Content]  # created in this order, relative to the case directory
    argv: list[str]  # after the binary; run with the case directory as cwd
    exit: Union[int, tuple[int, ...]]  # expected exit code (or any of these)
    # Case-insensitive substrings of stderr, all required; a tuple: any one of them.
    stderr: list[Union[str, tuple[str, ...]]] = field(default_factory=list)
    stdout: list[Union[str, tuple[str, ...]]] = field(default_factory=list)
    messages_anywhere: bool = False  # look for `stderr` in stdout too
    same_type: list[str] = field(default_factory=list)  # fifo, device, symlink... kept
    same_bytes: list[str] = field(default_factory=list)  # regular files left untouched
    changed: list[str] = field(default_factory=list)  # files whose bytes must change
    exists: dict[str, str] = field(default_factory=dict)  # path -> file|png|exr|dir
    absent: list[str] = field(default_factory=list)
    contains: dict[str, Union[str, tuple[str, ...]]] = field(default_factory=dict)
    fsize: int = 0  # RLIMIT_FSIZE in the child (SIGXFSZ ignored): a full disk
    drain: str = ""  # a FIFO a reader thread drains during the run
    drained_starts: bytes = b""  # what the drained bytes must start with
    interrupt: int = 0  # signal sent once the binary has a handler for it
    interrupt_latency: float = 1.0  # seconds the binary may take to exit after it
    interrupt_when: str = ""  # and once this path exists (a later stage of the run)
    check: Callable[[Path, Run], str] | None = None  # "" or what went wrong

    @property
    def needs_root(self) -> bool:
        return any(isinstance(c, Node) for c in self.files.values())

    def create(self, root: Path, whitted: str) -> None:
        """Writes the case's files into the empty directory `root`."""
        for name, content in self.files.items():
            path = root / name
            path.parent.mkdir(parents=True, exist_ok=True)
            if callable(content):
                content = content()
            if isinstance(content, str):
                path.write_text(content)
            elif isinstance(content, bytes):
                path.write_bytes(content)
            elif isinstance(content, Fifo):
                os.mkfifo(path)
            elif isinstance(content, Dir):
                path.mkdir()
            elif isinstance(content, Node):
                try:
                    os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
                except PermissionError as e:
                    raise RuntimeError(f"mknod {name}: {e} (this case needs root)")
            elif isinstance(content, Link):
                os.symlink(content.target, path)
            elif isinstance(content, HardLink):
                os.link(root / content.target, path)
            elif isinstance(content, Sparse):
                path.touch()
                os.truncate(path, content.size)
            elif isinstance(content, Made):
                r = subprocess.run(
                    [whitted, *content.argv],
                    cwd=root,
                    capture_output=True,
                    text=True,
                    timeout=60,
                )
                if not os.path.lexists(path):
                    raise RuntimeError(
                        f"making {name} with {' '.join(content.argv)} failed "
                        f"(exit {r.returncode}): {r.stderr.strip()[-300:]}"
                    )
            else:
                raise TypeError(f"{name}: unknown content {content!r}")


# --- file formats, written by hand -------------------------------------------------

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_IEND = b"\x00\x00\x00\x00IEND\xaeB`\x82"
EXR_MAGIC = b"\x76\x2f\x31\x01"


def png_chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(kind + data)
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


def png(width: int, height: int, rgb: bytes, declared: tuple[int, int] = ()) -> bytes:
    """An 8-bit RGB PNG of `rgb` (width * height * 3 bytes); `declared` overrides the
    size written in IHDR."""
    w, h = declared or (width, height)
    rows = b"".join(
        b"\0" + rgb[y * width * 3 : (y + 1) * width * 3] for y in range(height)
    )
    return (
        PNG_SIGNATURE
        + png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
        + png_chunk(b"IDAT", zlib.compress(rows))
        + png_chunk(b"IEND", b"")
    )


def png_solid(width: int, height: int, rgb=(200, 30, 30)) -> bytes:
    return png(width, height, bytes(rgb) * (width * height))


def png_noise(size: int, seed: int = 1) -> bytes:
    return png(size, size, random.Random(seed).randbytes(size * size * 3))


def png_garbage_idat() -> bytes:
    """A valid signature and IHDR (64 x 64), then an IDAT of random bytes (good CRC)."""
    garbage = random.Random(7).randbytes(4000)
    return (
        PNG_SIGNATURE
        + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 64, 8, 2, 0, 0, 0))
        + png_chunk(b"IDAT", garbage)
        + png_chunk(b"IEND", b"")
    )


def png_truncated() -> bytes:
    data = png_noise(64, seed=3)
    return data[: len(data) // 2]


def is_png(data: bytes) -> bool:
    return data.startswith(PNG_SIGNATURE) and data.endswith(PNG_IEND)


def exr(width: int, height: int, value=0.5, declared=(), partial=False) -> bytes:
    """An uncompressed scanline EXR, float B, G, R all `value`. `declared` overrides the
    data and display windows in the header; the offset table then has an entry for
    every declared line, but only width x height pixels follow. `partial` adds what
    marks a whitted partial image: a whitted.done channel and whitted:partial = 1."""

    def attr(name: str, kind: str, data: bytes) -> bytes:
        return f"{name}\0{kind}\0".encode() + struct.pack("<i", len(data)) + data

    w, h = declared or (width, height)
    names = [b"B", b"G", b"R"] + [b"whitted.done"] * partial
    chlist = b"".join(c + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in names)
    window = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    header = (
        EXR_MAGIC
        + struct.pack("<i", 2)
        + attr("channels", "chlist", chlist + b"\0")
        + attr("compression", "compression", b"\0")
        + attr("dataWindow", "box2i", window)
        + attr("displayWindow", "box2i", window)
        + attr("lineOrder", "lineOrder", b"\0")
        + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
        + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
        + attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
        + (attr("whitted:partial", "int", struct.pack("<i", 1)) if partial else b"")
        + b"\0"
    )
    line = struct.pack("<f", value) * (width * len(names))
    first = len(header) + 8 * h
    table = b"".join(struct.pack("<Q", first + y * (8 + len(line))) for y in range(h))
    blocks = b"".join(struct.pack("<ii", y, len(line)) + line for y in range(height))
    return header + table + blocks


def is_exr(data: bytes) -> bool:
    return data.startswith(EXR_MAGIC)


# --- scenes -----------------------------------------------------------------------

CAMERA = {"type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0]}
LIGHT = {"type": "point", "position": [2, 3, 4]}
SPHERE = {"type": "sphere", "center": [0, 0, 0], "radius": 1}


def scene(
    objects=(SPHERE,),
    lights=(LIGHT,),
    materials=None,
    width=32,
    height=24,
    render=None,
    camera=CAMERA,
) -> str:
    doc = {"camera": camera, "image": {"width": width, "height": height}}
    if render:
        doc["render"] = render
    if materials:
        doc["materials"] = materials
    doc["lights"] = list(lights)
    doc["objects"] = list(objects)
    return json.dumps(doc)


def textured_sphere(texture: str) -> str:
    return scene(
        materials={"t": {"diffuse_texture": texture}},
        objects=[dict(SPHERE, material="t")],
    )


def textured_quad(texture: str, size: int) -> str:
    """A quad filling an orthographic view, lit by ambient only: the image is the
    texture, pixel for texel when the sizes match."""
    quad = {
        "type": "mesh",
        "material": "t",
        "positions": [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0],
        "indices": [0, 1, 2, 0, 2, 3],
        "uvs": [0, 0, 1, 0, 1, 1, 0, 1],
    }
    texture = {"file": texture, "filter": "nearest", "mipmap": False}
    return scene(
        camera={"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0]},
        materials={"t": {"diffuse": [1, 1, 1], "diffuse_texture": texture}},
        objects=[quad],
        lights=[],
        render={"ambient": [1, 1, 1]},
        width=size,
        height=size,
    )


def mesh_scene(file: str) -> str:
    return scene(objects=[{"type": "mesh", "file": file}])


QUAD_OBJ = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n"


def textured_obj(texture: str) -> dict[str, str]:
    return {
        "quad.mtl": f"newmtl t\nKd 1 1 1\nmap_Kd {texture}\n",
        "quad.obj": "mtllib quad.mtl\n"
        + QUAD_OBJ.replace("f 1 2 3 4\n", "")
        + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3 4/4\n",
    }


NFF = (
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 1\nresolution 32 24\n"
    "b 0 0 0\nl 2 3 4\nf 0.8 0.2 0.2 1 0 0 0 1\ns 0 0 0 1\n"
)


def data_uri(data: bytes) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def gltf(image_uri: str = "", buffer_uri: str = "") -> str:
    """One textured triangle; its buffer inline unless `buffer_uri` names a file."""
    positions = struct.pack("<9f", -1, -1, 0, 1, -1, 0, 0, 1, 0)
    uvs = struct.pack("<6f", 0, 1, 1, 1, 0.5, 0)
    primitive = {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [primitive]}],
        "buffers": [{"byteLength": 60, "uri": buffer_uri or data_uri(positions + uvs)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 24},
        ],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": 3,
                "type": "VEC3",
                "min": [-1, -1, 0],
                "max": [1, 1, 0],
            },
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
        ],
    }
    if image_uri:
        primitive["material"] = 0
        texture = {"baseColorTexture": {"index": 0}}
        doc["materials"] = [{"pbrMetallicRoughness": texture}]
        doc["textures"] = [{"source": 0}]
        doc["images"] = [{"uri": image_uri}]
    return json.dumps(doc)


def gltf_node_dag(depth: int = 40) -> str:
    """Node i lists node i + 1 twice: 2^depth paths to the leaf, a POINTS primitive."""
    nodes = [{"children": [i + 1, i + 1]} for i in range(depth)] + [{"mesh": 0}]
    return json.dumps(
        {
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": nodes,
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
            "buffers": [{"byteLength": 12, "uri": data_uri(bytes(12))}],
            "bufferViews": [{"buffer": 0, "byteLength": 12}],
            "accessors": [
                {
                    "bufferView": 0,
                    "componentType": 5126,
                    "count": 1,
                    "type": "VEC3",
                    "min": [0, 0, 0],
                    "max": [0, 0, 0],
                }
            ],
        }
    )


def gltf_accessor_reuse(primitives: int = 2000, count: int = 3 * 349525) -> str:
    """One accessor of ~2^20 vertices without a buffer view (all zeros), used by every
    primitive of the mesh."""
    accessor = {
        "componentType": 5126,
        "count": count,
        "type": "VEC3",
        "min": [0, 0, 0],
        "max": [0, 0, 0],
    }
    return json.dumps(
        {
            "asset": {"version": "2.0"},
            "scene": 0,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}] * primitives}],
            "accessors": [accessor],
        }
    )


def glb_json_length_lies() -> bytes:
    """A GLB whose JSON chunk claims 2^31 - 16 bytes."""
    body = gltf().encode()
    body += b" " * (-len(body) % 4)
    chunk = struct.pack("<II", 0x7FFFFFF0, 0x4E4F534A) + body
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunk)) + chunk


def include_chain(files: int = 31) -> dict[str, str]:
    """f0 .. f{files-1}.json, each including the next twice; the last has a sphere."""
    out = {}
    for i in range(files - 1):
        inc = {"type": "include", "file": f"f{i + 1}.json"}
        doc = {"objects": [inc, inc]}
        if i == 0:
            doc = json.loads(scene(objects=[inc, inc]))
        out[f"f{i}.json"] = json.dumps(doc)
    out[f"f{files - 1}.json"] = json.dumps({"objects": [SPHERE]})
    return out


def ply_identical_triangles(n: int = 10**6) -> bytes:
    header = (
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element face {n}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode()
    vertices = struct.pack("<9f", -1, -1, 0, 1, -1, 0, 0, 1, 0)
    return header + vertices + struct.pack("<B3i", 3, 0, 1, 2) * n


def circle(n: int) -> str:
    step = 2 * math.pi / n
    points = ((math.cos(i * step), math.sin(i * step)) for i in range(n))
    return "".join(f"{x:.7f} {y:.7f} 0\n" for x, y in points)


def obj_circle_face(n: int = 200_000) -> str:
    vertices = "".join("v " + line + "\n" for line in circle(n).splitlines())
    return vertices + "f " + " ".join(map(str, range(1, n + 1))) + "\n"


def nff_circle_polygon(n: int = 200_000) -> str:
    return NFF.replace("s 0 0 0 1\n", f"p {n}\n" + circle(n))


def ply_circle_face(n: int = 200_000) -> str:
    header = (
        f"ply\nformat ascii 1.0\nelement vertex {n}\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list int int vertex_indices\nend_header\n"
    )
    return header + circle(n) + f"{n} " + " ".join(map(str, range(n))) + "\n"


def obj_many_triangles(n: int = 1_500_000) -> bytes:
    """n triangles: a block of 1000 distinct ones, repeated (fast to generate)."""
    vs = b"".join(b"v %d %d %d\n" % (i % 100, i // 100, i * i % 7) for i in range(3000))
    block = b"".join(b"f %d %d %d\n" % (i + 1, i + 2, i + 3) for i in range(0, 3000, 3))
    return vs + block * (n // 1000)


def nested_glass(count: int = 20) -> str:
    glass = {
        "diffuse": [0, 0, 0],
        "specular": [1, 1, 1],
        "shininess": 300,
        "reflective": 0.1,
        "transmissive": 0.9,
        "ior": 1.5,
    }
    spheres = [dict(SPHERE, radius=0.5 + 0.1 * i, material="g") for i in range(count)]
    return scene(
        objects=spheres,
        materials={"g": glass},
        render={"max_depth": 64},
        camera={"type": "perspective", "eye": [0, 0, 8], "look_at": [0, 0, 0]},
    )


def dead_pid() -> int:
    """A process id no process has now."""
    top = int(Path("/proc/sys/kernel/pid_max").read_text())
    return next(p for p in range(top - 1, 1, -1) if not os.path.exists(f"/proc/{p}"))


def count_runs(rows: int) -> Callable[[Path, Run], str]:
    def check(_: Path, run: Run) -> str:
        n = run.stdout.count("[ RUN")
        return "" if n == rows else f"{n} scene(s) run, expected {rows}"

    return check


STALE_TEMP = f".out.png.tmp{dead_pid()}.png"
LIVE_TEMP = f".out.png.tmp{os.getpid()}.png"
RENDER = ["render", "s.json", "-o", "out.png", "-q"]
PLAIN_EXR = ("render", "s.json", "-o", "out.partial.exr", "-q")
OLD_JSON = '{"old": true}\n'
TWO_PNGS = {"a.png": png_solid(8, 8, (0, 0, 0)), "b.png": png_solid(8, 8, (255,) * 3)}
HUGE = (100000, 100000)
HUGE_EXR = exr(4, 4, declared=HUGE)

# --- media that nest and touch, and fog (issue 21) ---------------------------------

GLASS = {"diffuse": [0, 0, 0], "transmissive": 1, "ior": 1.5, "fresnel": True}


def media_spheres(count: int, coincident: bool) -> str:
    """`count` glass spheres, nested (radii shrinking) or all at the same place,
    with priorities that alternate, so every ray meets a deep medium stack."""
    materials = {f"g{i}": dict(GLASS, ior=1.1 + 0.01 * i, priority=(i * 7) % 5) for i in range(count)}
    objects = [
        {"type": "sphere", "center": [0, 0, 0], "radius": 1.0 if coincident else 1.0 - i / (count + 1),
         "material": f"g{i}"}
        for i in range(count)
    ]
    return scene(objects=objects, materials=materials, render={"max_depth": 64})


def no_nonfinite(_root: Path, run: Run) -> str:
    return "a NaN or infinite pixel" if "nan or infinite" in run.stderr.lower() else ""


MEDIA_CASES = [
    Case(
        "media-nested-deep",
        "64 nested glass spheres of mixed priorities, depth 64: the medium stack overflows, the ray budget bounds the tree",
        {"s.json": media_spheres(64, coincident=False)},
        RENDER,
        0,
        exists={"out.png": "png"},
        check=no_nonfinite,
    ),
    Case(
        "media-coincident-many",
        "64 glass spheres at the same place: one interface at a time, every walk bounded",
        {"s.json": media_spheres(64, coincident=True)},
        RENDER,
        0,
        exists={"out.png": "png"},
        check=no_nonfinite,
    ),
    Case(
        "fog-extreme",
        "height fog of density 3e38 with falloff 1e-30, through absorbing glass of sigma 3e38: no NaN",
        {"s.json": scene(
            materials={"g": dict(GLASS, absorption=3e38)},
            objects=[dict(SPHERE, material="g")],
            render={"fog": {"mode": "height", "density": 3e38, "base": 0, "falloff": 1e-30}},
        )},
        RENDER,
        0,
        exists={"out.png": "png"},
        check=no_nonfinite,
    ),
    Case(
        "attenuation-overflow",
        "attenuation_distance 1e-45: the absorption per unit length overflows a float",
        {"s.json": scene(
            materials={"g": dict(GLASS, attenuation_color=[0.5, 0.5, 0.5], attenuation_distance=1e-45)},
            objects=[dict(SPHERE, material="g")],
        )},
        RENDER,
        2,
        ["/materials/g/attenuation_distance", "overflows"],
        absent=["out.png"],
    ),
    Case(
        "priority-out-of-range",
        "a priority beyond an int32",
        {"s.json": scene(materials={"g": dict(GLASS, priority=1e12)}, objects=[dict(SPHERE, material="g")])},
        RENDER,
        2,
        ["/materials/g/priority"],
        absent=["out.png"],
    ),
]

REGRESS = ["regress", "suite", "--output-dir", "out"]

# --- the cases --------------------------------------------------------------------

CASES = [
    # Outputs onto special files.
    Case(
        "stats-char-device",
        "--stats names a private /dev/null (mknod 1,3): written in place, not replaced",
        {"s.json": scene(), "null.json": Node()},
        RENDER + ["--stats", "null.json"],
        0,
        same_type=["null.json"],
        exists={"out.png": "png"},
    ),
    Case(
        "stats-fifo-with-reader",
        "--stats names a FIFO someone reads: the JSON goes down the pipe",
        {"s.json": scene(), "pipe.json": Fifo()},
        RENDER + ["--stats", "pipe.json"],
        0,
        same_type=["pipe.json"],
        drain="pipe.json",
        drained_starts=b"{",
    ),
    Case(
        "output-fifo",
        "-o names a FIFO nobody reads: refused, not blocked on, not replaced",
        {"s.json": scene(), "f.png": Fifo()},
        ["render", "s.json", "-o", "f.png", "-q"],
        2,
        ["not a regular file"],
        same_type=["f.png"],
    ),
    Case(
        "output-char-device",
        "-o names a character device: refused, the node kept",
        {"s.json": scene(), "node.png": Node()},
        ["render", "s.json", "-o", "node.png", "-q"],
        2,
        ["not a regular file"],
        same_type=["node.png"],
    ),
    Case(
        "output-symlink",
        "-o names a symlink to an old image: the target replaced, the link kept",
        {"s.json": scene(), "real.png": png_solid(2, 2), "link.png": Link("real.png")},
        ["render", "s.json", "-o", "link.png", "-q"],
        0,
        same_type=["link.png"],
        changed=["real.png"],
        exists={"real.png": "png"},
    ),
    Case(
        "stats-symlink",
        "--stats names a symlink to an old file: the target replaced, the link kept",
        {"s.json": scene(), "real.json": OLD_JSON, "link.json": Link("real.json")},
        RENDER + ["--stats", "link.json"],
        0,
        same_type=["link.json"],
        changed=["real.json"],
        contains={"real.json": '"rays"'},
    ),
    Case(
        "output-dangling-symlink",
        "-o names a symlink to a missing file: the file is created, the link stays",
        {"s.json": scene(), "link.png": Link("new.png")},
        ["render", "s.json", "-o", "link.png", "-q"],
        0,
        same_type=["link.png"],
        exists={"new.png": "png"},
    ),
    Case(
        "output-symlink-loop",
        "-o names a symlink to itself: an error, the link kept",
        {"s.json": scene(), "loop.png": Link("loop.png")},
        ["render", "s.json", "-o", "loop.png", "-q"],
        (1, 2),
        same_type=["loop.png"],
    ),
    Case(
        "output-directory",
        "-o names a directory: an error, the directory and its contents kept",
        {"s.json": scene(), "dir.png": Dir(), "dir.png/keep.txt": "keep\n"},
        ["render", "s.json", "-o", "dir.png", "-q"],
        (1, 2),
        same_type=["dir.png"],
        same_bytes=["dir.png/keep.txt"],
    ),
    # A full disk (RLIMIT_FSIZE): the old output must survive.
    Case(
        "full-disk-png",
        "the PNG does not fit (16 KiB file size cap): exit 1, the old image kept",
        {"tex.png": png_noise(128), "s.json": textured_quad("tex.png", 256)}
        | {"out.png": png_solid(2, 2)},
        RENDER,
        1,
        ["cannot write"],
        same_bytes=["out.png"],
        fsize=16 << 10,
    ),
    Case(
        "full-disk-exr",
        "the EXR does not fit (16 KiB file size cap): exit 1, the old image kept",
        {"tex.png": png_noise(128), "s.json": textured_quad("tex.png", 256)}
        | {"out.exr": exr(2, 2)},
        ["render", "s.json", "-o", "out.exr", "-q"],
        1,
        ["cannot write"],
        same_bytes=["out.exr"],
        fsize=16 << 10,
    ),
    Case(
        "full-disk-stats",
        "the stats JSON does not fit (1 KiB file size cap): exit 1, the old file kept",
        {"s.json": scene(width=8, height=6), "st.json": OLD_JSON},
        RENDER + ["--stats", "st.json"],
        1,
        ["cannot write"],
        same_bytes=["st.json"],
        fsize=1 << 10,
    ),
    # Outputs that name inputs of the same run.
    Case(
        "stats-is-the-scene",
        "--stats names the scene file itself",
        {"s.json": scene()},
        RENDER + ["--stats", "s.json"],
        2,
        ["is an input"],
        same_bytes=["s.json"],
        absent=["out.png"],
    ),
    Case(
        "stats-symlink-to-scene",
        "--stats names a symlink to the scene file",
        {"s.json": scene(), "alias.json": Link("s.json")},
        RENDER + ["--stats", "alias.json"],
        2,
        ["is an input"],
        same_bytes=["s.json"],
        same_type=["alias.json"],
        absent=["out.png"],
    ),
    Case(
        "stats-hardlink-to-scene",
        "--stats names a hard link to the scene file (same inode)",
        {"s.json": scene(), "alias.json": HardLink("s.json")},
        RENDER + ["--stats", "alias.json"],
        2,
        ["is an input"],
        same_bytes=["s.json"],
        absent=["out.png"],
    ),
    Case(
        "output-is-the-texture",
        "-o names the texture the scene uses",
        {"tex.png": png_noise(8), "s.json": textured_sphere("tex.png")},
        ["render", "s.json", "-o", "tex.png", "-q"],
        2,
        ["is an input"],
        same_bytes=["tex.png"],
    ),
    Case(
        "stats-is-the-mesh",
        "--stats names the OBJ mesh the scene includes",
        {"quad.obj": QUAD_OBJ, "s.json": mesh_scene("quad.obj")},
        RENDER + ["--stats", "quad.obj"],
        2,
        ["is an input"],
        same_bytes=["quad.obj"],
        absent=["out.png"],
    ),
    Case(
        "output-is-the-environment",
        "-o names the --environment image",
        {"env.png": png_noise(16), "s.json": scene()},
        ["render", "s.json", "-o", "env.png", "--environment", "env.png", "-q"],
        2,
        ["is an input"],
        same_bytes=["env.png"],
    ),
    Case(
        "diff-output-is-input",
        "diff A B -o A would overwrite the reference",
        TWO_PNGS,
        ["diff", "a.png", "b.png", "-o", "a.png"],
        4,
        ["is an input"],
        same_bytes=["a.png"],
    ),
    # Partial images and temporary files.
    Case(
        "partial-not-ours-text",
        "--partial when OUT.partial.exr is a text file of someone else's",
        {"s.json": scene(), "out.partial.exr": "not an image, keep me\n"},
        RENDER + ["--partial"],
        2,
        ["not a partial image"],
        same_bytes=["out.partial.exr"],
    ),
    Case(
        "partial-not-ours-exr",
        "--partial when OUT.partial.exr is an ordinary render (no whitted.done)",
        {"s.json": scene(), "out.partial.exr": Made(PLAIN_EXR)},
        RENDER + ["--partial"],
        2,
        ["not a partial image"],
        same_bytes=["out.partial.exr"],
    ),
    Case(
        "stale-temp-removed",
        "a temporary file of a dead process (kill -9 mid-write) beside the output",
        {"s.json": scene(), "out.png": png_solid(2, 2), STALE_TEMP: b"\x89PNG half"},
        RENDER,
        0,
        absent=[STALE_TEMP],
        exists={"out.png": "png"},
        changed=["out.png"],
    ),
    Case(
        "live-temp-kept",
        "a temporary file of a live process (the runner) beside the output is not ours",
        {"s.json": scene(), LIVE_TEMP: b"\x89PNG being written"},
        RENDER,
        0,
        same_bytes=[LIVE_TEMP],
        exists={"out.png": "png"},
    ),
    # Corrupt and absurd textures.
    *[
        Case(
            f"texture-{kind}-{fmt}",
            f"{what} used from {where}",
            {name: data} | files,
            ["render", scene_file, "-o", "out.png", "-q"],
            2,
            [name],
            absent=["out.png"],
        )
        for kind, name, data, what in [
            ("garbage", "garbage.png", png_garbage_idat(), "a PNG with a garbage IDAT"),
            ("truncated", "half.png", png_truncated(), "a PNG cut in half"),
        ]
        for fmt, where, scene_file, files in [
            ("json", "a JSON material", "s.json", {"s.json": textured_sphere(name)}),
            ("obj", "an MTL map_Kd", "quad.obj", textured_obj(name)),
            ("gltf", "a glTF image uri", "s.gltf", {"s.gltf": gltf(image_uri=name)}),
        ]
    ],
    Case(
        "texture-huge-ihdr",
        "a 200-byte PNG texture whose IHDR declares 100000 x 100000",
        {"huge.png": png(4, 4, bytes(48), (100000, 100000))}
        | {"s.json": textured_sphere("huge.png")},
        RENDER,
        2,
        ["texture-size"],
    ),
    # Inputs that are not regular files.
    Case(
        "gltf-buffer-fifo",
        "a glTF buffer uri names a FIFO",
        {"buf.bin": Fifo(), "s.gltf": gltf(buffer_uri="buf.bin")},
        ["render", "s.gltf", "-o", "out.png", "-q"],
        2,
        ["not a regular file"],
        same_type=["buf.bin"],
    ),
    Case(
        "gltf-image-fifo",
        "a glTF image uri names a FIFO",
        {"img.png": Fifo(), "s.gltf": gltf(image_uri="img.png")},
        ["render", "s.gltf", "-o", "out.png", "-q"],
        2,
        ["not a regular file"],
        same_type=["img.png"],
    ),
    Case(
        "gltf-buffer-directory",
        "a glTF buffer uri names a directory",
        {"buf.bin": Dir(), "s.gltf": gltf(buffer_uri="buf.bin")},
        ["render", "s.gltf", "-o", "out.png", "-q"],
        2,
        [("not a regular file", "directory")],
    ),
    Case(
        "resume-fifo",
        "--resume when OUT.partial.exr is a FIFO",
        {"s.json": scene(), "out.partial.exr": Fifo()},
        RENDER + ["--resume"],
        2,
        ["not a regular file"],
        same_type=["out.partial.exr"],
    ),
    Case(
        "diff-fifo",
        "diff reads a FIFO as its reference",
        {"fifo.exr": Fifo(), "b.exr": exr(4, 4)},
        ["diff", "fifo.exr", "b.exr"],
        4,
        ["not a regular file"],
        same_type=["fifo.exr"],
    ),
    Case(
        "environment-fifo",
        "--environment names a FIFO",
        {"s.json": scene(), "env.exr": Fifo()},
        RENDER + ["--environment", "env.exr"],
        2,
        ["not a regular file"],
        same_type=["env.exr"],
    ),
    Case(
        "include-fifo",
        "a JSON include names a FIFO",
        {
            "p.json": Fifo(),
            "s.json": scene(objects=[{"type": "include", "file": "p.json"}]),
        },
        RENDER,
        2,
        ["not a regular file"],
        same_type=["p.json"],
    ),
    Case(
        "mtllib-fifo",
        "an OBJ's mtllib names a FIFO: a warning, the mesh drawn grey",
        {"m.mtl": Fifo(), "quad.obj": "mtllib m.mtl\n" + QUAD_OBJ},
        ["render", "quad.obj", "-o", "out.png", "-q"],
        0,
        ["warning", "m.mtl"],
        same_type=["m.mtl"],
        exists={"out.png": "png"},
    ),
    Case(
        "scene-is-directory",
        "the scene path is a directory",
        {"s.json": Dir()},
        RENDER,
        2,
        [("not a regular file", "directory")],
    ),
    Case(
        "texture-is-directory",
        "a material's texture names a directory",
        {"tex.png": Dir(), "s.json": textured_sphere("tex.png")},
        RENDER,
        2,
        [("not a regular file", "directory")],
    ),
    # Sizes declared in headers, checked before anything is allocated.
    Case(
        "diff-huge-exr",
        "diff of an EXR whose header declares a 100000 x 100000 data window",
        {"huge.exr": HUGE_EXR, "small.exr": exr(4, 4)},
        ["diff", "huge.exr", "small.exr"],
        4,
        ["image-size"],
    ),
    Case(
        "resume-huge-exr",
        "--resume from a partial image declaring 100000 x 100000",
        {"s.json": scene()}
        | {"out.partial.exr": exr(4, 4, declared=HUGE, partial=True)},
        RENDER + ["--resume"],
        2,
        ["out.partial.exr"],
        same_bytes=["out.partial.exr"],
    ),
    Case(
        "scene-sparse-20gb",
        "a 20 GiB (sparse) scene file",
        {"s.json": Sparse(20 << 30)},
        RENDER,
        2,
        ["file-mb"],
    ),
    Case(
        "gltf-glb-json-length-lies",
        "a GLB whose JSON chunk claims 2 GiB",
        {"lies.glb": glb_json_length_lies()},
        ["render", "lies.glb", "-o", "out.png", "-q"],
        2,
        ["lies.glb"],
    ),
    # Parsing.
    Case(
        "path-with-nul",
        'a mesh path "a.obj\\u0000.ply": the OS would open a.obj, the check sees .ply',
        {"a.obj": QUAD_OBJ, "s.json": mesh_scene("a.obj\0.ply")},
        RENDER,
        2,
        ["NUL"],
    ),
    Case(
        "json-duplicate-key",
        'a second "objects": [] would silently drop the scene',
        {"s.json": scene()[:-1] + ', "objects": []}'},
        RENDER,
        2,
        ["duplicate", "/objects"],
    ),
    Case(
        "obj-index-beyond-32-bits",
        "an OBJ face index 4294967299 (2^32 + 3) that would wrap to 3",
        {"q.obj": QUAD_OBJ.replace("f 1 2 3 4", "f 1 2 4294967299")},
        ["render", "q.obj", "-o", "out.png", "-q"],
        2,
        ["index"],
    ),
    # Expansion: small files that describe enormous scenes.
    Case(
        "gltf-node-dag",
        "41 glTF nodes, each listing the next twice: 2^40 visits to a POINTS leaf",
        {"dag.gltf": gltf_node_dag()},
        ["render", "dag.gltf", "-o", "out.png", "-q"],
        2,
        ["instances"],
    ),
    Case(
        "json-include-dag",
        "31 JSON files, each including the next twice: 2^30 spheres",
        include_chain(),
        ["render", "f0.json", "-o", "out.png", "-q"],
        2,
        ["instances"],
    ),
    Case(
        "gltf-accessor-reuse",
        "one 2^20-vertex accessor (no buffer view) used by 2000 primitives",
        {"reuse.gltf": gltf_accessor_reuse()},
        ["render", "reuse.gltf", "-o", "out.png", "-q"],
        2,
        ["vertices"],
    ),
    # Numbers beyond float.
    Case(
        "sphere-at-1e30",
        "a sphere centred at x = 1e30",
        {"s.json": scene(objects=[dict(SPHERE, center=[1e30, 0, 0])])},
        RENDER,
        2,
        [("float", "finite")],
    ),
    Case(
        "light-at-1e39",
        "a light at x = 1e39 (beyond float)",
        {"s.json": scene(lights=[dict(LIGHT, position=[1e39, 0, 0])])},
        RENDER,
        2,
        [("float", "finite")],
    ),
    Case(
        "light-intensity-1e308",
        "a light intensity of 1e308 (infinite as a float)",
        {"s.json": scene(lights=[dict(LIGHT, intensity=1e308)])},
        RENDER,
        2,
        [("float", "finite")],
    ),
    Case(
        "light-colour-1e39",
        "a light colour component of 1e39 (beyond float)",
        {"s.json": scene(lights=[dict(LIGHT, color=[1e39, 1, 1])])},
        RENDER,
        2,
        [("float", "finite")],
    ),
    Case(
        "material-colour-1e39",
        "a material's diffuse colour component of 1e39 (beyond float)",
        {
            "s.json": scene(
                materials={"m": {"diffuse": [1e39, 0.5, 0.5]}},
                objects=[dict(SPHERE, material="m")],
            )
        },
        RENDER,
        2,
        [("float", "finite")],
    ),
    Case(
        "far-sphere-warning",
        "the only object, a unit sphere at 1e12, cannot be hit at float precision",
        {
            "s.json": scene(
                objects=[dict(SPHERE, center=[1e12, 0, 0])],
                camera={"type": "perspective", "eye": [0, 0, 0], "look_at": [1, 0, 0]},
            )
        },
        RENDER,
        0,
        ["warning"],
    ),
    Case(
        "checker-size-zero-as-float",
        "a checker of size 1e-50 (0 as a float): no signal, no sanitizer report",
        {
            "s.json": scene(
                materials={"c": {"diffuse_checker": {"size": 1e-50}}},
                objects=[dict(SPHERE, material="c")],
            )
        },
        RENDER,
        (0, 2),
    ),
    # Performance cliffs inside the limits: each must finish in 10 s.
    Case(
        "ply-million-identical-triangles",
        "10^6 identical triangles in a binary PLY, 64 x 48",
        {"t.ply": ply_identical_triangles},
        ["render", "t.ply", "-o", "out.png", "-q", "--width", "64", "--height", "48"],
        0,
        exists={"out.png": "png"},
    ),
    Case(
        "nested-glass-spheres",
        "20 concentric reflective and refractive spheres at max_depth 64",
        {"s.json": nested_glass()},
        RENDER,
        0,
        exists={"out.png": "png"},
    ),
    Case(
        "obj-200k-vertex-face",
        "one OBJ face of 200,000 vertices (a circle) to triangulate",
        {"c.obj": obj_circle_face},
        ["render", "c.obj", "-o", "out.png", "-q"],
        0,
        exists={"out.png": "png"},
    ),
    Case(
        "nff-200k-vertex-polygon",
        "one NFF polygon of 200,000 vertices (a circle) to triangulate",
        {"c.nff": nff_circle_polygon},
        ["render", "c.nff", "-o", "out.png", "-q"],
        0,
        exists={"out.png": "png"},
    ),
    Case(
        "ply-200k-vertex-face",
        "one PLY face of 200,000 vertices (a circle) to triangulate",
        {"c.ply": ply_circle_face},
        ["render", "c.ply", "-o", "out.png", "-q"],
        0,
        exists={"out.png": "png"},
    ),
    # Signals while loading.
    *[
        Case(
            f"{name}-while-loading",
            f"{name.upper()} while a 1.5 M-triangle OBJ loads: out within 1 s",
            {"big.obj": obj_many_triangles},
            ["render", "big.obj", "-o", "out.png", "-q"],
            code,
            absent=["out.png"],
            interrupt=sig,
        )
        for name, sig, code in [
            ("sigterm", signal.SIGTERM, 143),
            ("sigint", signal.SIGINT, 130),
        ]
    ],
    Case(
        "stats-to-stdout-pipe",
        "--stats /dev/stdout with stdout a pipe (the link names pipe:[N]): written in place",
        {"s.json": scene()},
        ["render", "s.json", "-o", "out.png", "--stats", "/dev/stdout", "-q"],
        0,
        stdout=['"rays"'],
        exists={"out.png": "png"},
    ),
    Case(
        "stats-over-the-image",
        "-o x.exr --stats x.exr on a new path: both outputs would be one file",
        {"s.json": scene()},
        ["render", "s.json", "-o", "x.exr", "--stats", "x.exr", "-q"],
        2,
        stderr=["the same file"],
        absent=["x.exr"],
    ),
    Case(
        "sigint-while-writing",
        "SIGINT while the stats are written (to a FIFO nobody reads): out within 1 s",
        {"s.json": scene(), "stats.fifo": Fifo()},
        ["render", "s.json", "-o", "out.png", "--stats", "stats.fifo", "-q"],
        130,
        same_type=["stats.fifo"],
        exists={"out.png": "png"},
        interrupt=signal.SIGINT,
        interrupt_when="out.png",
    ),
    Case(
        "regress-sigterm",
        "SIGTERM to regress while its render runs: the render dies with it",
        {"suite/slow.json": scene(width=64, height=48, render={"spp": 65536})},
        REGRESS,
        143,
        interrupt=signal.SIGTERM,
        interrupt_when="out/logs/slow.log",
    ),
    # regress and diff.
    Case(
        "regress-timeout",
        "regress --timeout 1 on a scene that takes minutes (65536 spp)",
        {"suite/slow.json": scene(width=64, height=48, render={"spp": 65536})},
        REGRESS + ["--timeout", "1"],
        1,
        exists={"out/report.html": "file"},
        contains={"out/report.html": ("timeout", "timed out")},
    ),
    Case(
        "regress-same-stem",
        "a suite with x.json and x.nff: both are scenes",
        {
            "suite/x.json": scene(),
            "suite/x.nff": NFF,
            "suite/refs": Made(("regress", "suite", "--update", "--output-dir", "upd")),
        },
        REGRESS,
        0,
        check=count_runs(2),
    ),
    Case(
        "regress-corrupt-reference",
        "a suite whose reference is not an image: a failed row, a report",
        {"suite/x.json": scene(), "suite/refs/x.exr": b"not an EXR at all\n" * 8},
        REGRESS,
        1,
        stdout=["FAILED"],
        exists={"out/report.html": "file"},
    ),
    Case(
        "regress-huge-reference",
        "a suite whose reference declares 100000 x 100000: a failed row, a report",
        {"suite/x.json": scene(), "suite/refs/x.exr": HUGE_EXR},
        REGRESS,
        1,
        stdout=["FAILED"],
        exists={"out/report.html": "file"},
    ),
    Case(
        "diff-nan",
        "diff of an all-NaN EXR against another image must not pass",
        {"nan.exr": exr(8, 8, math.nan), "other.exr": exr(8, 8, 0.0)},
        ["diff", "nan.exr", "other.exr"],
        2,
        ["NaN"],
        messages_anywhere=True,
    ),
    Case(
        "diff-output-unwritable",
        "diff -o into a missing directory, images differing",
        TWO_PNGS,
        ["diff", "a.png", "b.png", "-o", "/nonexistent-dir/d.png"],
        4,
    ),
    Case(
        "diff-json-unwritable",
        "diff --json into a missing directory, images differing",
        TWO_PNGS,
        ["diff", "a.png", "b.png", "--json", "/nonexistent-dir/d.json"],
        4,
    ),
]

CASES += MEDIA_CASES
