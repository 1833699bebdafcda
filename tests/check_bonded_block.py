# SPDX-License-Identifier: GPL-2.0-or-later
"""A bonded block dragged until bonds break gives the same broken-bond log on
1, 2 and 4 MPI ranks and through every entry point (launcher, LD_PRELOAD,
source overlay), and a run restarted before the failure (written on 2 ranks,
continued on 4) gives the same log as the uninterrupted run.
With the argument periodic: the block as a layer periodic in x and y, bonded across both
boundaries, its top halves dragged apart in y, so that it shears along the x boundary and
inside: the same log on 1, 2 and 4 ranks (the ranks split across the boundaries), and through a
restart written on 2 ranks between the breaks and continued on 4."""
import os
import sys

import decktest

RESTART_STEP = 250  # before the first break (step 299)
# The periodic layer: the box is 4 spacings wide, so the spheres at x = 0.03 m bond to those at 0
# across the boundary; the top's halves x < 0.015 m and x > 0.015 m move apart in y.
PERIODIC = {"boundaryStyle": "p p f", "boxLow": -0.005, "boxHigh": 0.035, "splitX": 0.015,
            "dragVelocity": "0 0.5 0.1", "dragVelocityB": "0 -0.5 0.1"}
GRIDS = {1: "1 1 1", 2: "2 1 1", 4: "2 2 1"}
ACROSS_X = 72  # atom ID difference of a bond across the x boundary (IDs run z, then y, then x)
PERIODIC_RESTART_STEP = 250  # between the first breaks (step 151) and the next (349)


def read_log(workdir):
    with open(os.path.join(workdir, "broken.csv")) as handle:
        return handle.read()


def test():
    logs = {}
    for ranks in (1, 2, 4):
        workdir = decktest.run("bonded_block.in", {}, "launcher", ranks)
        logs[ranks] = read_log(workdir)
        decktest.cleanup(workdir)
    breaks = logs[1].strip().splitlines()[1:]
    decktest.require(len(breaks) >= 10, "the block fails: %d bonds broke" % len(breaks))
    decktest.require(all(int(line.split(",")[0]) > RESTART_STEP for line in breaks),
                     "no bond breaks before the restart step %d" % RESTART_STEP)
    for ranks in (2, 4):
        decktest.require(logs[ranks] == logs[1], "broken-bond log on %d ranks identical to 1 rank" % ranks)
    for entry in decktest.entry_points_available():
        if entry == "launcher":
            continue
        workdir = decktest.run("bonded_block.in", {}, entry, 2)
        decktest.require(read_log(workdir) == logs[1], "broken-bond log through %s on 2 ranks identical" % entry)
        decktest.cleanup(workdir)

    first = decktest.run("bonded_block.in", {"stage": 1, "restartStep": RESTART_STEP}, "launcher", 2)
    second = decktest.run("bonded_block.in", {"stage": 2}, "launcher", 4, workdir_from=first)
    decktest.require(read_log(second) == logs[1],
                     "run restarted at step %d (2 ranks, then 4) logs the same breaks as the "
                     "uninterrupted run" % RESTART_STEP)
    decktest.cleanup(second)


def test_periodic():
    logs = {}
    for ranks, grid in GRIDS.items():
        workdir = decktest.run("bonded_block.in", dict(PERIODIC, processorGrid=grid), "launcher", ranks)
        logs[ranks] = read_log(workdir)
        decktest.cleanup(workdir)
    breaks = [line.split(",") for line in logs[1].strip().splitlines()[1:]]
    decktest.require(len(breaks) >= 10, "the periodic layer fails: %d bonds broke" % len(breaks))
    across = [b for b in breaks if int(b[3]) - int(b[2]) == ACROSS_X]
    decktest.require(len(across) >= 4, "%d of them across the periodic x boundary" % len(across))
    steps = [int(b[0]) for b in breaks]
    decktest.require(min(steps) < PERIODIC_RESTART_STEP < max(steps),
                     "bonds break before and after the restart step %d" % PERIODIC_RESTART_STEP)
    for ranks in (2, 4):
        decktest.require(logs[ranks] == logs[1], "periodic layer: broken-bond log on %d ranks (grid %s) identical "
                         "to 1 rank" % (ranks, GRIDS[ranks]))
    first = decktest.run("bonded_block.in", dict(PERIODIC, stage=1, restartStep=PERIODIC_RESTART_STEP,
                                                 processorGrid=GRIDS[2]), "launcher", 2)
    second = decktest.run("bonded_block.in", dict(PERIODIC, stage=2, processorGrid=GRIDS[4]), "launcher", 4,
                          workdir_from=first)
    decktest.require(read_log(second) == logs[1],
                     "periodic layer restarted at step %d (2 ranks, then 4) logs the same breaks as the "
                     "uninterrupted run" % PERIODIC_RESTART_STEP)
    decktest.cleanup(second)


if __name__ == "__main__":
    if sys.argv[1:] not in ([], ["periodic"]):
        sys.exit("usage: check_bonded_block.py [periodic]")
    decktest.main(test_periodic if sys.argv[1:] == ["periodic"] else test)
