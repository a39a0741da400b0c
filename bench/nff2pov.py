#!/usr/bin/env python3
"""Convert an NFF scene (the SPD's format) to POV-Ray 3.7 scene language, with
the shading whitted's NFF loader gives it (src/scene/io/nff_loader.cpp), so the
two renderers trace the same scene for bench/povray.sh.

Mapping: camera from/at/up/angle (square images: the angle is horizontal and
vertical); lights and ambient at sqrt(n) / (2 n) each (the SPD Readme); `f r g b
Kd Ks Shine T ior` -> pigment r g b (transmit T), diffuse Kd, ambient colour
(the ambient term is colour x ambient light), phong Ks with phong_size Shine,
reflection Ks, ior; spheres; cones and cylinders open (NFF has no caps);
triangles and quads (split along the shorter diagonal, as whitted does) in one
mesh per material, larger polygons as POV polygons (even-odd, like whitted's
ear clipping for simple polygons); `pp` patches as smooth triangles.
`max_trace_level 5`, `adc_bailout 0`, as the SPD rules ask.

Usage: nff2pov.py SCENE.nff OUT.pov
"""
import math
import sys


def fmt(v):
    return "<%s>" % ",".join(repr(float(x)) for x in v)


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    words = []
    with open(sys.argv[1]) as f:
        for line in f:
            line = line.split("#", 1)[0]
            words.extend(line.split())
    pos = 0

    def word():
        nonlocal pos
        pos += 1
        return words[pos - 1]

    def num():
        return float(word())

    def vec():
        return [num(), num(), num()]

    cam = {"from": [0, 0, 1], "at": [0, 0, 0], "up": [0, 1, 0], "angle": 45.0}
    background = [0, 0, 0]
    lights, out_objects = [], []
    materials = []  # POV texture/interior text per `f`
    mesh = {}  # material index -> list of triangle lines
    current = -1

    def emit_tri(m, a, b, c, na=None, nb=None, nc=None):
        if na is None:
            mesh.setdefault(m, []).append("triangle{%s,%s,%s}" % (fmt(a), fmt(b), fmt(c)))
        else:
            mesh.setdefault(m, []).append(
                "smooth_triangle{%s,%s,%s,%s,%s,%s}" % (fmt(a), fmt(na), fmt(b), fmt(nb), fmt(c), fmt(nc)))

    while pos < len(words):
        w = word()
        if w == "v":
            continue
        if w in ("from", "at", "up"):
            cam[w] = vec()
        elif w == "angle":
            cam["angle"] = num()
        elif w == "hither":
            num()
        elif w == "resolution":
            num(), num()
        elif w == "b":
            background = vec()
        elif w == "l":
            p = vec()
            colour = [1.0, 1.0, 1.0]
            if pos < len(words) and _is_number(words[pos]):
                colour = vec()
            lights.append((p, colour))
        elif w == "f":
            c = vec()
            kd, ks, shine, t, ior = num(), num(), num(), num(), num()
            t = max(0.0, t)
            interior = "interior{ior %r}" % (ior if t > 0 and ior > 0 else 1.0)
            materials.append(
                "texture{pigment{rgbt<%r,%r,%r,%r>} finish{ambient rgb<%r,%r,%r> diffuse %r phong %r phong_size %r reflection{%r}}} %s"
                % (c[0], c[1], c[2], t, c[0], c[1], c[2], kd, ks, max(0.0, shine), ks, interior))
            current = len(materials) - 1
        elif w == "s":
            c = vec()
            r = abs(num())
            out_objects.append((current, "sphere{%s,%r}" % (fmt(c), r)))
        elif w == "c":
            base = vec()
            br = abs(num())
            apex = vec()
            ar = abs(num())
            if br == ar:
                out_objects.append((current, "cylinder{%s,%s,%r open}" % (fmt(base), fmt(apex), br)))
            else:
                out_objects.append((current, "cone{%s,%r,%s,%r open}" % (fmt(base), br, fmt(apex), ar)))
        elif w in ("p", "pp"):
            n = int(word())
            pts, normals = [], []
            for _ in range(n):
                pts.append(vec())
                if w == "pp":
                    normals.append(vec())
            if w == "pp" and n >= 3:
                for i in range(1, n - 1):
                    emit_tri(current, pts[0], pts[i], pts[i + 1], normals[0], normals[i], normals[i + 1])
            elif n == 3:
                emit_tri(current, *pts)
            elif n == 4:
                d02, d13 = sub(pts[2], pts[0]), sub(pts[3], pts[1])
                if dot(d02, d02) <= dot(d13, d13):
                    emit_tri(current, pts[0], pts[1], pts[2])
                    emit_tri(current, pts[0], pts[2], pts[3])
                else:
                    emit_tri(current, pts[0], pts[1], pts[3])
                    emit_tri(current, pts[1], pts[2], pts[3])
            else:
                closed = pts + [pts[0]]
                out_objects.append((current, "polygon{%d,%s}" % (len(closed), ",".join(fmt(p) for p in closed))))
        else:
            sys.exit("%s: unknown NFF entity '%s'" % (sys.argv[1], w))

    share = math.sqrt(max(1, len(lights))) / (2 * max(1, len(lights)))
    with open(sys.argv[2], "w") as o:
        o.write("// converted from %s by bench/nff2pov.py\n#version 3.7;\n" % sys.argv[1])
        o.write("global_settings{assumed_gamma 1.0 max_trace_level 5 adc_bailout 0 ambient_light rgb %r}\n" % share)
        o.write("background{rgb%s}\n" % fmt(background))
        # NFF is right-handed; POV-Ray left-handed unless `right` points to -x.
        o.write("camera{perspective location %s sky %s up %s right -x angle %r look_at %s}\n"
                % (fmt(cam["from"]), fmt(cam["up"]), fmt(cam["up"]), cam["angle"], fmt(cam["at"])))
        for p, c in lights:
            o.write("light_source{%s color rgb<%r,%r,%r>}\n" % (fmt(p), c[0] * share, c[1] * share, c[2] * share))
        for i, m in enumerate(materials):
            o.write("#declare M%d = %s\n" % (i, m.replace("texture{", "material{texture{", 1) + "}"))
        for m, tris in mesh.items():
            o.write("mesh{\n%s\nmaterial{M%d}}\n" % ("\n".join(tris), m))
        for m, obj in out_objects:
            o.write("%s material{M%d}}\n" % (obj[:-1], m))


def _is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


if __name__ == "__main__":
    main()
