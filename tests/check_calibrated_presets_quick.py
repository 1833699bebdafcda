# SPDX-License-Identifier: GPL-2.0-or-later
"""examples/accuracy_cost.py --calibrated --quick: the calibrated presets' study on the
reduced scene (two sizes, 20 and 16 mm), run from a fresh git clone of HEAD with the
default folders. Each size's K_n is calibrated (the UEE target within the standard
error of the calibrated draught, K_n* at the default size = K_n* x 20 mm / d), the validation set
ran at K_n* (vertical force and draughts at rake 30 and 90 deg and depth 0.075 m,
each beside its UEE; the furrow width, measured again on one grid, ACCURACY.md naming the
20 mm cells, and beside it the same grid's furrow depth, area and ridge height and the
disturbed area; the bins' solid fraction and bonds per particle), the coarser size's differences are those of its values from the
finer one's, the section "Calibrated presets" of ACCURACY.md and the PNG are written
into examples/output/accuracy_report, the clone's git status stays clean, --publish
with --quick is refused (one line, exit 2), a second call runs nothing, and a call whose
budget the finer size's predicted runs exceed still reads that size from the cache; with
that size's depth 0.075 m cuts taken out of the cache, it is listed as calibrated, not
validated. Each
preset's line names the chosen size, or the nearest and exactly the quantities beyond the
target."""
import csv
import glob
import json
import math
import os
import tempfile

import decktest
import fresh_clone


def study(clone, *extra):
    proc = fresh_clone.run_study(clone, "accuracy_cost.py", ["--calibrated", "--soil", "coarse", "--quick"] +
                                 list(extra), None if extra else "accuracy_cost.py --calibrated --quick")
    return proc if extra else proc.stdout


def value(rows, diameter, quantity, column="mean"):
    found = [r for r in rows if r["diameter_m"] == diameter and r["quantity"] == quantity]
    decktest.require(len(found) == 1, "one row of %s at d = %s m (%d)" % (quantity, diameter, len(found)))
    return float(found[0][column]) if found[0][column] else None


def test():
    workdir = tempfile.mkdtemp(prefix="soil-calibrated-")
    clone = fresh_clone.clone(workdir)
    fresh_clone.require_refused(study(clone, "--publish"), "accuracy_cost.py: error: --publish with --quick would "
                                "replace the shipped study with the pipeline check's", "--quick --publish")
    first = study(clone)
    folder = os.path.join(clone, "examples", "output", "accuracy_report")
    table = os.path.join(folder, "accuracy", "calibrated_presets.csv")
    for path in (table, os.path.join(folder, "ACCURACY.md"),
                 os.path.join(folder, "accuracy", "coarse_calibrated_error_vs_cost.png")):
        decktest.require(os.path.getsize(path) > 0, "%s written" % os.path.basename(path))
    with open(table) as handle:
        rows = list(csv.DictReader(handle))
    decktest.require({r["diameter_m"] for r in rows} == {"0.02", "0.016"}, "both sizes in the table")
    for d, ratio in (("0.02", 1.0), ("0.016", 0.8)):
        draught, error = value(rows, d, "calibrated draught"), value(rows, d, "calibrated draught", "standard_error")
        target = value(rows, d, "calibrated draught", "uee")
        decktest.require(abs(draught - target) <= error, "d = %s m calibrated: %.2f +- %.2f N against the UEE's %.2f N"
                         % (d, draught, error, target))
        stiffness, at_default = value(rows, d, "K_n*"), value(rows, d, "K_n* at the default size")
        decktest.require(stiffness > 0 and math.isclose(at_default, stiffness / ratio, rel_tol=1e-5),
                         "d = %s m: K_n* %.5g N/m, %.5g N/m given at the decks' size" % (d, stiffness, at_default))
        for quantity in ("vertical force", "draught, rake 30 deg", "draught, rake 90 deg", "draught, depth 0.075 m"):
            decktest.require(value(rows, d, quantity) is not None and value(rows, d, quantity) != 0,
                             "d = %s m: %s measured" % (d, quantity))
        for quantity in ("draught, rake 30 deg", "draught, rake 90 deg", "draught, depth 0.075 m"):
            decktest.require(value(rows, d, quantity, "uee") > 0, "d = %s m: the UEE beside %s" % (d, quantity))
    for d in ("0.02", "0.016"):
        packing, bonds = value(rows, d, "core solid fraction"), value(rows, d, "bonds per particle")
        decktest.require(0.4 < packing < 0.75 and 2 < bonds < 12 and math.isclose(
            value(rows, d, "bonds per area x d^2"), 3 * packing * bonds / (2 * math.pi), rel_tol=1e-4),
            "d = %s m: the bins' solid fraction %.4f, %.3f bonds per particle, 3 phi Z / (2 pi)" % (d, packing, bonds))
    for d in ("0.02", "0.016"):
        width = value(rows, d, "furrow width")
        decktest.require(width is not None and width > 0, "d = %s m: furrow width %s m measured" % (d, width))
        surface = {q: value(rows, d, q) for q in ("furrow depth", "furrow area", "ridge height", "disturbed area")}
        decktest.require(all(v is not None and v >= 0 for v in surface.values()) and surface["furrow area"] > 0 and
                         value(rows, d, "furrow area", "difference_percent") is None,
                         "d = %s m: the furrow on the grid, outside the validation error: %s" % (d, surface))
    for quantity in ("vertical force", "draught, rake 90 deg"):
        coarse, fine = value(rows, "0.02", quantity), value(rows, "0.016", quantity)
        decktest.require(value(rows, "0.016", quantity, "difference_percent") is None and math.isclose(
            value(rows, "0.02", quantity, "difference_percent"), 100 * (coarse - fine) / abs(fine), rel_tol=1e-4,
            abs_tol=1e-4), "%s: the 20 mm size's difference is from the 16 mm reference's value" % quantity)
    with open(os.path.join(folder, "ACCURACY.md")) as handle:
        report = handle.read()
    decktest.require("## Calibrated presets" in report and "| 20.0 |" in report and "| 16.0 |" in report and
                     "reference" in report and "y cells of 20 mm" in report and
                     "| d (mm) | furrow width (m) | furrow depth (m) |" in report,
                     "ACCURACY.md has the section with both sizes and the furrow's grid")
    for name, target in (("quick", 15), ("default", 5), ("converged", 2)):
        found = [line for line in report.splitlines() if line.startswith("- %s (within %d %% of the finest): "
                                                                          % (name, target))]
        decktest.require(len(found) == 1, "ACCURACY.md names the %s preset" % name)
        beyond = {r["quantity"] for r in rows if r["diameter_m"] == "0.02" and r["difference_percent"] and
                  abs(float(r["difference_percent"])) > target}
        if beyond:
            decktest.require("the nearest, d = 20.0 mm" in found[0] and all(
                ("the %s (" % q in found[0]) == (q in beyond) for q in {r["quantity"] for r in rows}),
                "%s: 20 mm misses it by exactly %s: %s" % (name, sorted(beyond), found[0]))
        else:
            decktest.require("d = 20.0 mm, " in found[0] and "the decks'" not in found[0],
                             "%s: the decks' 20 mm chosen, no cost beside it: %s" % (name, found[0]))
    decktest.require(" [cached]" not in first, "the first call ran every point")
    fresh_clone.require_clean(clone, "accuracy_cost.py --calibrated --quick")
    fresh_clone.require_all_cached(study(clone))
    tight = fresh_clone.run_study(clone, "accuracy_cost.py", ["--calibrated", "--soil", "coarse", "--quick",
                                                              "--budget-minutes", "0.01"], "a 0.6 s budget").stdout
    fresh_clone.require_all_cached(tight)
    decktest.require("skipped" not in tight, "beyond the budget, the cached 16 mm size is read, not skipped")
    with open(table) as handle:
        decktest.require({r["diameter_m"] for r in csv.DictReader(handle)} == {"0.02", "0.016"},
                         "both sizes in the table of the call beyond the budget")
    hidden = 0
    for path in glob.glob(os.path.join(clone, "calibration", "runs", "coarse", "*", "result.json")):
        with open(path) as handle:
            variables = json.load(handle)["variables"]
        if variables.get("bladeDepth") == "0.075" and variables.get("particleDiameter") == "0.016":
            os.rename(os.path.dirname(path) + ".json", os.path.dirname(path) + ".json.hidden")  # the cut's record
            hidden += 1
    decktest.require(hidden == 2, "the 16 mm size's two depth 0.075 m cuts taken out of the cache (%d)" % hidden)
    partial = fresh_clone.run_study(clone, "accuracy_cost.py", ["--calibrated", "--soil", "coarse", "--quick",
                                                                "--budget-minutes", "0.01"], "a 0.6 s budget, "
                                    "the 16 mm validation cut short").stdout
    with open(os.path.join(folder, "ACCURACY.md")) as handle:
        report = handle.read()
    decktest.require("d = 0.016 m: skipped (calibrated, not validated)" in partial and
                     "| 16.0 | calibrated, not validated: expected " in report,
                     "a size calibrated in the cache, its validation not, is listed as such:\n%s" % partial)
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
