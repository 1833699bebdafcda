# SPDX-License-Identifier: GPL-2.0-or-later
"""fix parallel_bond/critical_step publishes the bonded pair's critical time step
(src_extension/README.md, "Critical time step"): the closed form of each mode,
the same value the model checks at run time, and clear errors for bad input."""
import math
import os

import decktest

RADIUS, DENSITY = 0.004, 2650.0                 # m, kg/m^3
KN, KT, BOND_KN, BOND_KS, BOND_RM = 3e3, 1e3, 4e6, 1e6, 0.8  # the deck's springs

BAD_INPUTS = [
    ("radius 0 density 2650", "radius (m) must be a number > 0, got '0'"),
    ("radius 0.004 density -1", "density (kg/m^3) must be a number > 0, got '-1'"),
    ("radius 0.004", "radius and density are required"),
    ("radius 0.004 density 2650 type 2", "type must be an atom type in 1..1, got '2'"),
    ("radius 0.004 density 2650 type 1.5", "type must be an atom type in 1..1, got '1.5'"),
    ("radius 0.004 density 2650 size 3", "unknown keyword 'size'"),
    ("radius", "keyword 'radius' without value"),
]


def closed_form():
    """normal, shear, bending, twist, critical (s) of two equal bonded spheres."""
    mass = DENSITY * 4 / 3 * math.pi * RADIUS ** 3
    return decktest.bonded_pair_time_steps(mass, RADIUS, mass, RADIUS, KN, KT, BOND_KN, BOND_KS, BOND_RM)


def test():
    workdir = decktest.run("critical_step.in", {}, "launcher")
    with open(os.path.join(workdir, "critical_step.txt")) as handle:
        published = [float(v) for v in handle.read().split()[1:]]
    decktest.cleanup(workdir)
    expected = closed_form()
    published = published[1:] + published[:1]  # f_ID[1..4] first, then the scalar
    for name, value, reference in zip(("normal", "shear", "bending", "twist", "critical"),
                                      published, expected):
        decktest.require(abs(value - reference) <= 1e-12 * reference,
                         "%s step %.9g s = closed form %.9g s" % (name, value, reference))
    decktest.cleanup(decktest.run("critical_step.in", {"stepFactor": 0.99}, "launcher"))
    decktest.require(True, "0.99 x the published step passes the model's own check")
    decktest.cleanup(decktest.run("critical_step.in", {"stepFactor": 1.01}, "launcher",
                                  expect_error="is above the critical time step of the bonded particles"))
    decktest.require(True, "1.01 x the published step is refused by the model's check")
    for arguments, message in BAD_INPUTS:
        decktest.cleanup(decktest.run("critical_step.in", {"stepArgs": arguments}, "launcher",
                                      expect_error=message))
        decktest.require(True, "%r rejected with %r" % (arguments, message))


if __name__ == "__main__":
    decktest.main(test)
