#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""STL files of tillage tools: reading (ASCII and binary), the checks a tool
must pass before a LIGGGHTS run, writing, and a 3-D picture.

    python3 examples/tool_stl.py FILE.stl [--units m|mm|in] [--png OUT.png]

checks FILE.stl as examples/run_tillage.py --tool would (one line on stderr
and exit status 2 if it is refused), prints its size, and with --png draws it
(matplotlib 3-D). examples/tool_scene.py places the tools and builds the rig."""
import argparse
import math
import os
import re
import struct
import sys

from soil_tools import SoilError, run_main

UNITS = {"m": 1.0, "mm": 1e-3, "in": 0.0254}
# What fix mesh/surface refuses (Debian's LIGGGHTS 3.8, surface_mesh_I.h, multi_node_mesh.h):
# nodes closer than its precision merge; a triangle whose smallest angle is below
# acos(1 - curvature) with the default curvature 1e-5 stops the run; so do duplicate
# triangles and triangles with more than 5 edge neighbours.
LIGGGHTS_PRECISION_M = 1e-8
LIGGGHTS_SMALLEST_ANGLE_DEG = math.degrees(math.acos(1.0 - 1e-5))
LIGGGHTS_EDGE_NEIGHBOURS = 5
# A soil-bin tool is between a centimetre and a few metres in its largest extent.
PLAUSIBLE_EXTENT_M = (0.01, 5.0)
BINARY_HEADER, BINARY_FACET = 84, 50
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:nan|inf)"
ASCII_VERTEX = re.compile(r"^vertex\s+(%s)\s+(%s)\s+(%s)$" % (NUMBER, NUMBER, NUMBER), re.I)


def read_stl(path):
    """The facets of an ASCII or binary STL as a list of three (x, y, z) tuples each,
    in the file's units; an empty, truncated or malformed file is a SoilError."""
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except OSError as failure:
        raise SoilError("tool file %s cannot be read: %s" % (path, failure.strerror))
    if not data.strip():
        raise SoilError("tool file %s is empty" % path)
    if len(data) >= BINARY_HEADER:
        count = struct.unpack_from("<I", data, 80)[0]
        if len(data) == BINARY_HEADER + BINARY_FACET * count:
            if count == 0:
                raise SoilError("tool file %s is a binary STL without facets" % path)
            return [tuple(struct.unpack_from("<3f", data, BINARY_HEADER + BINARY_FACET * k + 12 + 12 * n)
                          for n in range(3)) for k in range(count)]
    if data.lstrip()[:5].lower() == b"solid" and b"\0" not in data[:BINARY_HEADER]:
        return read_ascii(path, data.decode("latin-1"))
    if len(data) < BINARY_HEADER:
        raise SoilError("tool file %s is truncated: %d bytes, shorter than a binary STL's 84-byte header"
                        % (path, len(data)))
    count = struct.unpack_from("<I", data, 80)[0]
    raise SoilError("tool file %s: its binary header gives %d facets, which need %d bytes, but it has %d "
                    "(truncated or not an STL)" % (path, count, BINARY_HEADER + BINARY_FACET * count, len(data)))


def read_ascii(path, text):
    facets, loop, in_facet, ended = [], None, False, False
    for number, raw in enumerate(text.splitlines(), 1):
        line = " ".join(raw.split())
        word = line.split(" ", 1)[0].lower()
        where = "tool file %s, line %d" % (path, number)
        if not line or word == "solid" or ended:
            if ended and line:
                raise SoilError("%s: text after endsolid" % where)
            continue
        if word == "facet":
            if in_facet:
                raise SoilError("%s: facet inside a facet (a missing endfacet)" % where)
            in_facet = True
        elif word == "outer":
            loop = []
        elif word == "vertex":
            match = ASCII_VERTEX.match(line)
            if loop is None or not match:
                raise SoilError("%s: %r is not a vertex of three numbers inside an outer loop" % (where, raw.strip()))
            loop.append(tuple(float(v) for v in match.groups()))
        elif word == "endloop":
            if loop is None or len(loop) != 3:
                raise SoilError("%s: a loop of %d vertices (a facet has 3)" % (where, len(loop or [])))
            facets.append(tuple(loop))
            loop = None
        elif word == "endfacet":
            in_facet = False
        elif word == "endsolid":
            ended = True
        else:
            raise SoilError("%s: unknown keyword %r" % (where, word))
    if not ended or in_facet:
        raise SoilError("tool file %s is truncated: %s" % (
            path, "no endsolid after %d facets" % len(facets) if not in_facet else "it ends inside a facet"))
    if not facets:
        raise SoilError("tool file %s has no facets" % path)
    return facets


def scaled(facets, factor):
    return [tuple(tuple(factor * c for c in v) for v in facet) for facet in facets]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def facet_normal_area(facet):
    """(unit normal by the winding, area) of a facet."""
    n = cross(sub(facet[1], facet[0]), sub(facet[2], facet[0]))
    length = norm(n)
    return (tuple(c / length for c in n) if length > 0 else (0.0, 0.0, 0.0)), 0.5 * length


def smallest_angle_deg(facet):
    angles = []
    for i in range(3):
        u, v = sub(facet[(i + 1) % 3], facet[i]), sub(facet[(i + 2) % 3], facet[i])
        angles.append(math.degrees(math.atan2(norm(cross(u, v)), sum(p * q for p, q in zip(u, v)))))
    return min(angles)


def node_key(vertex):
    """Vertices closer than LIGGGHTS' precision are one node."""
    return tuple(round(c / LIGGGHTS_PRECISION_M) for c in vertex)


def check_facets(facets, path):
    """Refuses what LIGGGHTS would refuse or choke on (facets in m): non-finite or
    degenerate facets, slivers, duplicates, edges of too many facets. Returns the
    number of open edges (0: closed; LIGGGHTS accepts open sheets)."""
    edges, seen = {}, {}
    for k, facet in enumerate(facets, 1):
        where = "tool file %s, facet %d" % (path, k)
        if not all(math.isfinite(c) for v in facet for c in v):
            raise SoilError("%s has a non-finite vertex %s" % (where, list(facet)))
        nodes = [node_key(v) for v in facet]
        shortest = min(norm(sub(facet[i], facet[(i + 1) % 3])) for i in range(3))
        if len(set(nodes)) < 3 or shortest < LIGGGHTS_PRECISION_M or facet_normal_area(facet)[1] == 0.0:
            raise SoilError("%s is degenerate (an edge of %.3g m, area %.3g m^2; LIGGGHTS merges nodes closer "
                            "than %g m)" % (where, shortest, facet_normal_area(facet)[1], LIGGGHTS_PRECISION_M))
        angle = smallest_angle_deg(facet)
        if angle < LIGGGHTS_SMALLEST_ANGLE_DEG:
            raise SoilError("%s is a sliver: its smallest angle %.3g deg is below the %.3g deg LIGGGHTS' fix "
                            "mesh/surface refuses (curvature 1e-5): remesh the tool" % (where, angle,
                                                                                        LIGGGHTS_SMALLEST_ANGLE_DEG))
        key = tuple(sorted(nodes))
        if key in seen:
            raise SoilError("%s duplicates facet %d (LIGGGHTS refuses duplicate elements)" % (where, seen[key]))
        seen[key] = k
        for i in range(3):
            edges.setdefault(tuple(sorted((nodes[i], nodes[(i + 1) % 3]))), []).append(k)
    neighbours = [0] * (len(facets) + 1)
    for owners in edges.values():
        for k in owners:
            neighbours[k] += len(owners) - 1
    for k, count in enumerate(neighbours):
        if count > LIGGGHTS_EDGE_NEIGHBOURS:
            raise SoilError("tool file %s, facet %d shares its edges with %d facets; LIGGGHTS allows %d (edges of "
                            "more than two facets)" % (path, k, count, LIGGGHTS_EDGE_NEIGHBOURS))
    return sum(1 for owners in edges.values() if len(owners) == 1)


def extent(facets):
    """((x, y, z) lowest, (x, y, z) highest) over the vertices."""
    return (tuple(min(v[d] for f in facets for v in f) for d in range(3)),
            tuple(max(v[d] for f in facets for v in f) for d in range(3)))


def check_units(facets, units, path):
    """Refuses a tool whose size is implausible in the units given, naming the unit
    that would make it plausible."""
    lo, hi = extent(facets)
    largest = max(h - l for l, h in zip(lo, hi))
    low, high = PLAUSIBLE_EXTENT_M
    if low <= largest <= high:
        return
    others = [u for u in UNITS if u != units and low <= largest * UNITS[u] / UNITS[units] <= high]
    hint = " did you mean --tool-units %s?" % others[0] if others else " check --tool-units"
    raise SoilError("tool file %s is %.4g m across in --tool-units %s, outside the %g-%g m of a soil-bin "
                    "tool:%s" % (path, largest, units, low, high, hint))


def load(path, units="m"):
    """Facets in m of a checked tool file, and its open edge count."""
    if units not in UNITS:
        raise SoilError("--tool-units must be one of %s (got %r)" % (", ".join(UNITS), units))
    raw = read_stl(path)
    if not all(math.isfinite(c) for f in raw for v in f for c in v):
        check_facets(raw, path)  # names the facet
    facets = scaled(raw, UNITS[units])
    check_units(facets, units, path)
    return facets, check_facets(facets, path)


def write_ascii(path, facets, name):
    """ASCII STL (coordinates in m) for LIGGGHTS' fix mesh/surface."""
    with open(path, "w") as out:
        out.write("solid %s\n" % name)
        for facet in facets:
            out.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % facet_normal_area(facet)[0])
            for v in facet:
                out.write("      vertex %.12g %.12g %.12g\n" % v)
            out.write("    endloop\n  endfacet\n")
        out.write("endsolid %s\n" % name)


def write_binary(path, facets, header=b"binary STL"):
    with open(path, "wb") as out:
        out.write(header.ljust(80, b" ")[:80] + struct.pack("<I", len(facets)))
        for facet in facets:
            out.write(struct.pack("<3f", *facet_normal_area(facet)[0]))
            for v in facet:
                out.write(struct.pack("<3f", *v))
            out.write(b"\0\0")


def draw(facets, png, title):
    """A shaded 3-D picture of the facets (m), equal axes."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    except ImportError:
        raise SoilError("the picture needs matplotlib: install python3-matplotlib")
    figure = plt.figure(figsize=(6, 5))
    axes = figure.add_subplot(projection="3d")
    light = (0.4, -0.5, 0.75)
    shades = [0.35 + 0.55 * max(0.0, sum(n * l for n, l in zip(facet_normal_area(f)[0], light))) for f in facets]
    axes.add_collection3d(Poly3DCollection(facets, facecolors=[(0.3 * s, 0.45 * s, 0.8 * s) for s in shades],
                                           edgecolors=(0, 0, 0, 0.25), linewidths=0.3))
    lo, hi = extent(facets)
    half = 0.5 * max(h - l for l, h in zip(lo, hi))
    for d, limits in enumerate((axes.set_xlim, axes.set_ylim, axes.set_zlim)):
        centre = 0.5 * (lo[d] + hi[d])
        limits(centre - half, centre + half)
    axes.set_box_aspect((1, 1, 1))
    axes.set_xlabel("x, travel (m)")
    axes.set_ylabel("y (m)")
    axes.set_zlabel("z (m)")
    axes.view_init(elev=20, azim=-125)
    axes.set_title(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(png, dpi=110)
    plt.close(figure)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("stl")
    parser.add_argument("--units", default="m", help="m, mm or in (default m)")
    parser.add_argument("--png", help="draw the tool into this PNG")
    parser.add_argument("--title", help="the picture's title (default: the file name)")
    args = parser.parse_args(argv)
    facets, open_edges = load(args.stl, args.units)
    lo, hi = extent(facets)
    print("%s: %d facets, %s; x %.4g to %.4g m, y %.4g to %.4g m, z %.4g to %.4g m"
          % (args.stl, len(facets), "closed" if open_edges == 0 else "%d open edges" % open_edges,
             lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))
    if args.png:
        draw(facets, args.png, args.title or os.path.basename(args.stl))
    return 0


if __name__ == "__main__":
    sys.exit(run_main("tool_stl.py", main))
