# SPDX-License-Identifier: GPL-2.0-or-later
"""The virtual direct-shear example end to end on its small sample (2 MPI
ranks): peak shear stresses finite, positive and increasing with the normal
stress, a finite fitted c and phi, and the CSV, PNG and table written. This
checks the pipeline, not the soil: the small sample is too coarse for that."""
import math
import os
import subprocess
import sys
import tempfile

import decktest

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                      "examples", "direct_shear", "run_direct_shear.py")
OUTPUTS = ("direct_shear_peaks.csv", "direct_shear_envelope.csv", "direct_shear_curves.csv",
           "direct_shear.png", "direct_shear_table.txt")


def test():
    out = tempfile.mkdtemp(prefix="soil-direct-shear-small-")
    proc = subprocess.run([sys.executable, SCRIPT, "--small", "--ranks", "2",
                           "--launcher", os.environ["SOIL_LAUNCHER"], "--output-dir", out],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8",
                          errors="replace", timeout=600)
    print(proc.stdout[-2500:])
    decktest.require(proc.returncode == 0, "run_direct_shear.py --small finished (rc %d)" % proc.returncode)
    for name in OUTPUTS:
        path = os.path.join(out, name)
        decktest.require(os.path.isfile(path) and os.path.getsize(path) > 0, "%s written" % name)
    with open(os.path.join(out, "direct_shear.png"), "rb") as handle:
        decktest.require(handle.read(8) == b"\x89PNG\r\n\x1a\n", "direct_shear.png is a PNG")

    peaks = sorted(decktest.read_csv(os.path.join(out, "direct_shear_peaks.csv")),
                   key=lambda row: float(row["target_normal_stress_Pa"]))
    decktest.require(len(peaks) >= 3, "%d normal stresses sheared" % len(peaks))
    taus = [float(row["peak_shear_stress_Pa"]) for row in peaks]
    decktest.require(all(math.isfinite(t) and t > 0 for t in taus),
                     "peak shear stresses finite and positive: %s Pa" % ", ".join("%.0f" % t for t in taus))
    decktest.require(all(a < b for a, b in zip(taus, taus[1:])),
                     "peak shear stress increases with the normal stress")
    created = [int(row["bonds_created"]) for row in peaks]
    decktest.require(all(n > 0 for n in created), "bonds created in every sample: %s" % created)

    envelope = {row["quantity"]: row for row in
                decktest.read_csv(os.path.join(out, "direct_shear_envelope.csv"))}
    c = float(envelope["cohesion"]["dem"])
    phi = float(envelope["friction_angle"]["dem"])
    decktest.require(math.isfinite(c) and math.isfinite(phi) and 0 < phi < 90,
                     "fitted envelope finite: c = %.0f Pa, phi = %.1f deg" % (c, phi))
    decktest.cleanup(out)


if __name__ == "__main__":
    decktest.main(test)
