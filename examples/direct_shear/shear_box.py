# SPDX-License-Identifier: GPL-2.0-or-later
"""The direct-shear box of run_direct_shear.py: the STL meshes of its two halves and
the platen, and each specimen's loose column of random, non-overlapping particles.
Lengths in metres, from the scene's geometry (run_direct_shear.scene_geometry)."""
import math
import os
import random

PACKING_GUESS = 0.6        # sizes the particle count for a sample of 2 x lower_height
POURING_FRACTION = 0.3     # solid fraction of the random column the particles fall from


def write_stl(path, name, triangles):
    with open(path, "w") as handle:
        handle.write("solid %s\n" % name)
        for triangle in triangles:
            handle.write(" facet normal 0 0 0\n  outer loop\n")
            for vertex in triangle:
                handle.write("   vertex %.9g %.9g %.9g\n" % vertex)
            handle.write("  endloop\n endfacet\n")
        handle.write("endsolid %s\n" % name)


def rectangle(a, b, c, d):
    """Two triangles of the quadrilateral a-b-c-d (corners in order)."""
    return [(a, b, c), (a, c, d)]


def box_walls(length, z0, z1):
    """The four side walls of a square box over [0, length]^2, from z0 to z1."""
    walls = []
    for (x0, y0), (x1, y1) in (((0, 0), (length, 0)), ((length, 0), (length, length)),
                               ((length, length), (0, length)), ((0, length), (0, 0))):
        walls += rectangle((x0, y0, z0), (x1, y1, z0), (x1, y1, z1), (x0, y0, z1))
    return walls


def flange(length, width, z):
    """Horizontal ring at height z from the box rim outwards by `width`."""
    inner = [(0, 0), (length, 0), (length, length), (0, length)]
    outer = [(-width, -width), (length + width, -width), (length + width, length + width),
             (-width, length + width)]
    ring = []
    for k in range(4):
        i0, i1, o0, o1 = inner[k], inner[(k + 1) % 4], outer[k], outer[(k + 1) % 4]
        ring += rectangle(i0 + (z,), o0 + (z,), o1 + (z,), i1 + (z,))
    return ring


def sample_solid(scene):
    """Particle volume (m^3) of a sample 2 x lower_height high at PACKING_GUESS."""
    return PACKING_GUESS * scene["box_length"] ** 2 * 2 * scene["lower_height"]


def column_height(scene):
    """Height (m) of the loose column, at POURING_FRACTION, the particles fall from."""
    return sample_solid(scene) / (POURING_FRACTION * scene["box_length"] ** 2)


def random_particles(scene, seed):
    """Non-overlapping particles at random places (random sequential addition)
    in a column over the box floor, loose enough to place quickly, with
    diameters uniform in (1 +- s) d or in equal numbers of (1 - s) d, d, (1 + s) d."""
    rng = random.Random(seed)
    d, spread = scene["particle_diameter"], scene["size_spread"]
    d_min, d_max = d * (1 - spread), d * (1 + spread)
    length = scene["box_length"]
    if scene["size_distribution"] == "three_sizes":
        sizes = (d_min, d, d_max)
        draw = lambda: rng.choice(sizes)  # noqa: E731
        mean_cube = sum(x ** 3 for x in sizes) / 3
    else:
        draw = lambda: rng.uniform(d_min, d_max)  # noqa: E731
        mean_cube = (d_max ** 4 - d_min ** 4) / (4 * (d_max - d_min)) if spread > 0 else d ** 3  # E[d^3]
    count = int(round(sample_solid(scene) / (math.pi / 6 * mean_cube)))
    height = column_height(scene)
    cells = {}  # (i, j, k) of a d_max grid -> particles whose centre lies in it
    particles = []
    while len(particles) < count:
        diameter = draw()
        r = 0.5 * diameter
        centre = (rng.uniform(r, length - r), rng.uniform(r, length - r), rng.uniform(r, height - r))
        cell = tuple(int(x // d_max) for x in centre)
        near = (other for di in (-1, 0, 1) for dj in (-1, 0, 1) for dk in (-1, 0, 1)
                for other in cells.get((cell[0] + di, cell[1] + dj, cell[2] + dk), ()))
        if any(sum((a - b) ** 2 for a, b in zip(centre, o[1])) < (r + 0.5 * o[0]) ** 2 for o in near):
            continue
        particles.append((diameter, centre))
        cells.setdefault(cell, []).append(particles[-1])
    return particles


def write_data(path, particles, domain, density):
    with open(path, "w") as handle:
        handle.write("direct-shear particles (run_direct_shear.py)\n\n%d atoms\n2 atom types\n\n"
                     % len(particles))
        for axis, (lo, hi) in zip("xyz", domain):
            handle.write("%.9g %.9g %slo %shi\n" % (lo, hi, axis, axis))
        handle.write("\nAtoms\n\n")
        for tag, (diameter, (x, y, z)) in enumerate(particles, 1):
            handle.write("%d 1 %.9g %.9g %.9g %.9g %.9g\n" % (tag, diameter, density, x, y, z))


def box_top(scene):
    """Height (m) of the box walls: a particle above the column."""
    return column_height(scene) + scene["particle_diameter"]


def flange_width(scene):
    """The flanges cover the strip of either half left open as they slide apart."""
    return scene["shear_distance"] + 2 * scene["particle_diameter"]


def write_box(work, scene):
    """The STL meshes of the lower and upper half and the platen."""
    length, lower = scene["box_length"], scene["lower_height"]
    ring, top = flange_width(scene), box_top(scene)
    write_stl(os.path.join(work, "lower_box.stl"), "lowerBox",
              rectangle((0, 0, 0), (length, 0, 0), (length, length, 0), (0, length, 0))
              + box_walls(length, 0, lower) + flange(length, ring, lower))
    write_stl(os.path.join(work, "upper_box.stl"), "upperBox",
              box_walls(length, lower, top) + flange(length, ring, lower))
    far = length + ring + scene["shear_distance"]
    write_stl(os.path.join(work, "platen.stl"), "platen",
              rectangle((-ring, -ring, 0), (far, -ring, 0), (far, length + ring, 0), (-ring, length + ring, 0)))


def make_specimen(work, scene, seed, density):
    """A specimen's folder with its loose particle column; its particle count and
    solid volume (m^3)."""
    folder = os.path.join(work, "specimen_%d" % seed)
    os.makedirs(folder)
    particles = random_particles(scene, seed)
    length, d, ring = scene["box_length"], scene["particle_diameter"], flange_width(scene)
    domain = [(-ring - d, length + ring + scene["shear_distance"] + d), (-ring - d, length + ring + d),
              (-d, box_top(scene) + d)]
    write_data(os.path.join(folder, "particles.data"), particles, domain, density)
    return {"seed": seed, "dir": folder, "count": len(particles),
            "solid": sum(math.pi / 6 * p[0] ** 3 for p in particles)}
