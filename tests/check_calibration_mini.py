# SPDX-License-Identifier: GPL-2.0-or-later
"""A two-point miniature of the K_n calibration (--stage draught) on the reduced tillage scene:
bracket, one root-finding step, CSV, PNG and RESULTS.md written; a second
invocation reuses every cached run and reports the same numbers. The cache
key changes with the number of MPI ranks and with the build (a launcher
that differs by one byte). Bad --var input is one line and exit status 2,
before any DEM run."""
import argparse
import math
import os
import shutil
import sys
import tempfile

import decktest
from decktest import soil_tools

CALIBRATE = os.path.join(decktest.ROOT, "calibration", "calibrate.py")
sys.path.insert(0, os.path.dirname(CALIBRATE))
import calibrate as calibration  # noqa: E402  (its cache keys)


def calibrate(workdir):
    code, lines = decktest.run_calibrate(workdir, "--stage", "draught", "--bracket", "1e3", "3e4", "--bracket-points", "2",
                                "--max-iterations", "1", "--jobs", "2")
    output = "\n".join(lines)
    print(output)
    decktest.require(code in (0, 1), "calibrate.py finished (exit %d)" % code)
    return output, decktest.read_csv(os.path.join(workdir, "calibration_runs.csv"))


def check_bad_input(workdir):
    code, lines = decktest.run_calibrate(workdir, "--var", "bladeDepht", "0.1")
    decktest.require(code == 2 and len(lines) == 1 and
                     lines[0].startswith("calibrate.py: error: unknown deck variable 'bladeDepht' (known: "),
                     "calibrate.py --var bladeDepht 0.1: one line, exit 2 (%d): %s" % (code, lines[:3]))
    decktest.require(not os.path.exists(os.path.join(workdir, "runs")), "no DEM run was started")


def run_key(options, stiffness=1e3):
    runs = calibration.DraughtRuns("coarse", options, {})
    return calibration.cache_key("coarse", stiffness, runs.settings)


def check_cache_keys(workdir):
    options = argparse.Namespace(var=[], reduced=True, ranks=1, cache_dir=os.path.join(workdir, "keys"),
                                 launcher=soil_tools.find_tool("launcher"))
    one = run_key(options)
    two = run_key(argparse.Namespace(**dict(vars(options), ranks=2)))
    changed = os.path.join(workdir, "liggghts-soil")
    shutil.copy(options.launcher, changed)
    with open(changed, "ab") as handle:
        handle.write(b"\0")
    other_build = run_key(argparse.Namespace(**dict(vars(options), launcher=changed)))
    decktest.require(len({one, two, other_build}) == 3 and run_key(options) == one,
                     "calibration cache keys: 1 rank %s, 2 ranks %s, a launcher one byte longer %s; "
                     "the same inputs give the same key" % (one, two, other_build))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-calibration-mini-")
    check_bad_input(workdir)
    check_cache_keys(workdir)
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
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
