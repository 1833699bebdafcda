# SPDX-License-Identifier: GPL-2.0-or-later
"""The wide-blade slice (examples/run_tillage.py --scene wide-slice) on the reduced scene
(coarse soil, 2 MPI ranks, a fresh bin cache, VTK on) runs end to end, and:
  - the box is periodic in y and exactly the slice wide (the dump's box bounds), with no side
    walls: particle centres lie closer to the y faces than a wall would let them;
  - the blade spans the slice: its STL reaches both y faces and has no side faces;
  - the active zone takes the wide (2-D wedge) model's reach;
  - the steady draught is finite and positive and is printed beside soil-uee's wide draught
    for the slice width (run here), with their ratio; the narrow model is not applicable, and
    the soil response says 'not measured';
  - bonds cross the y boundary: in the first VTK frame of the bonds some lines end beyond a y
    face, each no longer than the bonds' reach (drawn to the nearest image).
Bad input: a blade width other than the slice's, through the driver (exit 2) and a bin
periodic across its width with a narrower blade, through the deck (its ERROR, exit 2)."""
import csv
import glob
import math
import os
import subprocess
import tempfile

import decktest
from decktest import soil_tools
from check_bond_vtk import read_piece
from check_tillage_reduced import driver, run_case

import run_tillage  # noqa: E402  (examples/, on the path through decktest)
import wide_slice  # noqa: E402

REDUCED = dict(run_tillage.REDUCED_VARIABLES)
WIDTH = float(wide_slice.SLICE_WIDTH[True])  # m, the reduced slice
DEPTH = float(REDUCED["bladeDepth"])  # m
LARGEST = float(REDUCED["particleDiameter"]) * 1.2  # m, particleSizeSpread 0.2


def dump_box(path):
    """(boundary flags, [(lo, hi)] per axis) of the first snapshot of a dump, and its y column."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: BOX BOUNDS")))
    flags = lines[start].split()[3:]
    bounds = [tuple(float(v) for v in lines[start + 1 + k].split()[:2]) for k in range(3)]
    columns = lines[start + 4].split()[2:]
    count = int(lines[start - 1])
    ys = [float(line.split()[columns.index("y")]) for line in lines[start + 5:start + 5 + count]]
    return flags, bounds, ys


def uee_wide_draught():
    """soil-uee's wide-model draught F (N) for the reduced slice and the coarse soil."""
    classes = run_tillage.deck_inputs("coarse")
    value = lambda name: run_tillage.effective_value(classes, REDUCED, name)  # noqa: E731
    command = [soil_tools.find_tool("uee"), "--model", "wide", "--width", str(WIDTH), "--depth", str(DEPTH),
               "--rake", value("bladeRakeAngle"), "--density", value("soilBulkDensity"),
               "--cohesion", value("soilCohesion"), "--phi", value("soilFrictionAngle"),
               "--delta", value("soilToolFrictionAngle"), "--speed", value("bladeSpeed"), "--csv"]
    output = subprocess.run(command, stdout=subprocess.PIPE, check=True, encoding="utf-8").stdout
    return float(next(csv.DictReader(output.splitlines()))["F_N"])


def check_bad_input(workdir):
    code, text = driver(os.path.join(workdir, "bad"), os.path.join(workdir, "bad-bins"), "--scene", "wide-slice",
                        "--var", "bladeWidth", "0.1", ranks=1)
    decktest.require(code == 2 and "--var bladeWidth 0.1: in the wide slice the blade spans the slice" in text
                     and "Traceback" not in text, "wide slice with bladeWidth 0.1: one error line, exit 2 (%d)" % code)
    code, text = driver(os.path.join(workdir, "bad"), os.path.join(workdir, "bad-bins"),
                        "--var", "binPeriodicWidth", "1", ranks=1)
    decktest.require(code == 2 and "error: bladeWidth = 0.1 m must equal binWidth = 0.4 m in a bin periodic" in text,
                     "the deck with binPeriodicWidth 1 and a narrower blade stops naming bladeWidth, exit 2 (%d)" % code)


def check_bonds_across(vtk_dir):
    pieces = sorted(glob.glob(os.path.join(vtk_dir, "bonds_0_*.vtp")))
    lines = [row for piece in pieces for row in read_piece(piece)]
    across = [row for row in lines if max(abs(row[2][1]), abs(row[3][1])) > 0.5 * WIDTH]
    longest = max(math.dist(row[2], row[3]) for row in lines)
    decktest.require(len(across) > 10 and longest < 2 * LARGEST,
                     "%d of the %d bonds of the first frame cross the y boundary, drawn to the nearest image "
                     "(longest bond line %.4f m < 2 d_max)" % (len(across), len(lines), longest))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-tillage-wide-slice-")
    check_bad_input(workdir)
    output = os.path.join(workdir, "case")
    result, screen = run_case(output, os.path.join(workdir, "bins"), "--scene", "wide-slice", "--var", "vtk", "1")
    given = result["variables"]
    decktest.require(result["scene"] == "wide-slice" and given["binPeriodicWidth"] == "1" and
                     float(given["binWidth"]) == WIDTH == float(given["bladeWidth"]),
                     "the scene's inputs: binPeriodicWidth 1, binWidth = bladeWidth = %g m" % WIDTH)

    flags, bounds, ys = dump_box(os.path.join(output, "soil_positions.dump"))
    decktest.require(flags == ["ff", "pp", "ff"] and bounds[1] == (-0.5 * WIDTH, 0.5 * WIDTH),
                     "the box is periodic in y only, y from %g to %g m (%s)" % (bounds[1] + (" ".join(flags),)))
    smallest = float(REDUCED["particleDiameter"]) * 0.8 / 2
    near = sum(1 for y in ys if abs(y) > 0.5 * WIDTH - 0.5 * smallest)
    decktest.require(near > 0, "no side walls: %d particle centres within half the smallest radius of a y face" % near)
    with open(os.path.join(output, "blade.stl")) as handle:
        vertices = [[float(v) for v in line.split()[1:]] for line in handle if line.split()[:1] == ["vertex"]]
    decktest.require(len(vertices) == 8 * 3 and {min(v[1] for v in vertices), max(v[1] for v in vertices)} ==
                     {-0.5 * WIDTH, 0.5 * WIDTH}, "the blade spans the slice in 8 facets, no side faces")
    with open(os.path.join(output, "cut.log")) as handle:
        cut_log = handle.read()
    decktest.require("wide slice: 4 side facets removed from blade.stl" in cut_log,
                     "examples/wide_slice.py removed the 4 side facets in the deck")
    with open(os.path.join(output, "active_zone_reach.in")) as handle:
        decktest.require("(wide blade)" in handle.readline(), "the active zone takes the wide model's reach")

    mean, std = result["draught_mean_N"], result["draught_std_N"]
    decktest.require(math.isfinite(mean) and mean > 2 * std > 0,
                     "steady draught finite and positive: %.1f N (std %.1f N)" % (mean, std))
    uee = uee_wide_draught()
    decktest.require(abs(result["uee_draught_N"]["wide"] / uee - 1) < 1e-9 and
                     "UEE draught wide    %8.1f N  (2-D wedge)  DEM/UEE %.2f" % (uee, mean / uee) in screen,
                     "printed beside soil-uee's wide draught for w = %g m, D = %g m: %.1f N, DEM/UEE %.2f"
                     % (WIDTH, DEPTH, uee, mean / uee))
    decktest.require("UEE draught narrow  " + wide_slice.NOT_APPLICABLE in screen and
                     "soil response       not measured: the blade spans the bin's width" in screen,
                     "the narrow model is not applicable, the soil response not measured")
    check_bonds_across(os.path.join(output, "vtk"))
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
