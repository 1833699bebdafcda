# SPDX-License-Identifier: GPL-2.0-or-later
"""cohesion parallel_bond and fix parallel_bond/create reject bad input with a
clear error naming the keyword and its valid range."""
import decktest

BAD_INPUTS = [
    ({"bondSigma": 0}, "bondNormalStrength must be > 0 (Pa)"),
    ({"bondTau": -1}, "bondShearStrength must be > 0 (Pa)"),
    ({"bondKn": 0}, "bondNormalStiffness must be > 0 (Pa/m)"),
    ({"bondRm": 0}, "bondRadiusMultiplier must be > 0"),
    ({"createArgs": "gap 1.5"}, "gap must be in [0, 1)"),
    ({"createArgs": "gap"}, "keyword without value"),
    ({"createArgs": "spacing 0.1"}, "unknown keyword 'spacing'"),
    ({"timeStep": 1e-2}, "is above the critical time step of the bonded particles"),
    # A periodic box must hold one nearest image of every bond: 0.016 m < 2 x 0.0103 m.
    ({"boundaryStyle": "p f f", "boxHalf": 0.008}, "the periodic box length in x, 0.016 m, must exceed twice the bonds' reach"),
    ({"cohesionModel": "off"}, "fix parallel_bond/create needs pair_style gran with 'cohesion parallel_bond'"),
    ({"cohesionModel": "parallel_bond bending maybe"}, "unknown option or wrong keyword order: 'maybe'"),
]


def test():
    workdir = decktest.run("bond_input.in", {}, "launcher")
    decktest.require(True, "the valid two-sphere deck runs")
    decktest.cleanup(workdir)
    # The bonds' reach is the ghost cutoff the model sets, guarded at run time: any skin will do.
    workdir = decktest.run("bond_input.in", {"skin": 1e-6}, "launcher")
    decktest.require(True, "a neighbour skin of 1e-6 m runs (no static reach rule)")
    decktest.cleanup(workdir)
    workdir = decktest.run("bond_input.in", {"boundaryStyle": "p p p", "boxHalf": 0.011}, "launcher")
    decktest.require(True, "a periodic box of 0.022 m, twice the bonds' reach and more, runs")
    decktest.cleanup(workdir)
    for variables, message in BAD_INPUTS:
        workdir = decktest.run("bond_input.in", variables, "launcher", expect_error=message)
        decktest.require(True, "%s rejected with %r" % (variables, message))
        decktest.cleanup(workdir)
    workdir = decktest.run("bond_input.in", {"timeStep": 1e-2,
                                             "cohesionModel": "parallel_bond critical_timestep_error off"},
                           "launcher")
    with open(workdir + "/log.liggghts", errors="replace") as handle:
        log = handle.read()
    decktest.require("WARNING" in log and "above the critical time step" in log,
                     "critical_timestep_error off downgrades the time-step error to a warning")
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
