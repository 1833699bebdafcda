# SPDX-License-Identifier: GPL-2.0-or-later
"""Can the draught, phi and c be met together? From the sensitivity table's changes
(per e-fold or per unit) and the gaps between the targets and the calibrated point,
the smallest change of the micro-parameters that closes all three gaps to first
order (calibration/README.md, "Meeting the three targets together"). Plain Python,
no LIGGGHTS: tests/check_sensitivity_solve.py runs it on known linear responses."""
import math

QUANTITIES = ("draught", "phi", "c")
# Linear range: at most this many of the table's steps (x/÷ 1.25, +- 0.1, +- 0.02) away.
TABLE_STEPS = 2.0


def solve3(matrix, right):
    """x of a 3x3 system by Gaussian elimination with partial pivoting; None if singular."""
    rows = [list(matrix[i]) + [right[i]] for i in range(3)]
    for k in range(3):
        pivot = max(range(k, 3), key=lambda i: abs(rows[i][k]))
        if abs(rows[pivot][k]) < 1e-12:
            return None
        rows[k], rows[pivot] = rows[pivot], rows[k]
        for i in range(k + 1, 3):
            factor = rows[i][k] / rows[k][k]
            rows[i] = [a - factor * b for a, b in zip(rows[i], rows[k])]
    x = [0.0] * 3
    for k in (2, 1, 0):
        x[k] = (rows[k][3] - sum(rows[k][j] * x[j] for j in range(k + 1, 3))) / rows[k][k]
    return x


def minimum_norm(columns, gaps):
    """u minimising |u| with sum_p columns[p] u_p = gaps (3-vectors): u = A^T (A A^T)^-1 g."""
    gram = [[sum(col[i] * col[j] for col in columns) for j in range(3)] for i in range(3)]
    y = solve3(gram, gaps)
    return None if y is None else [sum(col[i] * y[i] for i in range(3)) for col in columns]


def combination(parameters, gaps, tolerances):
    """The smallest change, in table steps, that closes the three gaps to first order.

    parameters: name -> {"step": the table's step (ln 1.25 or the unit step),
                         "change": (d draught, d phi, d c) per e-fold or unit,
                         "room": (lowest, highest) change in e-folds or units the bounds allow}
    gaps: target - calibrated value of (draught N, phi deg, c Pa); tolerances: what counts
    as met for each (N, deg, Pa). Rows are scaled by the tolerances, columns by the steps.
    A parameter the solution pushes past a bound is held there and the rest solved again.
    Returns {"changes": name -> change (e-folds or units), "steps": name -> change in steps,
    "largest_steps", "within_range", "met_at_start", "solvable"}."""
    scaled_gaps = [g / t for g, t in zip(gaps, tolerances)]
    fixed, changes = {}, None
    free = [p for p in sorted(parameters) if all(math.isfinite(v) for v in parameters[p]["change"])]
    while True:
        remaining = list(scaled_gaps)
        for name, value in fixed.items():
            col = parameters[name]["change"]
            remaining = [r - col[i] * value / tolerances[i] for i, r in enumerate(remaining)]
        names = [p for p in free if p not in fixed]
        columns = [[parameters[p]["change"][i] * parameters[p]["step"] / tolerances[i] for i in range(3)]
                   for p in names]
        steps = minimum_norm(columns, remaining) if columns else None
        if steps is None:
            return {"changes": {}, "steps": {}, "largest_steps": math.inf, "within_range": False,
                    "met_at_start": all(abs(g) <= 1 for g in scaled_gaps), "solvable": False}
        changes = dict(fixed, **{p: u * parameters[p]["step"] for p, u in zip(names, steps)})
        outside = [p for p in names if not parameters[p]["room"][0] <= changes[p] <= parameters[p]["room"][1]]
        if not outside:
            break
        for p in outside:
            low, high = parameters[p]["room"]
            fixed[p] = min(max(changes[p], low), high)
    in_steps = {p: changes[p] / parameters[p]["step"] for p in changes}
    largest = max((abs(u) for u in in_steps.values()), default=0.0)
    return {"changes": changes, "steps": in_steps, "largest_steps": largest, "within_range": largest <= TABLE_STEPS,
            "met_at_start": all(abs(g) <= 1 for g in scaled_gaps), "solvable": True}


def predicted(parameters, result, centre):
    """First-order values of (draught, phi, c) after the change."""
    return [centre[i] + sum(parameters[p]["change"][i] * result["changes"][p] for p in result["changes"])
            for i in range(3)]
