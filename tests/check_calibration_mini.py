# SPDX-License-Identifier: GPL-2.0-or-later
"""A two-point miniature of the K_n calibration on the reduced tillage scene:
bracket, one root-finding step, CSV, PNG and RESULTS.md written; a second
invocation reuses every cached run and reports the same numbers."""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

import decktest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def calibrate(workdir):
    args = [sys.executable, os.path.join(ROOT, "calibration", "calibrate.py"), "--soil", "coarse",
            "--reduced", "--bracket", "1e3", "3e4", "--bracket-points", "2", "--max-iterations", "1",
            "--jobs", "2", "--cache-dir", os.path.join(workdir, "runs"), "--output-dir", workdir,
            "--results", os.path.join(workdir, "RESULTS.md")]
    proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8",
                          errors="replace", timeout=900)
    print(proc.stdout)
    decktest.require(proc.returncode in (0, 1), "calibrate.py finished (exit %d)" % proc.returncode)
    with open(os.path.join(workdir, "calibration_runs.csv")) as handle:
        return proc.stdout, list(csv.DictReader(handle))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-calibration-mini-")
    first_output, first = calibrate(workdir)
    decktest.require(2 <= len(first) <= 3, "%d DEM runs (2 bracket points + at most 1 step)" % len(first))
    draughts = [float(r["draught_mean_N"]) for r in first]
    decktest.require(all(d > 0 and math.isfinite(d) for d in draughts), "draughts finite and positive: %s" % draughts)
    stiffness = sorted((float(r["ballNormalStiffness_N_m"]), float(r["draught_mean_N"])) for r in first)
    decktest.require(all(b[1] > a[1] for a, b in zip(stiffness, stiffness[1:])),
                     "draught increases with K_n: %s" % stiffness)
    decktest.require("K_n* =" in first_output or "not calibrated:" in first_output,
                     "the outcome is stated (K_n* or why not)")
    for name in ("draught_vs_stiffness.png", "RESULTS.md"):
        decktest.require(os.path.getsize(os.path.join(workdir, name)) > 0, name + " written")
    second_output, second = calibrate(workdir)
    decktest.require(all(r["cached"] == "1" for r in second), "second invocation reuses every cached run")
    decktest.require([r["draught_mean_N"] for r in second] == [r["draught_mean_N"] for r in first],
                     "second invocation reports the same draughts")
    if not os.environ.get("SOIL_KEEP_TEST_OUTPUT"):
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    decktest.main(test)
