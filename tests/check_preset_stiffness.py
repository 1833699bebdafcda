# SPDX-License-Identifier: GPL-2.0-or-later
"""K_n* per resolution preset where the decks read it (calibration/report.py's
write_calibrated, examples/<soil>_soil/calibrated.in, examples/common/calibrated_stiffness.in):
  - calibrate.py's writer adds the preset it calibrated and keeps the presets the
    committed file already had (a copy of the examples stands in for them);
  - the coarse deck's bin stage on a small bin, 1 rank, in that copy: preset quick is
    built with its own K_n* (bin_state.in's built_ballNormalStiffness), preset default,
    which the file does not give, with soil.in's 6000 N/m; a -var ballNormalStiffness
    still wins over the calibrated value."""
import argparse
import os
import re
import shutil
import sys
import tempfile

import check_presets
import decktest

sys.path.insert(0, os.path.join(decktest.ROOT, "calibration"))
import report  # noqa: E402
import run_tillage  # noqa: E402

EXAMPLES = os.path.join(decktest.ROOT, "examples")


def examples_copy(workdir):
    copy = os.path.join(workdir, "examples")
    shutil.copytree(os.path.join(EXAMPLES, "common"), os.path.join(copy, "common"))
    shutil.copytree(os.path.join(EXAMPLES, "coarse_soil"), os.path.join(copy, "coarse_soil"))
    # The copy gives only converged, whatever the committed file calibrates.
    path = os.path.join(copy, "coarse_soil", "calibrated.in")
    with open(path) as handle:
        kept = [line for line in handle if not report.CALIBRATED_LINE.match(line.strip())]
    with open(path, "w") as handle:
        handle.writelines(kept)
        handle.write("# converged: an earlier calibration\nvariable calibratedBallNormalStiffness_converged index 5555\n")
    return copy


def write_quick(copy, workdir):
    """calibrate.py's writer, as --publish runs it, with the examples at the copy."""
    # Seven significant digits, as the calibration's runs are given K_n (draught_stage.stiffness_text):
    # a deck reading calibrated.in runs the K_n the calibration ran, not a rounded neighbour.
    summary = {"soil": "coarse", "stiffness": 2345.6789, "calibrated": True, "target": 472.3, "rounds": [],
               "search": {"draught": 470.0, "standard_error": 5.0, "stiffness": 2345.6789,
                          "points": {2345.6789: [465, 475]}}}
    options = argparse.Namespace(preset="quick", publish=True, stage="draught", output_dir=workdir)
    saved = run_tillage.EXAMPLES_DIR
    run_tillage.EXAMPLES_DIR = copy
    try:
        paths = report.write_calibrated([summary], options)
    finally:
        run_tillage.EXAMPLES_DIR = saved
    path = os.path.join(copy, "coarse_soil", "calibrated.in")
    entries = report.read_calibrated(path)
    decktest.require(paths == {"calibrated_coarse": path} and
                     {k: v[0] for k, v in entries.items()} == {"quick": "2.345679e+03", "converged": "5555"},
                     "calibrated.in: quick written beside the converged preset it had: %s" % entries)


def built(bin_dir):
    with open(os.path.join(bin_dir, "bin_state.in")) as handle:
        match = re.search(r"^variable built_ballNormalStiffness equal (\S+)$", handle.read(), re.M)
    return float(match.group(1))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-preset-stiffness-")
    copy = examples_copy(workdir)
    write_quick(copy, workdir)
    for preset, expected in (("quick", 2345.679), ("default", 6000.0)):
        bin_dir = os.path.join(workdir, preset)
        lines = check_presets.deck(bin_dir, examples_dir=copy, preset=preset)
        decktest.require(built(bin_dir) == expected, "preset %s: bin built with K_n %g N/m (expected %g)%s"
                         % (preset, built(bin_dir), expected, "" if preset != "quick" else ": " + next(
                             (l for l in lines if l.startswith("ballNormalStiffness ")), "no line")))
    # An input error stops the deck before the bin: the stiffness line is printed first.
    lines = check_presets.deck(os.path.join(workdir, "given"), examples_dir=copy, preset="quick",
                               ballNormalStiffness=7000, bladeDepth=-0.1)
    decktest.require("ballNormalStiffness 7000 N/m; the calibrated K_n* of preset quick: 2345.679 N/m (calibrated.in)"
                     in lines, "-var ballNormalStiffness 7000 wins over the calibrated 2345.679 N/m")
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
