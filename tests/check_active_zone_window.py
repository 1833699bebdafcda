# SPDX-License-Identifier: GPL-2.0-or-later
"""The travelling window of fix active_zone/mesh (rest keywords) in a small cut
(tests/decks/window_cut.in: a bonded beam, its base held, cut by a plate of
spheres; the window follows a mesh moved with the plate), window on:
  - soil the plate has left at rest freezes again (refrozen > 0), and no frozen
    particle moves while frozen (largest displacement since it froze exactly 0
    in every row of zone.dat);
  - frozen - refrozen + activated is the number frozen at the start in every row;
  - bonds break, and the broken-bond log and zone.dat are byte for byte the
    same on 2 and 4 ranks (the processor grid splits the beam along the cut,
    so particles freeze and wake on either side of a rank boundary).
On 1 rank the beam's forces are summed in another order (newton off), and the
cut amplifies that rounding: its log parts from the 2-rank one before the
window's first freeze, so comparing it would test the summation order, not the
window (tests/README.md). Needs SOIL_LAUNCHER."""
import csv
import filecmp
import os
import tempfile

import decktest

# A sheet over the plate's face (x = -0.014 m at the start), as wide and high as the plate.
TOOL_STL = """solid plate
 facet normal -1 0 0
  outer loop
   vertex -0.014 -0.001 0.02
   vertex -0.014 0.039 0.02
   vertex -0.014 0.039 0.05
  endloop
 endfacet
 facet normal -1 0 0
  outer loop
   vertex -0.014 -0.001 0.02
   vertex -0.014 0.039 0.05
   vertex -0.014 -0.001 0.05
  endloop
 endfacet
endsolid plate
"""
COLUMNS = ("step", "frozen", "activated", "refrozen", "frozen_share", "frozen_max_displacement_m")


def cut(workdir, ranks):
    rundir = os.path.join(workdir, "np%d" % ranks)
    os.makedirs(rundir)
    with open(os.path.join(rundir, "tool.stl"), "w") as handle:
        handle.write(TOOL_STL)
    decktest.run("window_cut.in", {}, "launcher", ranks, workdir_from=rundir)
    return rundir


def zone_rows(rundir):
    with open(os.path.join(rundir, "zone.dat")) as handle:
        return [dict(zip(COLUMNS, map(float, line.split()))) for line in handle if not line.startswith("#")]


def test():
    workdir = tempfile.mkdtemp(prefix="soil-active-zone-window-")
    two, four = cut(workdir, 2), cut(workdir, 4)
    rows = zone_rows(two)
    start = rows[0]["frozen"] + rows[0]["activated"] - rows[0]["refrozen"]
    decktest.require(rows[-1]["refrozen"] > 0 and start > 0,
                     "%d particles frozen at the start, %d frozen again behind the plate by step %d"
                     % (start, rows[-1]["refrozen"], rows[-1]["step"]))
    decktest.require(all(r["frozen"] - r["refrozen"] + r["activated"] == start for r in rows),
                     "frozen - refrozen + activated = %d in all %d rows" % (start, len(rows)))
    moved = max(r["frozen_max_displacement_m"] for r in rows)
    decktest.require(moved == 0.0, "no frozen particle moved while frozen (largest displacement %g m)" % moved)
    with open(os.path.join(two, "broken.csv")) as handle:
        breaks = list(csv.DictReader(handle))
    decktest.require(len(breaks) > 0, "the plate breaks bonds (%d)" % len(breaks))
    for name in ("broken.csv", "zone.dat"):
        decktest.require(filecmp.cmp(os.path.join(two, name), os.path.join(four, name), shallow=False),
                         "%s identical on 2 and 4 ranks" % name)
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
