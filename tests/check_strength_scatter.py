# SPDX-License-Identifier: GPL-2.0-or-later
"""Per-bond strength scatter (settings strength_scatter_cov, strength_weibull_modulus,
strength_scatter_seed of cohesion parallel_bond and parallel_bond/soil) through LIGGGHTS. The
expected factor of every bond is computed here from the formula documented in
src_extension/README.md ("Strength scatter"), independently of the C++ code:
  two_sphere   cohesion parallel_bond: a pulled bond (normal scatter) breaks at f sigma_c A and a
               sheared one (Weibull) at f tau_c A, f the drawn factor of atoms 1-2 (0.1 %)
  soil         cohesion parallel_bond/soil: a pulled bond breaks at f c cot(phi) A (0.1 %)
  block        the bonded block (decks/bonded_block.in) with scatter on: the same broken-bond log
               on 1, 2 and 4 ranks, other than without scatter; every logged break stress at
               least the bond's f times the strength; restarted (2 ranks, then 4) the same log,
               so the factors came back from the restart file; read without scatter or with
               another seed it stops
  vtk          fix parallel_bond/vtk writes each intact bond's drawn factor (strength_factor)
  bad_input    out-of-range settings stop the run with a message naming the setting
Usage: check_strength_scatter.py two_sphere|soil|block|vtk|bad_input"""
import csv
import io
import math
import os
import sys
import xml.etree.ElementTree as ET

import check_two_sphere as pair
import decktest

MASK = (1 << 64) - 1
SEED = 4711


def mix_bits(z):
    """SplitMix64's output function on 64 bits."""
    z = (z + 0x9e3779b97f4a7c15) & MASK
    z = ((z ^ (z >> 30)) * 0xbf58476d1ce4e5b9) & MASK
    z = ((z ^ (z >> 27)) * 0x94d049bb133111eb) & MASK
    return z ^ (z >> 31)


def uniform(key, k):
    """The k-th number of a bond's stream, in (0, 1)."""
    return ((mix_bits((key + k) & MASK) >> 11) + 0.5) / 2.0 ** 53


def strength_factor(id_a, id_b, seed, cov=0.0, modulus=0.0):
    """Factor of the bond between atoms id_a and id_b: normal (cov) or Weibull (modulus)."""
    key = mix_bits(mix_bits(mix_bits(seed) ^ min(id_a, id_b)) ^ max(id_a, id_b))
    if modulus:
        return (-math.log(uniform(key, 0))) ** (1.0 / modulus) / math.gamma(1.0 + 1.0 / modulus)
    k = 0
    while True:
        z = math.sqrt(-2.0 * math.log(uniform(key, k))) * math.cos(2.0 * math.pi * uniform(key, k + 1))
        if 1.0 + cov * z > 0.0:
            return 1.0 + cov * z
        k += 2


def require_close(measured, expected, tolerance, what):
    error = abs(measured / expected - 1)
    decktest.require(error < tolerance, "%s = %.7g, expected %.7g (%.4f%%)"
                     % (what, measured, expected, 100 * error))


def require_distinct(factor, what):
    decktest.require(abs(factor - 1) > 0.02, "%s: drawn factor %.6f tells itself apart from 1" % (what, factor))


def check_two_sphere():
    for mode, scatter in (("tension", {"scatterCov": 0.3}), ("shear", {"weibullModulus": 3.0})):
        factor = strength_factor(1, 2, SEED, scatter.get("scatterCov", 0.0), scatter.get("weibullModulus", 0.0))
        require_distinct(factor, mode)
        closed, spring, strength, stress_column = pair.MODES[mode]
        # Reaches the scattered break at BREAK_STEP, between two steps.
        velocity = factor * closed / spring / (pair.BREAK_STEP * pair.PARAMETERS["dt"])
        rows, log = pair.run("two_sphere_translate.in", vx=velocity if mode == "tension" else 0,
                             vy=velocity if mode == "shear" else 0, vz=0,
                             steps=int(1.2 * pair.BREAK_STEP), scatterSeed=SEED, **scatter)
        index, record = pair.break_index(rows, log, mode)
        measured = (2 * pair.restoring_load(mode, rows[index - 1])[0] -
                    pair.restoring_load(mode, rows[index - 2])[0])
        # One step's load increment is 1/2000 of the break load.
        require_close(measured, factor * closed, 1e-3, "%s: load on B at break, f x closed form" % mode)
        require_close(float(record[stress_column]), factor * strength, 1e-3,
                      "%s: logged %s, f x strength" % (mode, stress_column))


def check_soil():
    cohesion, friction_angle = 2000.0, 35.0  # Pa, degrees: the deck's defaults
    factor = strength_factor(1, 2, SEED, cov=0.2)
    require_distinct(factor, "soil")
    strength = factor * cohesion / math.tan(math.radians(friction_angle))  # Pa
    workdir = decktest.run("soil_two_spheres.in", {
        "bondRuleSettings": "tension_cutoff on strength_scatter_cov 0.2 strength_scatter_seed %d" % SEED,
        # Pulled 1e-9 m a step against 1e9 Pa/m: 1 Pa a step, a 1e-3 resolution or better.
        "loadSteps": int(1.2 * strength) + 100})
    log = decktest.read_csv(os.path.join(workdir, "broken.csv"))
    decktest.cleanup(workdir)
    decktest.require(len(log) == 1 and log[0]["mode"] == "tension", "soil: one bond broke, in tension")
    require_close(float(log[0]["sigma_max_Pa"]), strength, 1e-3, "soil: logged sigma_max, f c cot(phi)")


BLOCK_STRENGTH = 3e3  # Pa, normal and shear strength of decks/bonded_block_model.in
BLOCK_SCATTER = {"scatterCov": 0.3, "scatterSeed": SEED}


def block_log(ranks, variables=None, workdir_from=None):
    workdir = decktest.run("bonded_block.in", dict(BLOCK_SCATTER, **(variables or {})), "launcher", ranks,
                           workdir_from=workdir_from)
    with open(os.path.join(workdir, "broken.csv")) as handle:
        text = handle.read()
    decktest.cleanup(workdir)
    return text


def check_block():
    logs = {ranks: block_log(ranks) for ranks in (1, 2, 4)}
    rows = list(csv.DictReader(io.StringIO(logs[1])))
    decktest.require(len(rows) >= 10, "the block fails with scatter on: %d bonds broke" % len(rows))
    for ranks in (2, 4):
        decktest.require(logs[ranks] == logs[1], "scatter on: broken-bond log on %d ranks identical to 1 rank" % ranks)
    decktest.require(block_log(1, {"scatterCov": 0}) != logs[1], "the log without scatter differs")
    ratios = []
    for row in rows:
        factor = strength_factor(int(row["atomA"]), int(row["atomB"]), SEED, cov=0.3)
        column = "sigma_max_Pa" if row["mode"] in ("tension", "bending") else "tau_max_Pa"
        ratios.append(float(row[column]) / (factor * BLOCK_STRENGTH))
    # A break is detected on the first step at or past the bond's own strength.
    decktest.require(min(ratios) >= 1.0 and max(ratios) < 1.05,
                     "every logged break stress is 1 to 1.05 times its bond's f x strength (%.4f to %.4f)"
                     % (min(ratios), max(ratios)))
    first_break = int(rows[0]["step"])
    restart_step = min(250, first_break - 50)
    first = decktest.run("bonded_block.in", dict(BLOCK_SCATTER, stage=1, restartStep=restart_step), "launcher", 2)
    decktest.require(block_log(4, {"stage": 2}, workdir_from=first) == logs[1],
                     "restarted at step %d, before the first break (step %d), 2 ranks then 4: the "
                     "same log, the drawn factors restored" % (restart_step, first_break))
    first = decktest.run("bonded_block.in", dict(BLOCK_SCATTER, stage=1, restartStep=restart_step), "launcher", 1)
    mismatch = "the bonds were created with other strength scatter settings"
    for settings, what in (({"stage": 2, "scatterCov": 0}, "without scatter"),
                           (dict(BLOCK_SCATTER, stage=2, scatterSeed=SEED + 1), "with another seed")):
        decktest.run("bonded_block.in", settings, "launcher", 1, workdir_from=first, expect_error=mismatch)
        decktest.require(True, "a restart file written with scatter, read %s, stops the run naming the "
                               "settings" % what)
    decktest.cleanup(first)


def check_vtk():
    steps = 200
    workdir = decktest.run("bond_vtk_block.in", dict(BLOCK_SCATTER, frameEvery=steps, steps=steps))
    piece = ET.parse(os.path.join(workdir, "vtk", "bonds_0_0.vtp")).getroot().find("PolyData/Piece")
    data = {a.get("Name"): [float(v) for v in a.text.split()] for a in piece.find("CellData").findall("DataArray")}
    decktest.cleanup(workdir)
    errors = [abs(f / strength_factor(int(a), int(b), SEED, cov=0.3) - 1)
              for a, b, f in zip(data["atomA"], data["atomB"], data["strength_factor"])]
    spread = max(data["strength_factor"]) - min(data["strength_factor"])
    decktest.require(len(errors) == 224 and max(errors) < 1e-11 and spread > 0.5,
                     "strength_factor of each of the %d bonds at step 0 is its drawn factor (largest "
                     "relative deviation %.2g, factors %.3f to %.3f)"
                     % (len(errors), max(errors), min(data["strength_factor"]), max(data["strength_factor"])))


def check_bad_input():
    base = {"vx": 0, "vy": 0, "vz": 0, "steps": 1}
    cases = [
        ({"scatterCov": 0.6, "scatterSeed": 1}, "strength_scatter_cov must be in (0, 0.5]"),
        ({"scatterCov": -0.1, "scatterSeed": 1}, "strength_scatter_cov must be in (0, 0.5]"),
        ({"weibullModulus": 0.5, "scatterSeed": 1}, "strength_weibull_modulus must be >= 1"),
        ({"scatterCov": 0.2, "weibullModulus": 2, "scatterSeed": 1},
         "strength_scatter_cov and strength_weibull_modulus exclude each other"),
        ({"scatterCov": 0.2, "scatterSeed": 0}, "strength_scatter_seed must be an integer in [1, 2147483647]"),
        ({"weibullModulus": 2, "scatterSeed": 2.5}, "strength_scatter_seed must be an integer in [1, 2147483647]"),
    ]
    for settings, message in cases:
        workdir = decktest.run("two_sphere_translate.in", dict(pair.PARAMETERS, **dict(base, **settings)),
                               expect_error=message)
        decktest.cleanup(workdir)
        decktest.require(True, "%s: stops with '%s'" % (settings, message))


SUBTESTS = {"two_sphere": check_two_sphere, "soil": check_soil, "block": check_block, "vtk": check_vtk,
            "bad_input": check_bad_input}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_strength_scatter.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
