# SPDX-License-Identifier: GPL-2.0-or-later
"""fix damping/local does not depend on where it stands among the fixes: the sphere
thrown upwards (tests/decks/falling_sphere.in) with the damping fix before and
after fix gravity writes the same trajectory, and while it rises its velocity after
k steps is the closed form v0 - k dt g (1 + alpha), the first step included (the
forces of the run's setup are damped too, after every fix has added its own).
On 1 and 2 MPI ranks. Usage: check_damping_order.py ALPHA"""
import sys

import decktest

GRAVITY = 9.81      # m/s^2
LAUNCH_SPEED = 2.0  # m/s, the deck's default
TIME_STEP = 1e-4    # s, the deck's
VELOCITY_TOLERANCE = 1e-9  # m/s: rounding over ~1500 steps; a step's undamped half kick is 1e-4


def test(alpha):
    outputs = {}
    for ranks in (1, 2):
        for first in (1, 0):
            workdir = decktest.run("falling_sphere.in", {"dampingAlpha": alpha, "dampingFirst": first},
                                   "launcher", ranks)
            with open(workdir + "/sphere.dat") as handle:
                outputs[(ranks, first)] = handle.read()
            table = decktest.read_table(workdir + "/sphere.dat")
            rising = 0
            for t, vz in zip(table["time"], table["vz"]):
                expected = LAUNCH_SPEED - round(t / TIME_STEP) * TIME_STEP * GRAVITY * (1 + alpha)
                if expected <= 0.0:
                    break
                rising += 1
                decktest.require(abs(vz - expected) < VELOCITY_TOLERANCE,
                                 "np%d damping %s gravity, t = %.4f s: vz = %.12f m/s, closed form %.12f"
                                 % (ranks, "before" if first else "after", t, vz, expected))
            decktest.require(rising >= 10, "np%d: %d samples while rising" % (ranks, rising))
            decktest.cleanup(workdir)
    for key, text in outputs.items():
        decktest.require(text == outputs[(1, 0)],
                         "np%d, damping %s gravity: the same trajectory as np1, damping after"
                         % (key[0], "before" if key[1] else "after"))


if __name__ == "__main__":
    decktest.main(lambda: test(float(sys.argv[1])))
