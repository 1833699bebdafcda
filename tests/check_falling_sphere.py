# SPDX-License-Identifier: GPL-2.0-or-later
"""fix damping/local on a sphere thrown upwards: deceleration g(1+alpha) while
rising and acceleration g(1-alpha) while falling (within 0.5%), on 1 and 2 MPI
ranks, through every entry point, with identical output everywhere.
Usage: check_falling_sphere.py ALPHA"""
import sys

import decktest

GRAVITY = 9.81  # m/s^2


def slope(times, values):
    n = len(times)
    mean_t = sum(times) / n
    mean_v = sum(values) / n
    num = sum((t - mean_t) * (v - mean_v) for t, v in zip(times, values))
    den = sum((t - mean_t) ** 2 for t in times)
    return num / den


def phase_acceleration(table, rising):
    pairs = [(t, v) for t, v in zip(table["time"], table["vz"])
             if (v > 0.05 if rising else v < -0.05)]
    decktest.require(len(pairs) >= 5, "enough samples in the %s phase" % ("rising" if rising else "falling"))
    return slope([p[0] for p in pairs], [p[1] for p in pairs])


def test(alpha):
    outputs = {}
    for entry in decktest.entry_points_available():
        for ranks in (1, 2):
            workdir = decktest.run("falling_sphere.in", {"dampingAlpha": alpha}, entry, ranks)
            with open(workdir + "/sphere.dat") as handle:
                outputs[(entry, ranks)] = handle.read()
            table = decktest.read_table(workdir + "/sphere.dat")
            for rising, expected in ((True, -GRAVITY * (1 + alpha)), (False, -GRAVITY * (1 - alpha))):
                measured = phase_acceleration(table, rising)
                error = abs(measured / expected - 1)
                decktest.require(error < 0.005, "%s np%d alpha %g %s: a = %.5f m/s^2, expected %.5f (%.3f%%)"
                                 % (entry, ranks, alpha, "rising" if rising else "falling",
                                    measured, expected, 100 * error))
            decktest.cleanup(workdir)
    reference_key = ("launcher", 1)
    for key, text in outputs.items():
        decktest.require(text == outputs[reference_key],
                         "%s np%d output identical to launcher np1" % key)


if __name__ == "__main__":
    decktest.main(lambda: test(float(sys.argv[1])))
