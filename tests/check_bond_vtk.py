#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""fix parallel_bond/vtk on tests/decks/bond_vtk_block.in (a bonded block dragged until 16
bonds break): every frame's .pvtp names one .vtp piece per rank; the pieces hold one line per
intact bond, as many as f_bonds[2] at that step, each bond once; the normal force of every line
is its closed form k_n A (d - d0) (created touching, d0 = 0.01 m) and its sigma ratio at least
the axial F_n/(A sigma_c); forces finite, stress ratios in [0, 1); the .pvd lists every frame; the content, sorted by atom IDs, is the same on 1 and 2
ranks; bad input stops with a message naming the argument. Subtest periodic: the block in a box
periodic in x one spacing longer than it (its x faces bonded across the boundary), on 1 rank and
on 2 ranks split along x: each bond across the boundary is written once, from A to B's image
nearest A (its line one spacing long, its normal force the closed form of that length), 24 of
them at the start, and the same content on 1 and 2 ranks.
Usage: check_bond_vtk.py [periodic]"""
import math
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import decktest  # noqa: E402

FRAME_EVERY = 100
STEPS = 2000
DT = 2e-6                                  # s, as in the deck
BOND_KN = 1e7                              # Pa/m, bonded_block_model.in
BOND_AREA = math.pi * 0.005 ** 2           # m^2: R = 1.0 x 0.005 m
SPACING = 0.01                             # m, centre distance at creation
CREATED = 224                              # 4x4x6 grid: 72 + 72 + 80 neighbour bonds
ACROSS = 24                                # periodic in x: one more bond per x row of 4 (4 x 6 rows)
BOX_X = (-0.005, 0.035)                    # m, the periodic box's x range in the deck
STRENGTH = 900.0                           # Pa, bond normal and shear strength in the deck
ARRAYS = ("normal_force_N", "shear_force_N", "sigma_ratio", "tau_ratio", "strength_factor")


def read_piece(path):
    """[(atomA, atomB, pointA, pointB, {array: value})] of one .vtp piece."""
    root = ET.parse(path).getroot()
    piece = root.find("PolyData/Piece")
    lines = int(piece.get("NumberOfLines"))
    points = [float(v) for v in piece.find("Points/DataArray").text.split()] if lines else []
    data = {}
    for array in piece.find("CellData").findall("DataArray"):
        data[array.get("Name")] = [float(v) for v in (array.text or "").split()]
    connectivity = [int(v) for v in (piece.find("Lines/DataArray[@Name='connectivity']").text or "").split()]
    if len(connectivity) != 2 * lines or any(len(data[n]) != lines for n in data):
        raise decktest.DeckFailure("%s: %d lines but %d connectivity entries / array sizes %s"
                                   % (path, lines, len(connectivity), {n: len(v) for n, v in data.items()}))
    rows = []
    for k in range(lines):
        a, b = connectivity[2 * k], connectivity[2 * k + 1]
        rows.append((int(data["atomA"][k]), int(data["atomB"][k]), points[3 * a:3 * a + 3],
                     points[3 * b:3 * b + 3], {n: data[n][k] for n in ARRAYS}))
    return rows


def check_with_vtk_reader(pvtp, lines):
    """VTK's own parallel reader (python3-vtk9, a dependency of libvtk9-dev), as ParaView reads it."""
    from vtkmodules.vtkIOXML import vtkXMLPPolyDataReader
    reader = vtkXMLPPolyDataReader()
    reader.SetFileName(pvtp)
    reader.Update()
    data = reader.GetOutput()
    cells = data.GetCellData()
    names = sorted(cells.GetArrayName(k) for k in range(cells.GetNumberOfArrays()))
    decktest.require(data.GetNumberOfLines() == lines and names == sorted(("atomA", "atomB") + ARRAYS),
                     "VTK's vtkXMLPPolyDataReader reads %s: %d lines, arrays %s"
                     % (os.path.basename(pvtp), data.GetNumberOfLines(), ", ".join(names)))


def read_frames(workdir, ranks):
    """{step: sorted rows of all pieces} and the intact counts {step: n}."""
    vtk = os.path.join(workdir, "vtk")
    counts = decktest.read_table(os.path.join(workdir, "counts.dat"))
    intact = dict(zip((int(s) for s in counts["step"]), (int(n) for n in counts["intact"])))
    collection = ET.parse(os.path.join(vtk, "bonds.pvd")).getroot()
    listed = [(float(d.get("timestep")), d.get("file")) for d in collection.iter("DataSet")]
    expected = [(s * DT, "bonds_%d.pvtp" % s) for s in range(0, STEPS + 1, FRAME_EVERY)]
    decktest.require(len(listed) == len(expected) and all(
        f == g and abs(t - u) < 1e-12 for (t, f), (u, g) in zip(listed, expected)),
        "%d rank(s): bonds.pvd lists the %d frames with their times" % (ranks, len(expected)))
    frames = {}
    for step in range(0, STEPS + 1, FRAME_EVERY):
        pvtp = ET.parse(os.path.join(vtk, "bonds_%d.pvtp" % step)).getroot()
        sources = [p.get("Source") for p in pvtp.iter("Piece")]
        if sources != ["bonds_%d_%d.vtp" % (step, r) for r in range(ranks)]:
            raise decktest.DeckFailure("bonds_%d.pvtp names pieces %s" % (step, sources))
        rows = []
        for source in sources:
            rows += read_piece(os.path.join(vtk, source))
        frames[step] = sorted(rows, key=lambda r: (r[0], r[1]))
    check_with_vtk_reader(os.path.join(vtk, "bonds_%d.pvtp" % STEPS), len(frames[STEPS]))
    return frames, intact


def check_frames(frames, intact, ranks, created=CREATED):
    decktest.require(len(frames[0]) == created, "%d rank(s): step 0 has a line for each of the %d "
                                                "created bonds" % (ranks, created))
    mismatched = [(s, len(frames[s]), n) for s, n in sorted(intact.items()) if len(frames[s]) != n]
    decktest.require(not mismatched and min(intact.values()) < created,
                     "%d rank(s): lines per frame = intact bonds f_bonds[2] at %d frames, bonds "
                     "breaking between (%d to %d; mismatches %s)"
                     % (ranks, len(intact), created, min(intact.values()), mismatched[:3]))
    worst_force = 0.0
    for step, rows in frames.items():
        pairs = [(r[0], r[1]) for r in rows]
        if len(set(pairs)) != len(pairs) or any(a >= b for a, b in pairs):
            raise decktest.DeckFailure("step %d: a bond written twice or atomA >= atomB" % step)
        for a, b, pa, pb, values in rows:
            if not all(math.isfinite(v) for v in list(values.values()) + pa + pb):
                raise decktest.DeckFailure("step %d, bond %d-%d: non-finite value %s" % (step, a, b, values))
            if not (0 <= values["sigma_ratio"] < 1 and 0 <= values["tau_ratio"] < 1 and values["shear_force_N"] >= 0):
                raise decktest.DeckFailure("step %d, bond %d-%d: ratios outside [0, 1) %s" % (step, a, b, values))
            stretch = math.dist(pa, pb) - SPACING
            worst_force = max(worst_force, abs(values["normal_force_N"] - BOND_KN * BOND_AREA * stretch))
            # Bending only adds to the axial tension: sigma_max >= F_n / A.
            if values["sigma_ratio"] < max(0.0, values["normal_force_N"]) / (BOND_AREA * STRENGTH) - 1e-9:
                raise decktest.DeckFailure("step %d, bond %d-%d: sigma ratio below the axial stress %s"
                                           % (step, a, b, values))
    largest = max(abs(r[4]["normal_force_N"]) for rows in frames.values() for r in rows)
    loaded = max(max(r[4]["sigma_ratio"], r[4]["tau_ratio"]) for rows in frames.values() for r in rows)
    decktest.require(all(r[4]["strength_factor"] == 1.0 for rows in frames.values() for r in rows),
                     "%d rank(s): without strength scatter every strength_factor is 1" % ranks)
    decktest.require(loaded > 0.05, "%d rank(s): the bonds are loaded (largest stress ratio %.3f)"
                     % (ranks, loaded))
    decktest.require(worst_force < 1e-9 + 1e-6 * largest,
                     "%d rank(s): every line's normal force is k_n A (d - d0), tension positive "
                     "(largest deviation %.2g N, largest force %.3g N); forces finite, ratios in [0, 1)"
                     % (ranks, worst_force, largest))


def same(rows1, rows2):
    """The same bonds with the same numbers within 1e-10 of the largest magnitude of each quantity
    in the frame: a small stress ratio is a near-cancelled sum and carries the rounding of the order
    in which the forces add up, which differs between rank counts."""
    if len(rows1) != len(rows2) or any(r1[:2] != r2[:2] for r1, r2 in zip(rows1, rows2)):
        return False
    numbers1 = [r[2] + r[3] + [r[4][n] for n in ARRAYS] for r in rows1]
    numbers2 = [r[2] + r[3] + [r[4][n] for n in ARRAYS] for r in rows2]
    scales = [max(abs(n[k]) for n in numbers1 + numbers2) for k in range(len(numbers1[0]))] if rows1 else []
    return all(abs(x - y) <= 1e-10 * scale for n1, n2 in zip(numbers1, numbers2)
               for x, y, scale in zip(n1, n2, scales))


def run_both(periodic=False):
    """{ranks: frames} of the block on 1 and 2 ranks (periodic: split along x), each checked."""
    results = {}
    variables = {"frameEvery": FRAME_EVERY, "steps": STEPS}
    for ranks in (1, 2):
        if periodic:
            variables.update(periodic=1, processorGrid="%d 1 1" % ranks)
        workdir = decktest.run("bond_vtk_block.in", variables, ranks=ranks)
        frames, intact = read_frames(workdir, ranks)
        check_frames(frames, intact, ranks, CREATED + ACROSS if periodic else CREATED)
        results[ranks] = frames
        decktest.cleanup(workdir)
    differing = [s for s in results[1] if not same(results[1][s], results[2][s])]
    decktest.require(not differing, "the same bonds and values (sorted by atom IDs) on 1 and 2 ranks, "
                                    "all %d frames (differing: %s)" % (len(results[1]), differing[:3]))
    return results


def test_periodic():
    for ranks, frames in run_both(periodic=True).items():
        # The block spans x 0..0.03 m: a bond across the boundary ends beyond the box.
        across = [r for r in frames[0] if not all(BOX_X[0] < p[0] < BOX_X[1] for p in (r[2], r[3]))]
        decktest.require(len(across) == ACROSS and all(abs(math.dist(r[2], r[3]) - SPACING) < 1e-12 for r in across),
                         "%d rank(s): the %d bonds across the x boundary written once each, to B's nearest image "
                         "(lines %.6g m long, the spacing)" % (ranks, len(across), SPACING))


def test():
    run_both()
    for value in ("0", "2.5", "x"):
        workdir = decktest.run("bond_vtk_block.in", {"frameEvery": value, "steps": 10},
                               expect_error="N must be an integer >= 1")
        decktest.cleanup(workdir)
    decktest.require(True, "frameEvery 0, 2.5 and x stop with 'N must be an integer >= 1'")


if __name__ == "__main__":
    if sys.argv[1:] not in ([], ["periodic"]):
        sys.exit("usage: check_bond_vtk.py [periodic]")
    decktest.main(test_periodic if sys.argv[1:] == ["periodic"] else test)
