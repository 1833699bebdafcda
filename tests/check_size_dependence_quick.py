# SPDX-License-Identifier: GPL-2.0-or-later
"""examples/size_dependence.py --quick: the experiments on what carries the size dependence,
on the reduced scene (the size curve at 20 and 16 mm), run from a fresh git clone of HEAD
with the default folders. Every experiment's runs are in the table with two seeds and a
finite draught; the gap runs moved the bonds per particle the way the gap went; the blade's
contact spring is the one that gives the 16 mm size's contact at 20 mm; the doubled cut has
40 mm particles with twice the 20 mm cut's K_n, every length and time of the reduced scene x 2
and gravity / 2 (the similarity the experiment rests on), and four times its UEE; every
reading is finite; the section, CSV and PNG are written into examples/output/accuracy_report;
the clone's git status stays clean; --publish with --quick is refused (one line, exit 2); and
a second call runs nothing."""
import csv
import math
import os
import tempfile

import decktest
import fresh_clone


def study(clone, *extra):
    proc = fresh_clone.run_study(clone, "size_dependence.py", ["--soil", "coarse", "--quick"] + list(extra),
                                 None if extra else "size_dependence.py --quick")
    return proc if extra else proc.stdout


def one(rows, experiment, start):
    found = [r for r in rows if r["experiment"] == experiment and r["case"].startswith(start)]
    decktest.require(len(found) == 1, "one row of %s, %s... (%d)" % (experiment, start, len(found)))
    return found[0]


def test():
    workdir = tempfile.mkdtemp(prefix="soil-size-dependence-")
    clone = fresh_clone.clone(workdir)
    fresh_clone.require_refused(study(clone, "--publish"), "size_dependence.py: error: --publish with --quick would "
                                "replace the shipped study with the pipeline check's", "--quick --publish")
    first = study(clone)
    folder = os.path.join(clone, "examples", "output", "accuracy_report")
    table = os.path.join(folder, "accuracy", "size_dependence.csv")
    for path in (table, os.path.join(folder, "ACCURACY.md"), os.path.join(folder, "accuracy",
                                                                          "coarse_size_dependence.png")):
        decktest.require(os.path.getsize(path) > 0, "%s written" % os.path.basename(path))
    with open(table) as handle:
        rows = list(csv.DictReader(handle))
    decktest.require({r["experiment"] for r in rows} == {"size", "bond network", "blade contact", "cut in particles"},
                     "every experiment in the table")
    for r in rows:
        decktest.require(r["seeds"] == "2" and float(r["draught_N"]) > 0 and math.isfinite(float(r["draught_se_N"])),
                         "%s, %s: two seeds, draught %s +- %s N" % (r["experiment"], r["case"], r["draught_N"],
                                                                    r["draught_se_N"]))
    low, high = one(rows, "bond network", "bondGap 0.03"), one(rows, "bond network", "bondGap 0.07")
    decktest.require(float(high["bonds_per_particle"]) > float(low["bonds_per_particle"]) and
                     low["core_solid_fraction"] == high["core_solid_fraction"],
                     "the wider gap bonds more (%s, %s per particle) in the same packing"
                     % (low["bonds_per_particle"], high["bonds_per_particle"]))
    rule = [r for r in rows if r["case"].endswith("(the rule)")]
    decktest.require(len(rule) == 1 and rule[0]["diameter_m"] == "0.016", "the gap rule's run at 16 mm")
    deck = one(rows, "size", "d = 20 mm")
    spring = one(rows, "blade contact", "blade contact spring")
    given = dict(item.split("=") for item in spring["inputs"].split())
    # K_n K_b / (K_n + K_b) = 0.8 K_n / 2 at K_b = K_n 0.8 / 1.2.
    decktest.require(math.isclose(float(given["bladeNormalStiffness"]) * 1.2 / 0.8,
                                  float(spring["ball_normal_stiffness_N_m"]), rel_tol=1e-5),
                     "the blade spring of the 16 mm contact: %s N/m" % given["bladeNormalStiffness"])
    deep = one(rows, "cut in particles", "cut x 2")
    doubled = dict(item.split("=") for item in deep["inputs"].split())
    reduced = {"binLength": 0.6, "binWidth": 0.4, "binSoilDepth": 0.15, "bladeDepth": 0.1, "cutLength": 0.3,
               "steadyStartDistance": 0.15, "bladeWidth": 0.1, "bladeThickness": 0.01, "gravity": 9.81,
               "settleCheckTime": 0.02, "outputInterval": 0.005}
    for name, value in reduced.items():
        factor = 0.5 if name == "gravity" else 2.0
        decktest.require(math.isclose(float(doubled[name]), factor * value, rel_tol=1e-6),
                         "the doubled cut's %s = %s (the reduced scene's %g x %g)" % (name, doubled[name], value, factor))
    decktest.require(doubled["particleDiameter"] == "0.04" and math.isclose(
        float(deep["ball_normal_stiffness_N_m"]), 2 * float(deck["ball_normal_stiffness_N_m"]), rel_tol=1e-5),
        "the doubled cut's particles: 40 mm, K_n twice the 20 mm cut's")
    decktest.require(math.isclose(float(deep["uee_N"]), 4 * float(deck["uee_N"]), rel_tol=1e-5),
                     "the doubled cut's UEE %s N is four times the 20 mm cut's %s N" % (deep["uee_N"], deck["uee_N"]))
    with open(os.path.join(folder, "ACCURACY.md")) as handle:
        report = handle.read()
    decktest.require("## What carries the size dependence" in report and "share of the size change it removes" in
                     report and "% difference" in report, "ACCURACY.md has the section and its readings")
    lines = report.splitlines()
    start = lines.index("| candidate | reading | value | ± | of |") + 2
    readings = lines[start:lines.index("", start)]
    decktest.require(len(readings) >= 5 and not any("| – |" in line or "nan" in line for line in readings),
                     "every reading finite (%d)" % len(readings))
    decktest.require(" [cached]" not in first, "the first call ran every point")
    fresh_clone.require_clean(clone, "size_dependence.py --quick")
    fresh_clone.require_all_cached(study(clone))
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
