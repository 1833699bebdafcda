# SPDX-License-Identifier: GPL-2.0-or-later
"""A bonded block dragged until bonds break gives the same broken-bond log on
1, 2 and 4 MPI ranks and through every entry point (launcher, LD_PRELOAD,
source overlay), and a run restarted before the failure (written on 2 ranks,
continued on 4) gives the same log as the uninterrupted run."""
import os

import decktest

RESTART_STEP = 250  # before the first break (step 299)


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


if __name__ == "__main__":
    decktest.main(test)
