# SPDX-License-Identifier: GPL-2.0-or-later
"""The size scaling of examples/accuracy_cost.py keeps the bulk stiffness and
strength of a bonded soil (examples/README.md, "Accuracy and cost"): a
simple-cubic bonded block pulled apart and pushed together at two particle
sizes, with K_n ∝ d, bond stiffness per area ∝ 1/d, strengths in Pa unchanged
(and the strain rate ∝ 1/d, so that both run the same steps: dt ∝ d), has the
same modulus and peak stress at both sizes and the closed forms of the lattice:
tension E = k̄·Ā/d, peak σ̄_c·Ā/d²; compression E = (k_n + k̄·Ā)/d, Ā = π(d/2)²."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples"))
import decktest  # noqa: E402
from accuracy_cost import size_scaled_stiffness  # noqa: E402

D0, CONTACT_KN0, BOND_KN0, BOND_SIGMA = 0.01, 1000.0, 1e8, 1e4  # m, N/m, Pa/m, Pa
STRAIN_RATE0 = 0.1  # 1/s at D0


def run_block(d, pull):
    contact, bond = size_scaled_stiffness(CONTACT_KN0, BOND_KN0, d, D0)
    rate = (1 if pull else -1) * STRAIN_RATE0 * D0 / d
    workdir = decktest.run("scaled_block.in", {"d": d, "contactKn": contact, "bondKn": bond,
                                               "bondSigma": BOND_SIGMA, "strainRate": rate,
                                               "steps": 6000 if pull else 1200})
    table = decktest.read_table(os.path.join(workdir, "block.txt"))
    decktest.cleanup(workdir)
    return [(abs(strain), stress if pull else -stress)
            for strain, stress in zip(table["strain"], table["stress(Pa)"])]


def slope(points):
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    return sum((x - mx) * (y - my) for x, y in points) / sum((x - mx) ** 2 for x, _ in points)


def near(value, reference, tolerance, what):
    decktest.require(abs(value - reference) <= tolerance * abs(reference),
                     "%s: %.6g, expected %.6g within %g %%" % (what, value, reference, 100 * tolerance))


def test():
    area = math.pi * (D0 / 2) ** 2
    tension_modulus = BOND_KN0 * area / D0
    compression_modulus = (CONTACT_KN0 + BOND_KN0 * area) / D0
    peak_stress = BOND_SIGMA * area / D0 ** 2
    results = {}
    for d in (D0, 2 * D0):
        pulled = run_block(d, True)
        peak = max(stress for _, stress in pulled)
        loading = [(e, s) for e, s in pulled if 0.2 * peak <= s <= 0.6 * peak and e < 0.012]
        pushed = [(e, s) for e, s in run_block(d, False) if e >= 3e-4]
        results[d] = (slope(loading), peak, slope(pushed))
        near(results[d][0], tension_modulus, 0.02, "d = %g m: tension modulus (Pa)" % d)
        near(results[d][1], peak_stress, 0.02, "d = %g m: peak tensile stress (Pa)" % d)
        near(results[d][2], compression_modulus, 0.02, "d = %g m: compression modulus (Pa)" % d)
    for k, name in enumerate(("tension modulus", "peak stress", "compression modulus")):
        near(results[2 * D0][k], results[D0][k], 1e-6, "%s at 2d against d" % name)


if __name__ == "__main__":
    decktest.main(test)
