# SPDX-License-Identifier: GPL-2.0-or-later
"""calibration/sensitivity_solve.py on known linear responses, without LIGGGHTS: the
combination closes the three gaps exactly to first order, is the smallest such change
(in table steps, rows scaled by the tolerances), holds a parameter the bounds stop at
its bound and solves with the rest, says so when the columns cannot close the gaps
(rank < 3) or when the gaps are already within tolerance, and marks a change of more
than two table steps as outside the table's range."""
import math
import os
import sys

import decktest

sys.path.insert(0, os.path.join(decktest.ROOT, "calibration"))
import sensitivity_solve  # noqa: E402

STEP = math.log(1.25)
FREE = (-math.inf, math.inf)


def table(changes, rooms=None):
    return {name: {"step": STEP, "change": change, "room": (rooms or {}).get(name, FREE)}
            for name, change in changes.items()}


def closes(parameters, result, gaps):
    got = sensitivity_solve.predicted(parameters, result, [0.0, 0.0, 0.0])
    return all(abs(a - b) <= 1e-9 * max(1.0, abs(b)) for a, b in zip(got, gaps))


def test():
    tolerances = [5.0, 1.0, 100.0]
    parameters = table({"a": [100.0, 1.0, 0.0], "b": [0.0, 4.0, 200.0], "c": [50.0, 0.0, 400.0],
                        "d": [10.0, 2.0, 100.0]})
    gaps = [20.0, 3.0, -150.0]
    result = sensitivity_solve.combination(parameters, gaps, tolerances)
    decktest.require(result["solvable"] and closes(parameters, result, gaps),
                     "four parameters: the combination closes the gaps: %s" % result["changes"])
    # Any other solution adds a null-space vector of the scaled system, and is longer.
    columns = [[parameters[p]["change"][i] * STEP / tolerances[i] for i in range(3)] for p in sorted(parameters)]
    norm = math.sqrt(sum(u * u for u in result["steps"].values()))
    null = [1.0, 0.0, 0.0, 0.0]
    for _ in range(50):  # project a vector onto the null space of the scaled 3x4 matrix
        residual = [sum(col[i] * n for col, n in zip(columns, null)) for i in range(3)]
        fix = sensitivity_solve.minimum_norm(columns, residual)
        null = [n - f for n, f in zip(null, fix)]
    other = [u + 0.5 * n for u, n in zip([result["steps"][p] for p in sorted(parameters)], null)]
    decktest.require(math.sqrt(sum(u * u for u in other)) > norm and
                     max(abs(sum(col[i] * n for col, n in zip(columns, null))) for i in range(3)) < 1e-9,
                     "the combination is the smallest in table steps (%.4f; another solution %.4f)"
                     % (norm, math.sqrt(sum(u * u for u in other))))
    bounded = table({"a": [100.0, 1.0, 0.0], "b": [0.0, 4.0, 200.0], "c": [50.0, 0.0, 400.0],
                     "d": [10.0, 2.0, 100.0]}, {"b": (-math.inf, 0.0)})
    free_b = result["changes"]["b"]
    held = sensitivity_solve.combination(bounded, gaps, tolerances)
    decktest.require(free_b > 0 and held["changes"]["b"] == 0.0 and closes(bounded, held, gaps),
                     "b pushed past its bound (%.4f > 0) is held there and the rest close the gaps: %s"
                     % (free_b, held["changes"]))
    flat = table({"a": [100.0, 1.0, 0.0], "b": [200.0, 2.0, 0.0]})
    stuck = sensitivity_solve.combination(flat, gaps, tolerances)
    decktest.require(not stuck["solvable"] and not stuck["within_range"],
                     "two parallel columns cannot close three gaps: not solvable")
    met = sensitivity_solve.combination(parameters, [4.0, -0.5, 90.0], tolerances)
    decktest.require(met["met_at_start"], "gaps within the tolerances: met at the calibrated point")
    far = sensitivity_solve.combination(table({"a": [1.0, 0.0, 0.0], "b": [0.0, 1.0, 0.0], "c": [0.0, 0.0, 1.0]}),
                                        [5.0, 0.0, 0.0], [1.0, 1.0, 1.0])
    decktest.require(abs(far["largest_steps"] - 5.0 / STEP) < 1e-9 and not far["within_range"],
                     "a change of %.1f table steps is outside the table's range" % far["largest_steps"])
    print("figure: combination %s (%.3f steps at most)" % (
        ", ".join("%s %+.4f e-folds" % item for item in sorted(result["changes"].items())), result["largest_steps"]))


if __name__ == "__main__":
    decktest.main(test)
