# SPDX-License-Identifier: GPL-2.0-or-later
"""examples/accuracy_cost.py --quick: the study's pipeline on the reduced scene
(two sizes, two time steps, one seed), run from a fresh git clone of HEAD with
the default folders. The files are written into examples/output/accuracy_report,
every number in them is finite, every run built its own bin (so its wall time is
whole), the clone's git status stays clean (the committed ACCURACY.md, runs CSV,
plots and presets.in untouched), --publish with --quick is refused (one line, exit
2), and a second call reuses every cached run and runs nothing, keeping the section
"Calibrated presets" that accuracy_cost.py --calibrated writes into ACCURACY.md and the section
"What carries the size dependence" that size_dependence.py writes."""
import csv
import math
import os
import tempfile

import decktest
import fresh_clone


def study(clone, *extra):
    proc = fresh_clone.run_study(clone, "accuracy_cost.py", ["--soil", "coarse", "--quick", "--budget-minutes", "20"] +
                                 list(extra), None if extra else "accuracy_cost.py --quick")
    return proc if extra else proc.stdout


def test():
    workdir = tempfile.mkdtemp(prefix="soil-accuracy-")
    clone = fresh_clone.clone(workdir)
    fresh_clone.require_refused(study(clone, "--publish"), "accuracy_cost.py: error: --publish with --quick would "
                                "replace the shipped study and presets with the pipeline check's", "--quick --publish")
    folder = os.path.join(clone, "examples", "output", "accuracy_report")
    cache = os.path.join(clone, "examples", "output", "accuracy")
    first = study(clone)
    runs = os.path.join(folder, "accuracy", "coarse_runs.csv")
    for path in (runs, os.path.join(folder, "ACCURACY.md"),
                 os.path.join(folder, "accuracy", "coarse_error_vs_cost.png"),
                 os.path.join(folder, "accuracy", "coarse_draught_vs_diameter.png")):
        decktest.require(os.path.getsize(path) > 0, "%s written" % os.path.basename(path))
    with open(runs) as handle:
        rows = list(csv.DictReader(handle))
    decktest.require(len(rows) == 3, "three runs: d = 20 and 16 mm at dt fraction 0.5, d = 20 mm at 0.3")
    for column in ("draught_mean_N", "draught_std_N", "relative_error", "wall_s", "particle_steps"):
        decktest.require(all(math.isfinite(float(r[column])) and float(r[column]) >= 0 for r in rows),
                         "%s finite and >= 0 in every run" % column)
    decktest.require(all(float(r["draught_mean_N"]) > 0 for r in rows), "every draught positive")
    with open(os.path.join(folder, "coarse_soil", "presets.in")) as handle:
        presets = [line.split() for line in handle if line.startswith("variable preset")]
    sizes = {float(r["particleDiameter_m"]) for r in rows}
    decktest.require(all(len(p) == 4 and p[2] == "index" for p in presets) and
                     all(float(p[3]) in sizes for p in presets if p[1].startswith("presetDiameter_")),
                     "presets.in written, each preset at a size that ran (%s)" % [p[1:] for p in presets])
    decktest.require("3 runs, 3 new" in first, "the first call ran all three")
    left = [name for name in os.listdir(cache) if name != "coarse"]
    left += [name for name in os.listdir(os.path.join(cache, "coarse")) if ".bins." in name]
    decktest.require(not left, "each run built its own bin and removed it, none shared or left (%s)" % left)
    fresh_clone.require_clean(clone, "accuracy_cost.py --quick")
    report = os.path.join(folder, "ACCURACY.md")
    with open(report, "a") as handle:  # as accuracy_cost.py --calibrated and size_dependence.py write theirs
        handle.write("\n## Calibrated presets\n\nthe calibrated study's table\n"
                     "\n## What carries the size dependence\n\nthe experiments' table\n")
    second = study(clone)
    decktest.require("3 runs, 0 new" in second, "the second call reused all three from the cache")
    with open(report) as handle:
        text = handle.read()
    decktest.require(text.count("## Calibrated presets\n\nthe calibrated study's table") == 1 and
                     text.count("## What carries the size dependence\n\nthe experiments' table") == 1 and
                     "# Accuracy and cost of the tillage scene" in text,
                     "the rewritten ACCURACY.md keeps the calibrated presets' and the size dependence's sections")
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
