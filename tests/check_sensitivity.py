# SPDX-License-Identifier: GPL-2.0-or-later
"""calibration/sensitivity.py on a tiny scene: the reduced tillage scene and the small
shear box, one parameter (the bond strength scale, 1 / 1.25 and 1.25 around 1) at
K_n = 2000 N/m, two seeds and two specimens a side. sensitivity.csv is written into
the default output folder of a fresh clone (git status stays clean) with one row whose
changes per e-fold are the two sides' difference over ln(1.25^2), every number finite, and
sensitivity_combination.csv with the calibrated point beside the three targets (one
parameter cannot close three gaps: no combination is run), each row naming the build of
its runs;
the sides of the bond radius multiplier stop at its bound 1 (one-sided there); an
unknown parameter is one line and exit status 2."""
import math
import os
import sys
import tempfile

import decktest
import fresh_clone
from decktest import soil_tools

sys.path.insert(0, os.path.join(decktest.ROOT, "calibration"))
import sensitivity  # noqa: E402


def test():
    decktest.require(sensitivity.sides("bondRadiusMultiplier", 1.0) == (0.8, 1.0) and
                     sensitivity.sides("rollingFrictionCoefficient", 0.0) == (0.0, 0.1),
                     "sides stop at the bounds: R_m (0.8, 1.0), mu_r (0.0, 0.1)")
    workdir = tempfile.mkdtemp(prefix="soil-sensitivity-")
    clone = fresh_clone.clone(workdir)
    command = [sys.executable, os.path.join(clone, "calibration", "sensitivity.py"), "--soil", "coarse", "--reduced",
               "--shear-scene", "small", "--shear-specimens", "2", "--stiffness", "coarse", "2000"]
    code, lines = soil_tools.run(command + ["--parameters", "bondGapp"], clone)
    decktest.require(code == 2 and len(lines) == 1 and lines[0].startswith("sensitivity.py: error: unknown parameter "
                                                                           "bondGapp"),
                     "an unknown parameter: one line, exit 2 (%d): %s" % (code, lines[:2]))
    code, lines = soil_tools.run(command + ["--parameters", "bondStrengthScale"], clone, timeout=1500)
    print("\n".join(lines))
    decktest.require(code == 0, "sensitivity.py ran (exit %d)" % code)
    rows = decktest.read_csv(os.path.join(clone, "examples", "output", "calibration", "sensitivity", "sensitivity.csv"))
    decktest.require(len(rows) == 1 and rows[0]["parameter"] == "bondStrengthScale" and rows[0]["per"] == "e-fold",
                     "one row, bondStrengthScale per e-fold")
    row = rows[0]
    span = math.log(float(row["value_high"]) / float(row["value_low"]))
    for side, change in (("draught_%s_N", "draught_change_N"), ("friction_angle_%s_deg", "friction_angle_change_deg"),
                         ("cohesion_%s_Pa", "cohesion_change_Pa")):
        expected = (float(row[side % "high"]) - float(row[side % "low"])) / span
        decktest.require(math.isfinite(expected) and abs(float(row[change]) - expected) <= 1e-3 * max(1.0, abs(expected)),
                         "%s = %s, the sides' difference over ln(1.25^2) (%.4g)" % (change, row[change], expected))
    decktest.require(all(math.isfinite(float(row[k])) and float(row[k]) >= 0 for k in
                         ("draught_change_se_N", "friction_angle_change_se_deg", "cohesion_change_se_Pa")),
                     "standard errors finite: %s" % [row[k] for k in ("draught_change_se_N",
                                                                     "friction_angle_change_se_deg",
                                                                     "cohesion_change_se_Pa")])
    combined = decktest.read_csv(os.path.join(clone, "examples", "output", "calibration", "sensitivity",
                                              "sensitivity_combination.csv"))
    quantities = {r["name"]: r for r in combined if r["kind"] == "quantity"}
    decktest.require(sorted(quantities) == ["c", "draught", "phi"] and
                     float(quantities["phi"]["target"]) == 35.0 and float(quantities["c"]["target"]) == 2000.0 and
                     all(math.isfinite(float(r["calibrated"])) and float(r["tolerance"]) > 0 for r in
                         quantities.values()) and
                     not [r for r in combined if r["kind"] == "parameter"],
                     "sensitivity_combination.csv: the calibrated point's draught, phi and c beside their targets; "
                     "one parameter cannot close three gaps, so no combination is run: %s" % combined)
    build = soil_tools.build_digest(soil_tools.find_tool("launcher"))[:12]
    decktest.require(all(r["build"] == build for r in combined),
                     "sensitivity_combination.csv names the build of its runs (%s) in every row" % build)
    fresh_clone.require_clean(clone, "sensitivity.py")
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
