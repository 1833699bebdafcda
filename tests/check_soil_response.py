# SPDX-License-Identifier: GPL-2.0-or-later
"""Geometry of examples/soil_response.py on synthetic particle sets with known
answers (no LIGGGHTS): a simple cubic bed of spheres of diameter d = 0.01 m,
0.3 x 0.2 x 0.1 m, whose cells line up with the lattice, so the answers are
exact to rounding:
  - a rectangular trench 6 d wide and 4 d deep carved behind the blade, its
    soil stacked 4 d high on ridges 5 d to each side: furrow width, depth and
    area, ridge heights, disturbed area (equal to the trench's), moved volume
    (the trench's), throws (lateral 5 d, heave 4 d, forward 0); an untouched
    bed has none of them; a clod in the trench does not split the furrow; on
    cells of 2 d (FURROW_CELL_M) the trench reads 4 d wide, its edge cells whole;
  - a bed whose surface rises 2 d over three cells ahead of the final cutting
    edge, and one stray particle beyond a gap: the rupture distance ends at the
    raised run, not at the stray particle;
  - the dump reader matches the snapshots by id whatever their order; analyse()
    writes every CSV, PNG and the displacement VTU, which VTK reads back;
  - the UEE's outcrop D cot beta and, for a vertical blade, the crescent
    width w + 2 D cot beta (rho' = 90 deg)."""
import csv
import math
import os
import sys
import tempfile

import numpy as np

import decktest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))
import soil_response  # noqa: E402

D = 0.01             # particle diameter (m)
NX, NY, NZ = 30, 20, 10
SCENE = soil_response.Scene(bin_length=NX * D, bin_width=NY * D, soil_depth=NZ * D, diameter=D,
                            largest_diameter=D, blade_width=4 * D, blade_depth=4 * D, rake_deg=90.0,
                            thickness=D, clearance=0.0, blade_speed=1.0, edge_x=0.255, packing=math.pi / 6,
                            start_edge_x=0.0, steady_start_x=0.003)
TRENCH_COLUMNS = range(7, 13)   # y cells of the trench: y in [-0.03, 0.03)
TRENCH_LAYERS = range(6, 10)    # the top four layers
RIDGE_SHIFT = 5                 # trench columns move 5 d outwards...
RIDGE_LIFT = 4                  # ...and 4 d up, onto the bed beside it


def lattice():
    """Centres (i, j, k) -> position of the simple cubic bed; the bed's top is z = NZ d."""
    i, j, k = np.meshgrid(np.arange(NX), np.arange(NY), np.arange(NZ), indexing="ij")
    cells = np.column_stack([i.ravel(), j.ravel(), k.ravel()])
    return cells, (cells + 0.5) * D - np.array([0.0, 0.5 * NY * D, 0.0])


def snapshots(end):
    count = len(end)
    _, start = lattice()
    return soil_response.Snapshots(np.arange(1, count + 1), start, end, np.zeros((count, 3)),
                                   np.full(count, 0.5 * D))


def trench_bed():
    """The lattice after carving the trench behind the blade's rearmost point."""
    cells, end = lattice()
    end = end.copy()
    behind = cells[:, 0] * D + 0.5 * D < SCENE.edge_x - SCENE.thickness
    trench = behind & np.isin(cells[:, 1], TRENCH_COLUMNS) & np.isin(cells[:, 2], TRENCH_LAYERS)
    side = np.where(cells[:, 1] < 10, -1.0, 1.0)
    end[trench, 1] += side[trench] * RIDGE_SHIFT * D
    end[trench, 2] += RIDGE_LIFT * D
    return snapshots(end), int(trench.sum())


def check_trench():
    snap, moved = trench_bed()
    rows, _, before, after = soil_response.furrow_stations(snap, SCENE)
    decktest.require(len(rows) == soil_response.STATIONS and np.allclose(before, NZ * D),
                     "%d stations, the bed's surface before the cut flat at %.3f m" % (len(rows), NZ * D))
    expected = {"furrow_width_m": 6 * D, "furrow_depth_m": 4 * D, "furrow_area_m2": 24 * D * D,
                "ridge_left_m": RIDGE_LIFT * D, "ridge_right_m": RIDGE_LIFT * D, "disturbed_area_m2": 24 * D * D}
    for name, value in expected.items():
        measured = [row[name] for row in rows]
        decktest.require(np.allclose(measured, value, rtol=1e-9, atol=1e-12),
                         "trench %s %.6g at every station (measured %s)" % (name, value, measured))
    # On cells of 2 d (FURROW_CELL_M) the cells [-2 d, 0) and [0, 2 d) lie wholly in the trench;
    # the cells holding its edges read the untouched column beside it (a cell's highest top).
    soil_response.FURROW_CELL_M = 2 * D
    try:
        coarse, coarse_y, _, _ = soil_response.furrow_stations(snap, SCENE)
    finally:
        soil_response.FURROW_CELL_M = None
    decktest.require(len(coarse_y) == NY // 2 and all(math.isclose(row["furrow_width_m"], 4 * D, rel_tol=1e-9) and
                                                     math.isclose(row["furrow_depth_m"], 4 * D, rel_tol=1e-9)
                                                     for row in coarse),
                     "the trench on cells of 2 d: width 4 d, depth 4 d (%s)"
                     % [(row["furrow_width_m"], row["furrow_depth_m"]) for row in coarse])
    stats = soil_response.throw_statistics(snap, SCENE)
    trench_volume = 6 * D * 4 * D * (SCENE.edge_x - SCENE.thickness - 0.5 * D)  # whole columns behind 0.24 m
    decktest.require(stats["moved_particles"] == moved and
                     math.isclose(stats["moved_soil_volume_m3"], trench_volume, rel_tol=1e-9),
                     "moved soil volume %.4g m^3 = the trench's %.4g m^3 (%d particles)"
                     % (stats["moved_soil_volume_m3"], trench_volume, moved))
    throws = {"lateral_throw_mean_m": RIDGE_SHIFT * D, "lateral_throw_max_m": RIDGE_SHIFT * D,
              "heave_mean_m": RIDGE_LIFT * D, "heave_max_m": RIDGE_LIFT * D,
              "forward_throw_mean_m": 0.0, "forward_throw_max_m": 0.0}
    decktest.require(all(math.isclose(stats[name], value, abs_tol=1e-12) for name, value in throws.items()),
                     "throws of the moved soil: lateral 5 d, heave 4 d, forward 0 (%s)"
                     % {name: round(stats[name], 6) for name in throws})


def check_no_furrow():
    """An untouched bed has no furrow and no disturbed area; a surface that rose
    on both sides but nowhere sank keeps its ridges apart, left and right."""
    rows, _, before, after = soil_response.furrow_stations(snapshots(lattice()[1]), SCENE)
    decktest.require(all(row["furrow_width_m"] == 0 and row["disturbed_area_m2"] == 0 and
                         row["ridge_left_m"] == 0 and row["ridge_right_m"] == 0 for row in rows) and
                     np.array_equal(before, after), "an untouched bed: no furrow, nothing disturbed, no ridge")
    y_centres = (np.arange(NY) + 0.5) * D - 0.5 * NY * D
    change = np.zeros(NY)
    change[2], change[17] = D, 2 * D
    metrics = soil_response.furrow_metrics(y_centres, change, 0.5 * SCENE.blade_width, 0.25 * D,
                                           0.5 * SCENE.blade_depth)
    decktest.require(metrics["furrow_width_m"] == 0 and metrics["ridge_left_m"] == D and
                     metrics["ridge_right_m"] == 2 * D,
                     "no furrow, ridges d (left) and 2 d (right) kept apart: %s" % metrics)


def check_clod():
    """A clod in the trench (2 cells) is spanned; a shallow dip beyond a one-cell
    ridge and a deep one beyond 3 flat cells are not."""
    y_centres = (np.arange(NY) + 0.5) * D - 0.5 * NY * D
    change = np.zeros(NY)
    change[list(TRENCH_COLUMNS)] = -4 * D
    change[8:10] = 3 * D     # the clod, rising above the original surface
    change[5], change[4] = 2 * D, -D   # a one-cell ridge on the left, a shallow dip beyond it
    change[16] = -4 * D      # beyond the flat cells 13-15
    metrics = soil_response.furrow_metrics(y_centres, change, 0.5 * SCENE.blade_width, 0.25 * D,
                                           0.5 * SCENE.blade_depth)
    expected = {"furrow_width_m": 6 * D, "furrow_depth_m": 4 * D, "furrow_area_m2": 4 * 4 * D * D,
                "ridge_left_m": 2 * D, "ridge_right_m": 0.0}
    decktest.require(all(math.isclose(metrics[name], value, abs_tol=1e-12) for name, value in expected.items()),
                     "a 2-cell clod in a 6 d trench: width 6 d, depth 4 d, area of the 4 open cells; a shallow "
                     "dip beyond a ridge and a deep one beyond 3 flat cells are no furrow (%s)" % metrics)


def check_rupture():
    cells, end = lattice()
    end = end.copy()
    top = cells[:, 2] == NZ - 1
    wedge = top & np.isin(cells[:, 0], (25, 26, 27)) & np.isin(cells[:, 1], range(8, 12))
    stray = top & (cells[:, 0] == 29) & (cells[:, 1] == 10)
    end[wedge | stray, 2] += 2 * D
    x_edges, y_edges, change = soil_response.heave_map(snapshots(end), SCENE)
    distance = soil_response.rupture_distance(x_edges, y_edges, change, SCENE.edge_x, 0.5 * SCENE.blade_width,
                                              soil_response.RUPTURE_RISE_DIAMETERS * D)
    decktest.require(math.isclose(distance, 0.28 - SCENE.edge_x, abs_tol=1e-12) and
                     math.isclose(change.max(), 2 * D, rel_tol=1e-9),
                     "rupture distance %.4f m: the raised run x < 0.28 m ahead of the edge at %.3f m, "
                     "not the stray particle beyond the gap" % (distance, SCENE.edge_x))


def write_dump(path, snap):
    """A LIGGGHTS dump custom file of two snapshots; the end's rows reversed."""
    with open(path, "w") as out:
        for step, positions, order in ((0, snap.start, slice(None)), (100, snap.end, slice(None, None, -1))):
            out.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (step, len(snap.ids)))
            out.write("ITEM: BOX BOUNDS ff ff ff\n0 1\n-1 1\n0 1\nITEM: ATOMS id x y z vx vy vz radius\n")
            for k in np.arange(len(snap.ids))[order]:
                out.write("%d %.9g %.9g %.9g 0 0 0 %.9g\n" % ((snap.ids[k],) + tuple(positions[k]) +
                                                              (snap.radius[k],)))


BREAK_DT = 1e-3       # time step of the synthetic breaks (s)
FRONT_LEADS = (0.02, 0.03, 0.02, 0.03)  # farthest counted break ahead of the edge per 0.01 s interval (m)


def write_breaks(workdir):
    """broken.csv of a blade at 1 m/s from x = 0: per 0.01 s interval one counted
    break FRONT_LEADS ahead of the edge and a nearer one, plus breaks that must
    not count: beside the blade, too deep, and before the steady window."""
    surface, half_width = SCENE.soil_depth, 0.5 * SCENE.blade_width
    breaks = [(1, 0.5, 0.0, surface)]   # edge at 0.001 m, before steady_start_x
    for k, lead in enumerate(FRONT_LEADS):  # (step, lead ahead of the edge at that step, y, z)
        step = 10 * k + 5
        breaks += [(step, lead, 0.0, surface - 0.01), (step + 1, 0.005, half_width, surface),
                   (step + 2, 0.2, 2 * half_width, surface),
                   (step + 3, 0.3, 0.0, surface - 0.6 * SCENE.blade_depth)]
    path = os.path.join(workdir, "broken.csv")
    with open(path, "w") as out:
        out.write("step,time_s,atomA,atomB,x_m,y_m,z_m,mode,sigma_max_Pa,tau_max_Pa\n")
        for step, lead, y, z in breaks:
            out.write("%d,%.12g,1,2,%.12g,%.12g,%.12g,shear,0,0\n"
                      % (step, 5.0 + step * BREAK_DT, step * BREAK_DT + lead, y, z))
    return path


def check_bond_front():
    workdir = tempfile.mkdtemp(prefix="soil-response-breaks-")
    mean, std = soil_response.bond_failure_front(write_breaks(workdir), SCENE, 0.01)
    decktest.require(math.isclose(mean, np.mean(FRONT_LEADS), abs_tol=1e-9) and
                     math.isclose(std, np.std(FRONT_LEADS, ddof=1), abs_tol=1e-9),
                     "bond failure front %.4f ± %.4f m over 4 intervals (expected %.4f ± %.4f m): breaks "
                     "beside the blade, too deep or before the steady window do not count"
                     % (mean, std, np.mean(FRONT_LEADS), np.std(FRONT_LEADS, ddof=1)))
    decktest.cleanup(workdir)


def check_files():
    import vtk
    snap, _ = trench_bed()
    workdir = tempfile.mkdtemp(prefix="soil-response-")
    write_dump(os.path.join(workdir, "soil_positions.dump"), snap)
    matched = soil_response.match_snapshots(os.path.join(workdir, "soil_positions.dump"))
    decktest.require(np.array_equal(matched.ids, snap.ids) and np.allclose(matched.end, snap.end),
                     "the dump's snapshots are matched by id (end snapshot written in reverse order)")
    analysis = soil_response.analyse(os.path.join(workdir, "soil_positions.dump"), write_breaks(workdir), 0.01,
                                     SCENE, {"narrow": 45.0, "wide": 30.0}, workdir, vtk=True)
    files = analysis["files"]
    decktest.require(all(os.path.getsize(path) > 0 for path in files.values()) and len(files) == 7,
                     "analyse() wrote %s" % ", ".join(sorted(files)))
    with open(files["furrow.csv"]) as handle:
        mean = [row for row in csv.DictReader(handle) if row["station"] == "mean"][0]
    decktest.require(math.isclose(float(mean["furrow_width_m"]), 6 * D, rel_tol=1e-5) and
                     math.isclose(analysis["values"]["furrow_width_m"], 6 * D, rel_tol=1e-9),
                     "furrow.csv's mean row and the returned mean width: %s m" % mean["furrow_width_m"])
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(files["displacement.vtu"])
    reader.Update()
    grid = reader.GetOutput()
    displacement = grid.GetPointData().GetArray("displacement_m")
    decktest.require(grid.GetNumberOfPoints() == len(snap.ids) and grid.GetNumberOfCells() == len(snap.ids) and
                     np.allclose([displacement.GetTuple3(k) for k in range(len(snap.ids))],
                                 snap.displacement(), atol=1e-8),
                     "VTK reads displacement.vtu back: %d points, the displacements as written"
                     % grid.GetNumberOfPoints())
    decktest.cleanup(workdir)


def check_uee():
    uee = soil_response.uee_rupture(SCENE, 45.0, 30.0)
    depth, width = SCENE.blade_depth, SCENE.blade_width
    decktest.require(math.isclose(uee["uee_rupture_distance_narrow_m"], depth, rel_tol=1e-12) and
                     math.isclose(uee["uee_rupture_distance_wide_m"], depth * math.sqrt(3), rel_tol=1e-12) and
                     math.isclose(uee["uee_failure_width_narrow_m"], width + 2 * depth, rel_tol=1e-12),
                     "UEE, vertical blade: D cot 45 = D, D cot 30 = D sqrt 3, crescent width w + 2 D cot 45")
    decktest.require(soil_response.uee_rupture(SCENE, None, 30.0)["uee_rupture_distance_narrow_m"] is None,
                     "no UEE rupture distance where soil-uee gave no beta*")


def test():
    check_trench()
    check_no_furrow()
    check_clod()
    check_rupture()
    check_bond_front()
    check_files()
    check_uee()


if __name__ == "__main__":
    decktest.main(test)
