# SPDX-License-Identifier: GPL-2.0-or-later
"""Intact parallel bonds are never lost silently (src_extension/README.md, "Keeping the bonds"):
two spheres bonded in a run of one step, then (tests/decks/two_sphere_keep.in)
  - nothing, or the pair style defined again with cohesion parallel_bond: the bond is kept and
    breaks in tension at the closed form sigma*A when B is pulled away (1%);
  - unfix, the fix defined again, a pair style without the parallel bond: the run stops with an
    error naming the 1 intact bond, on 1 and on 2 ranks (each rank owns one sphere);
  - fix_modify delete_bonds yes, then unfix: deleted with a warning naming the count, after
    which B is pulled away without any force."""
import math

import check_two_sphere as pair
import decktest

STEPS = int(1.2 * pair.BREAK_STEP)
# A and B on either side of x = 0, where two ranks split the box.
CENTRES = {"ax": -pair.DISTANCE_0 / 2, "bx": pair.DISTANCE_0 / 2}
STOPS = [
    ("unfix", "unfix bonds deletes 1 intact bonds: keep the fix defined to keep them"),
    ("redefine", "fix bonds parallel_bond/create defined again deletes its 1 intact bonds"),
    ("pairStyleOther", "fix bonds parallel_bond/create holds 1 intact bonds, which the pair style does not compute"),
    ("badModify", "delete_bonds needs yes or no"),
]


def variables(action):
    return dict(pair.PARAMETERS, action=action, vx=pair.loading_rate("tension"), steps=STEPS, **CENTRES)


def check_kept(action):
    rows, log = pair.run("two_sphere_keep.in", **variables(action))
    index, record = pair.break_index(rows, log, "tension")
    closed = pair.MODES["tension"][0]
    measured = (2 * pair.restoring_load("tension", rows[index - 1])[0] -
                pair.restoring_load("tension", rows[index - 2])[0])
    pair.require_close(measured, closed, 0.01, "action %s: the kept bond breaks at sigma*A (N)" % action)


def test():
    for action in ("none", "pairStyleBond"):
        check_kept(action)
    for ranks in (1, 2):
        for action, message in STOPS:
            workdir = decktest.run("two_sphere_keep.in", variables(action), "launcher", ranks, expect_error=message)
            decktest.require(True, "action %s on %d ranks stops with '%s'" % (action, ranks, message))
            decktest.cleanup(workdir)
    workdir = decktest.run("two_sphere_keep.in", variables("delete"), "launcher")
    with open(workdir + "/log.liggghts") as handle:
        screen = handle.read()
    warning = "unfix bonds deletes 1 intact bonds (fix_modify bonds delete_bonds yes)"
    decktest.require(warning in screen, "deliberate deletion warns: '%s'" % warning)
    table = decktest.read_table(workdir + "/force.dat")
    largest = max(math.sqrt(fx ** 2 + fy ** 2 + fz ** 2) for fx, fy, fz in zip(table["fx2"], table["fy2"], table["fz2"]))
    decktest.require(len(table["fx2"]) >= STEPS and largest == 0.0,
                     "after the deletion B is pulled away without force (largest %g N)" % largest)
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
