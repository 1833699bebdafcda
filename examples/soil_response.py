#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""What the blade did to the soil, from the particle positions at the start
and at the end of the cut (soil_positions.dump, two snapshots matched by atom
id): the furrow's cross-section at stations behind the blade, the heave, the
forward and lateral throw, the rupture distance ahead of the cutting edge
beside the UEE's, as CSV files and PNG pictures, and on request a VTK file of
the displacement. Definitions, units and thresholds: examples/README.md,
"Soil response". examples/run_tillage.py calls analyse() after each cut.

Axes as in the deck: +x travel, bin x in [0, L], y in [-W/2, W/2], soil
surface at z = H; the blade centred at y = 0."""
import csv
import math
import os
from dataclasses import dataclass

import numpy as np

MOVED_DIAMETERS = 0.5      # moved: displacement above 0.5 d
SURFACE_DIAMETERS = 0.25   # furrow: surface lowered by more than 0.25 d
FURROW_GAP_CELLS = 2       # the furrow spans up to two cells of soil standing in it, to
                           # surface lowered by more than D/2 beyond
RUPTURE_RISE_DIAMETERS = 0.1   # failed soil ahead: surface risen by more than 0.1 d over the blade's
                               # width (intact soil rises elastically by well under 0.03 d)
RESTING_SPEED_FRACTION = 0.05  # resting soil: slower than 5% of the blade speed
STATIONS = 5
# The furrow profile's y cell (m); None: one particle diameter d, and the furrow threshold
# SURFACE_DIAMETERS d. A study comparing particle sizes sets one cell for all of them, so
# that the grid and the threshold in metres are the same at every size.
FURROW_CELL_M = None
LAYERS_PER_DEPTH = 5       # coloured layers of D/5 in the side section


class ResponseError(Exception):
    pass


@dataclass
class Scene:
    """Geometry of the cut, SI units; edge_x is the cutting edge at the end."""
    bin_length: float
    bin_width: float
    soil_depth: float
    diameter: float
    largest_diameter: float
    blade_width: float
    blade_depth: float
    rake_deg: float
    thickness: float
    clearance: float
    blade_speed: float
    edge_x: float
    packing: float
    start_edge_x: float = 0.0     # cutting edge at the start of the cut
    steady_start_x: float = 0.0   # edge position where the steady window starts
    tool_outline: list = None     # a tool's (x, z) side outline at the start; None: the blade plate


@dataclass
class Snapshots:
    """Particles present in both snapshots, by id: start and end positions (n x 3),
    end velocity (n x 3), radius (n)."""
    ids: np.ndarray
    start: np.ndarray
    end: np.ndarray
    velocity: np.ndarray
    radius: np.ndarray

    def displacement(self):
        return self.end - self.start

    def volume(self):
        return 4.0 / 3.0 * math.pi * self.radius ** 3


def read_dump(path):
    """The snapshots of a LIGGGHTS `dump custom` text file: [{column: array}]."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    snapshots, k = [], 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF ATOMS"):
            count = int(lines[k + 1])
            k += 2
        elif lines[k].startswith("ITEM: ATOMS"):
            columns = lines[k].split()[2:]
            table = np.array([row.split() for row in lines[k + 1:k + 1 + count]], dtype=float)
            table = table.reshape(count, len(columns))
            snapshots.append({name: table[:, j] for j, name in enumerate(columns)})
            k += 1 + count
        else:
            k += 1
    return snapshots


def match_snapshots(path):
    """Start (first) and end (last) snapshot of path, matched by atom id."""
    snapshots = read_dump(path)
    if len(snapshots) < 2:
        raise ResponseError("%s holds %d snapshot(s), not the start and the end of the cut"
                            % (path, len(snapshots)))
    first, last = snapshots[0], snapshots[-1]
    ids, in_first, in_last = np.intersect1d(first["id"], last["id"], return_indices=True)

    def columns(snapshot, names, rows):
        return np.column_stack([snapshot[name][rows] for name in names])
    return Snapshots(ids.astype(int), columns(first, "xyz", in_first), columns(last, "xyz", in_last),
                     columns(last, ("vx", "vy", "vz"), in_last), last["radius"][in_last])


def surface_tops(points, radius, x_edges, y_edges):
    """Surface height (m) of each (x, y) cell: the highest particle top z + r whose
    centre lies in the cell; 0 (the floor) for a cell without particles."""
    ix = np.searchsorted(x_edges, points[:, 0], side="right") - 1
    iy = np.searchsorted(y_edges, points[:, 1], side="right") - 1
    inside = (ix >= 0) & (ix < len(x_edges) - 1) & (iy >= 0) & (iy < len(y_edges) - 1)
    tops = np.full((len(x_edges) - 1, len(y_edges) - 1), -np.inf)
    np.maximum.at(tops, (ix[inside], iy[inside]), points[inside, 2] + radius[inside])
    tops[np.isinf(tops)] = 0.0
    return tops


def cell_edges(lo, hi, size):
    """Edges of equal cells of about `size` from lo to hi."""
    return np.linspace(lo, hi, max(1, int(round((hi - lo) / size))) + 1)


def run_edge(lowered, deep, start, step):
    """The last furrow cell reached from start going by step (+1 or -1): lowered
    cells in a row, and across up to FURROW_GAP_CELLS other cells (a clod in the
    furrow, a slab arching over it) when the surface beyond is deep again."""
    edge, gap, k = start, 0, start + step
    while 0 <= k < len(lowered) and gap <= FURROW_GAP_CELLS:
        if (deep if gap else lowered)[k]:
            edge, gap = k, 0
        else:
            gap += 1
        k += step
    return edge


def furrow_metrics(y_centres, change, half_width, threshold, deep):
    """Furrow of one cross-section from the surface change h_after - h_before (m)
    per y cell: the cells lowered by more than threshold around the lowered cell
    nearest the blade centre (within the blade's half width); across a gap only
    to cells lowered by more than deep (m)."""
    dy = y_centres[1] - y_centres[0]
    lowered = change < -threshold
    candidates = np.flatnonzero(lowered & (np.abs(y_centres) <= half_width))
    if candidates.size == 0:  # no furrow: the ridges are the highest rise on either side of the centre
        left = int(np.argmin(np.abs(y_centres)))
        right = left - 1
    else:
        centre = candidates[np.argmin(np.abs(y_centres[candidates]))]
        left, right = (run_edge(lowered, change < -deep, centre, step) for step in (-1, 1))
    furrow = np.maximum(-change[left:right + 1], 0.0)
    return {"furrow_width_m": furrow.size * dy,
            "furrow_depth_m": float(furrow.max()) if furrow.size else 0.0,
            "furrow_area_m2": float(furrow.sum() * dy),
            "ridge_left_m": max(0.0, float(change[:left].max())) if left > 0 else 0.0,
            "ridge_right_m": max(0.0, float(change[right + 1:].max())) if right < len(change) - 1 else 0.0}


def station_edges(scene):
    """Stations: up to STATIONS equal contiguous slices of x, each at least one
    particle diameter long, from two largest particles off the back wall to one
    behind the blade's rearmost point at the end of the cut (the top of its back)."""
    lo = 2.0 * scene.largest_diameter
    hi = blade_side_outline(scene)[:, 0].min() - scene.largest_diameter
    count = min(STATIONS, int((hi - lo) / scene.diameter))
    if count < 1:
        raise ResponseError("no room for a furrow station of one particle diameter between x = %.3f m and "
                            "the blade's back at x = %.3f m: lengthen cutLength" % (lo, hi))
    return np.linspace(lo, hi, count + 1)


def disturbed_area(snap, scene, moved, x_lo, x_hi):
    """Cross-sectional area (m^2) of the soil moved in a slice: its share of the
    slice's particle volume (by start position) times the bin section W H."""
    in_slice = (snap.start[:, 0] >= x_lo) & (snap.start[:, 0] < x_hi)
    volume = snap.volume()
    return float(volume[in_slice & moved].sum() / volume[in_slice].sum() * scene.bin_width * scene.soil_depth)


def furrow_stations(snap, scene):
    """Per station: the before/after surface profiles and the furrow metrics."""
    x_edges = station_edges(scene)
    cell = FURROW_CELL_M or scene.diameter
    y_edges = cell_edges(-0.5 * scene.bin_width, 0.5 * scene.bin_width, cell)
    y_centres = 0.5 * (y_edges[1:] + y_edges[:-1])
    resting = np.linalg.norm(snap.velocity, axis=1) < RESTING_SPEED_FRACTION * scene.blade_speed
    before = surface_tops(snap.start, snap.radius, x_edges, y_edges)
    after = surface_tops(snap.end[resting], snap.radius[resting], x_edges, y_edges)
    moved = np.linalg.norm(snap.displacement(), axis=1) > MOVED_DIAMETERS * scene.diameter
    rows = []
    for k in range(len(x_edges) - 1):
        row = {"station": k + 1, "x_m": 0.5 * (x_edges[k] + x_edges[k + 1])}
        row.update(furrow_metrics(y_centres, after[k] - before[k], 0.5 * scene.blade_width,
                                  SURFACE_DIAMETERS * cell, 0.5 * scene.blade_depth))
        row["disturbed_area_m2"] = disturbed_area(snap, scene, moved, x_edges[k], x_edges[k + 1])
        rows.append(row)
    return rows, y_centres, before, after


def heave_map(snap, scene):
    """Surface change h_after - h_before (m) on cells of one diameter over the bin,
    from all particles at the end of the cut: (x_edges, y_edges, change)."""
    x_edges = cell_edges(0.0, scene.bin_length, scene.diameter)
    y_edges = cell_edges(-0.5 * scene.bin_width, 0.5 * scene.bin_width, scene.diameter)
    change = (surface_tops(snap.end, snap.radius, x_edges, y_edges) -
              surface_tops(snap.start, snap.radius, x_edges, y_edges))
    return x_edges, y_edges, change


def rupture_distance(x_edges, y_edges, change, edge_x, half_width, threshold):
    """Distance (m) from the cutting edge to the rupture front: the front edge of
    the run of x cells, from the cell holding the edge on, whose surface,
    averaged over the blade's width, rose by more than threshold."""
    y_centres = 0.5 * (y_edges[1:] + y_edges[:-1])
    band = change[:, np.abs(y_centres) <= half_width].mean(axis=1)
    k = np.searchsorted(x_edges, edge_x, side="right") - 1  # the cell holding the edge
    front = edge_x
    while k < len(band) and band[k] > threshold:
        front = x_edges[k + 1]
        k += 1
    return front - edge_x


def bond_failure_front(broken_csv, scene, interval_s):
    """Mean and std over the steady window's intervals of interval_s of the
    farthest bond break ahead of the cutting edge, among the breaks above half
    the working depth within the blade's width: the failure surface's outcrop
    ahead of the blade while it travels (m); (nan, nan) without such breaks."""
    with open(broken_csv) as handle:
        rows = list(csv.DictReader(handle))
    step, seconds, x, y, z = (np.array([float(row[name]) for row in rows])
                              for name in ("step", "time_s", "x_m", "y_m", "z_m"))
    if len(rows) < 2 or step[-1] == step[0]:
        return float("nan"), float("nan")
    # The fix's clock runs since the bin's settling; its rate gives the time step.
    dt = (seconds[-1] - seconds[0]) / (step[-1] - step[0])
    edge = scene.start_edge_x + scene.blade_speed * step * dt
    near = ((edge >= scene.steady_start_x) & (np.abs(y) <= 0.5 * scene.blade_width) &
            (z >= scene.soil_depth - 0.5 * scene.blade_depth))
    if not near.any():
        return float("nan"), float("nan")
    interval = np.floor(step[near] * dt / interval_s).astype(int)
    lead = x[near] - edge[near]
    fronts = np.array([lead[interval == k].max() for k in np.unique(interval)])
    return float(fronts.mean()), float(fronts.std(ddof=1)) if len(fronts) > 1 else 0.0


def throw_statistics(snap, scene):
    """Volumes moved and in motion, and the throw of the moved particles (m)."""
    displacement = snap.displacement()
    moved = np.linalg.norm(displacement, axis=1) > MOVED_DIAMETERS * scene.diameter
    moving = np.linalg.norm(snap.velocity, axis=1) >= RESTING_SPEED_FRACTION * scene.blade_speed
    volume = snap.volume()
    stats = {"moved_particles": int(moved.sum()),
             "moved_solid_volume_m3": float(volume[moved].sum()),
             "moved_soil_volume_m3": float(volume[moved].sum() / scene.packing),
             "swept_soil_volume_m3": scene.blade_width * scene.blade_depth * scene.edge_x,
             "moving_soil_volume_m3": float(volume[moving].sum() / scene.packing)}
    for name, component in (("forward_throw", displacement[:, 0]), ("lateral_throw", np.abs(displacement[:, 1])),
                            ("heave", displacement[:, 2])):
        values = component[moved] if moved.any() else np.zeros(1)
        stats[name + "_mean_m"] = float(values.mean())
        stats[name + "_max_m"] = float(values.max())
    return stats


def uee_rupture(scene, beta_narrow_deg, beta_wide_deg):
    """The UEE's failure outcrop ahead of the cutting edge, D cot beta*, for both
    models, and the narrow model's surface failure width w + 2 r sin rho'
    (calibration/uee/README.md, section 2.1); None where soil-uee gave no beta*."""
    cot_alpha = 1.0 / math.tan(math.radians(scene.rake_deg))
    result = {}
    for model, beta in (("narrow", beta_narrow_deg), ("wide", beta_wide_deg)):
        cot_beta = None if beta is None else 1.0 / math.tan(math.radians(beta))
        result["uee_rupture_distance_%s_m" % model] = None if beta is None else scene.blade_depth * cot_beta
        if model == "narrow":
            width = None
            if beta is not None:
                radius = scene.blade_depth * (cot_alpha + cot_beta)
                half_angle = math.acos(cot_alpha / (cot_alpha + cot_beta)) if beta < 90.0 else 0.0
                width = scene.blade_width + 2.0 * radius * math.sin(half_angle)
            result["uee_failure_width_narrow_m"] = width
    return result


def mean_and_std(rows, name):
    values = np.array([row[name] for row in rows])
    return float(values.mean()), float(values.std(ddof=1)) if len(values) > 1 else 0.0


def write_furrow_csv(path, rows):
    """One row per station, then the mean and the sample std over the stations."""
    names = list(rows[0])
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(names)
        for row in rows:
            writer.writerow(["%d" % row["station"]] + ["%.6g" % row[name] for name in names[1:]])
        for k, label in enumerate(("mean", "std")):
            writer.writerow([label, ""] + ["%.6g" % mean_and_std(rows, name)[k] for name in names[2:]])


def write_profile_csv(path, x_centres, y_centres, before, after):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["station", "x_m", "y_m", "surface_before_m", "surface_after_m", "change_m"])
        for k, x in enumerate(x_centres):
            for j, y in enumerate(y_centres):
                writer.writerow([k + 1] + ["%.6g" % v for v in (x, y, before[k, j], after[k, j],
                                                                 after[k, j] - before[k, j])])


DISTURBANCE_UNITS = (
    ("moved_threshold_m", "m"), ("moved_particles", "-"), ("moved_solid_volume_m3", "m^3"),
    ("moved_soil_volume_m3", "m^3"), ("swept_soil_volume_m3", "m^3"), ("moving_soil_volume_m3", "m^3"),
    ("forward_throw_mean_m", "m"), ("forward_throw_max_m", "m"), ("lateral_throw_mean_m", "m"),
    ("lateral_throw_max_m", "m"), ("heave_mean_m", "m"), ("heave_max_m", "m"),
    ("surface_heave_max_m", "m"), ("rupture_distance_m", "m"), ("bond_failure_front_m", "m"),
    ("bond_failure_front_std_m", "m"), ("uee_rupture_distance_narrow_m", "m"),
    ("uee_rupture_distance_wide_m", "m"), ("uee_failure_width_narrow_m", "m"))


def write_disturbance_csv(path, values):
    """quantity,value,unit rows (an empty value where the UEE gave none)."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["quantity", "value", "unit"])
        for name, unit in DISTURBANCE_UNITS:
            writer.writerow([name, "" if values[name] is None else "%.6g" % values[name], unit])


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def blade_side_outline(scene):
    """(x, z) corners of the blade plate at the end of the cut, seen along y:
    cutting edge, tip, top of the back, top of the face."""
    if scene.tool_outline is not None:
        travel = scene.edge_x - scene.start_edge_x
        return np.array([(x + travel, z) for x, z in scene.tool_outline])
    rake = math.radians(scene.rake_deg)
    surface = scene.soil_depth
    edge = (scene.edge_x, surface - scene.blade_depth + scene.thickness * math.cos(rake))
    tip = (scene.edge_x - scene.thickness * math.sin(rake), surface - scene.blade_depth)
    run = (surface + scene.clearance - edge[1]) / math.tan(rake)  # face's horizontal reach to its top
    return np.array([edge, tip, (tip[0] - run, tip[1] + surface + scene.clearance - edge[1]),
                     (edge[0] - run, surface + scene.clearance), edge])


def plot_cross_section(path, scene, y_centres, before, after, rows):
    """The stations' surface profiles before and after, their means, the blade section."""
    plt = pyplot()
    figure, axes = plt.subplots(figsize=(9, 4.2))
    for k in range(len(rows)):
        axes.step(y_centres, after[k], where="mid", color="tab:blue", alpha=0.25, linewidth=0.8)
    axes.step(y_centres, before.mean(axis=0), where="mid", color="black", linestyle="--",
              label="before the cut (mean of %d stations)" % len(rows))
    axes.step(y_centres, after.mean(axis=0), where="mid", color="tab:blue", linewidth=2,
              label="after the cut (mean; thin: each station)")
    half, surface = 0.5 * scene.blade_width, scene.soil_depth
    axes.plot([-half, -half, half, half], [surface, surface - scene.blade_depth, surface - scene.blade_depth,
              surface], color="tab:red", label="blade: width %.3g m, depth %.3g m" % (scene.blade_width,
                                                                                    scene.blade_depth))
    width, _ = mean_and_std(rows, "furrow_width_m")
    axes.set_title("furrow cross-section, stations x = %.3f-%.3f m: width %.3f m, depth %.3f m"
                   % (rows[0]["x_m"], rows[-1]["x_m"], width, mean_and_std(rows, "furrow_depth_m")[0]))
    axes.set_xlabel("y across the bin (m)")
    axes.set_ylabel("soil surface z (m), resting particles' tops")
    axes.set_ylim(0.0, surface + scene.clearance + 2 * scene.diameter)
    axes.set_aspect("equal")
    axes.legend(fontsize=8, loc="lower left")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_heave_map(path, scene, x_edges, y_edges, change, rupture_m, station_x):
    """Top view of the surface change, the blade's footprint, stations, rupture front."""
    plt = pyplot()
    figure, axes = plt.subplots(figsize=(9, 7.5 * scene.bin_width / scene.bin_length + 1.0))
    limit = max(float(np.abs(change).max()), scene.diameter)
    mesh = axes.pcolormesh(x_edges, y_edges, change.T, cmap="RdBu_r", vmin=-limit, vmax=limit)
    figure.colorbar(mesh, ax=axes, label="surface height change (m)")
    outline = blade_side_outline(scene)
    half = 0.5 * scene.blade_width
    back = outline[:, 0].min()
    axes.plot([back, scene.edge_x, scene.edge_x, back, back], [-half, -half, half, half, -half],
              color="black", label="blade footprint at the end")
    axes.axvline(scene.edge_x + rupture_m, color="tab:green", linestyle="--",
                 label="rupture front, %.3f m ahead of the edge" % rupture_m)
    for x in station_x:
        axes.axvline(x, color="gray", linewidth=0.6, linestyle=":")
    axes.set_xlabel("x along travel (m)")
    axes.set_ylabel("y (m)")
    axes.set_aspect("equal")
    axes.set_title("heave at the end of the cut (all particles; dotted: furrow stations)")
    axes.legend(fontsize=8, loc="lower left")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_layers(path, scene, snap):
    """Side section through the blade's centre plane (|y| at the end up to half
    the largest diameter), particles coloured by their initial depth layer."""
    from matplotlib.collections import EllipseCollection
    plt = pyplot()
    thickness = scene.blade_depth / LAYERS_PER_DEPTH
    layer = np.floor((scene.soil_depth - snap.start[:, 2]) / thickness).astype(int)
    half_thickness = 0.5 * scene.largest_diameter
    section = np.abs(snap.end[:, 1]) <= half_thickness
    figure, axes = plt.subplots(figsize=(10, 10 * (scene.soil_depth + 0.15) / scene.bin_length + 1))
    diameters = 2.0 * snap.radius[section]
    colours = plt.get_cmap("tab10")(np.clip(layer[section], 0, 9) % 10)
    axes.add_collection(EllipseCollection(diameters, diameters, np.zeros_like(diameters), units="xy",
                                          offsets=snap.end[section][:, [0, 2]],
                                          transOffset=axes.transData, facecolors=colours,
                                          edgecolors="none"))
    outline = blade_side_outline(scene)
    axes.fill(outline[:, 0], outline[:, 1], color="dimgray", label="blade at the end")
    axes.axhline(scene.soil_depth, color="black", linewidth=0.6, linestyle="--", label="original surface")
    axes.set_xlim(min(0.0, outline[:, 0].min()), scene.bin_length)
    axes.set_ylim(0.0, float(snap.end[section, 2].max(initial=scene.soil_depth)) + scene.diameter)
    axes.set_aspect("equal")
    axes.set_xlabel("x along travel (m)")
    axes.set_ylabel("z (m)")
    axes.set_title("centre plane |y| <= %.3f m at the end of the cut: colours are initial layers of %.3g m "
                   "from the surface down" % (half_thickness, thickness), fontsize=9)
    axes.legend(fontsize=8, loc="upper right")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def write_displacement_vtu(path, snap, scene):
    """XML VTK unstructured grid (ParaView) of the particles at the end of the cut:
    id, radius, displacement vector and magnitude since the start, initial depth."""
    count = len(snap.ids)
    displacement = snap.displacement()

    def array(name, values, kind="Float64", components=1):
        text = " ".join("%.9g" % v for v in np.ravel(values)) if kind == "Float64" else \
            " ".join("%d" % v for v in np.ravel(values))
        return ('<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="ascii">%s</DataArray>\n'
                % (kind, name, components, text))
    with open(path, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" '
                  'byte_order="LittleEndian">\n<UnstructuredGrid>\n'
                  '<Piece NumberOfPoints="%d" NumberOfCells="%d">\n' % (count, count))
        out.write('<PointData Scalars="displacement_magnitude_m" Vectors="displacement_m">\n')
        out.write(array("id", snap.ids, "Int64"))
        out.write(array("radius_m", snap.radius))
        out.write(array("displacement_m", displacement, components=3))
        out.write(array("displacement_magnitude_m", np.linalg.norm(displacement, axis=1)))
        out.write(array("initial_depth_m", scene.soil_depth - snap.start[:, 2]))
        out.write("</PointData>\n<Points>\n" + array("position_m", snap.end, components=3) + "</Points>\n")
        out.write("<Cells>\n" + array("connectivity", np.arange(count), "Int64") +
                  array("offsets", np.arange(1, count + 1), "Int64") +
                  array("types", np.ones(count, dtype=int), "UInt8") + "</Cells>\n")
        out.write("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")


def analyse(dump_path, broken_csv, interval_s, scene, betas, output_dir, vtk=False):
    """Writes furrow.csv, furrow_profile.csv, disturbance.csv and the three PNGs
    (and vtk/displacement.vtu with vtk) into output_dir; returns the figures and
    paths. betas: the UEE's beta* (deg) {"narrow": , "wide": }, None where none."""
    if scene.blade_width >= scene.bin_width:
        # A slice of a wide blade (periodic width): positions wrap across y, nothing lies beside it.
        raise ResponseError("the blade spans the bin's width (a slice of a wide blade): the furrow, ridges, "
                            "throw and rupture distance need soil beside the blade and unwrapped positions")
    snap = match_snapshots(dump_path)
    rows, y_centres, before, after = furrow_stations(snap, scene)
    x_edges, y_edges, change = heave_map(snap, scene)
    values = throw_statistics(snap, scene)
    values["moved_threshold_m"] = MOVED_DIAMETERS * scene.diameter
    values["surface_heave_max_m"] = float(change.max())
    values["rupture_distance_m"] = rupture_distance(x_edges, y_edges, change, scene.edge_x,
                                                    0.5 * scene.blade_width, RUPTURE_RISE_DIAMETERS * scene.diameter)
    values["bond_failure_front_m"], values["bond_failure_front_std_m"] = bond_failure_front(
        broken_csv, scene, interval_s)
    values.update(uee_rupture(scene, betas["narrow"], betas["wide"]))
    files = {name: os.path.join(output_dir, name) for name in
             ("furrow.csv", "furrow_profile.csv", "disturbance.csv", "furrow_section.png",
              "heave_map.png", "soil_layers.png")}
    station_x = [row["x_m"] for row in rows]
    write_furrow_csv(files["furrow.csv"], rows)
    write_profile_csv(files["furrow_profile.csv"], station_x, y_centres, before, after)
    write_disturbance_csv(files["disturbance.csv"], values)
    plot_cross_section(files["furrow_section.png"], scene, y_centres, before, after, rows)
    plot_heave_map(files["heave_map.png"], scene, x_edges, y_edges, change, values["rupture_distance_m"],
                   station_x)
    plot_layers(files["soil_layers.png"], scene, snap)
    if vtk:
        files["displacement.vtu"] = os.path.join(output_dir, "vtk", "displacement.vtu")
        os.makedirs(os.path.dirname(files["displacement.vtu"]), exist_ok=True)
        write_displacement_vtu(files["displacement.vtu"], snap, scene)
    for name in ("furrow_width_m", "furrow_depth_m", "furrow_area_m2", "disturbed_area_m2",
                 "ridge_left_m", "ridge_right_m"):
        base, unit = name.rsplit("_", 1)
        values[name], values["%s_std_%s" % (base, unit)] = mean_and_std(rows, name)
    return {"values": values, "files": files}
