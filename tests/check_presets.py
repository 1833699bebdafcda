# SPDX-License-Identifier: GPL-2.0-or-later
"""The tillage decks' resolution presets (-var preset, examples/common/preset.in and
the soil's presets.in), on the bin stage of a small coarse bin, 1 rank:
  - every preset the coarse presets.in gives builds its bin at its particle diameter,
    and, at one K_n, its critical step over the default's is its size ratio within 1e-9 (the
    springs scale with d and the bond stiffnesses per area with 1/d, so that
    dt ∝ √(m/k) ∝ d: examples/README.md, "Accuracy and cost"); the default preset
    is the deck without one (same step to all digits);
  - the cut stage refuses a bin built with another preset;
  - an unknown preset, a preset together with particleDiameter, and a preset the
    soil's presets.in does not give stop the deck with an ERROR naming them."""
import os
import re
import shutil
import tempfile

import decktest
from decktest import soil_tools

import run_tillage  # noqa: E402  (its bin_state.in line pattern)

EXAMPLES = os.path.join(decktest.ROOT, "examples")
# Small enough to settle in seconds, at least 6 of the largest 27 mm particles across,
# with a blade and cut that fit it.
SMALL_BIN = {"binLength": 0.25, "binWidth": 0.25, "binSoilDepth": 0.2}
SHORT_CUT = {"bladeDepth": 0.1, "cutLength": 0.15, "steadyStartDistance": 0.1}
FIRST_STEP = re.compile(r"^time step \S+ s = \S+ x the critical step (\S+) s")
PRESET_LINE = re.compile(r"^variable presetDiameter_(\w+) index (\S+)$")
RATIO_LINE = re.compile(r"^variable presetSizeRatio_(\w+) index (\S+)$")


def deck(workdir, examples_dir=EXAMPLES, **variables):
    """Screen lines of the coarse deck run in workdir (1 rank); the cut stage takes the
    bin's size from the bin."""
    os.makedirs(workdir, exist_ok=True)
    settings = dict(SHORT_CUT, **({} if variables.get("stage") == "cut" else SMALL_BIN))
    settings.update(examplesDir=examples_dir, stage="bin", binDir=workdir,
                    soilBlade=soil_tools.find_tool("blade"), soilUee=soil_tools.find_tool("uee"))
    settings.update(variables)
    command = soil_tools.liggghts_command(soil_tools.find_tool("launcher"),
                                          os.path.join(examples_dir, "coarse_soil", "soil.in"), 1, settings)
    return soil_tools.run(command, workdir, timeout=300)[1]


def first_critical_step(lines):
    return float(soil_tools.last_match(lines[:next(i for i, l in enumerate(lines) if FIRST_STEP.match(l)) + 1],
                                       FIRST_STEP, "time step", "the bin stage").group(1))


def built_diameter(bin_dir):
    with open(os.path.join(bin_dir, "bin_state.in")) as handle:
        return float(soil_tools.last_match(handle.read().splitlines(),
                                           re.compile(run_tillage.BUILT_LINE % "particleDiameter"),
                                           "particleDiameter", "bin_state.in").group(1))


def coarse_presets():
    """{name: (diameter, ratio)} of examples/coarse_soil/presets.in."""
    with open(os.path.join(EXAMPLES, "coarse_soil", "presets.in")) as handle:
        lines = [line.strip() for line in handle]
    diameters = {m.group(1): float(m.group(2)) for m in map(PRESET_LINE.match, lines) if m}
    ratios = {m.group(1): float(m.group(2)) for m in map(RATIO_LINE.match, lines) if m}
    decktest.require(set(diameters) == set(ratios) and set(diameters) <= {"quick", "converged"},
                     "coarse presets.in gives a diameter and a ratio for each of its presets (%s)" % sorted(diameters))
    return {name: (diameters[name], ratios[name]) for name in diameters}


def require_error(lines, message, what):
    decktest.require(any(line.startswith("ERROR: " + message) for line in lines),
                     "%s stops the deck with %r" % (what, "ERROR: " + message))


# K_n given, so that the step ratios are the size rule's alone: a preset calibrated in
# calibrated.in runs with its own K_n* (tests/check_preset_stiffness.py).
FIXED = {"ballNormalStiffness": 6000}


def check_presets(workdir):
    plain = deck(os.path.join(workdir, "plain"), **FIXED)
    default = deck(os.path.join(workdir, "default"), preset="default", **FIXED)
    reference = first_critical_step(plain)
    decktest.require(first_critical_step(default) == reference and
                     built_diameter(os.path.join(workdir, "default")) == 0.018,
                     "preset default is the deck without a preset (critical step %.9g s, d 0.018 m)" % reference)
    presets = coarse_presets()
    for name, (diameter, ratio) in sorted(presets.items()):
        bin_dir = os.path.join(workdir, name)
        lines = deck(bin_dir, preset=name, **FIXED)
        step = first_critical_step(lines)
        decktest.require(abs(step / reference - ratio) <= 1e-9 * ratio and built_diameter(bin_dir) == diameter,
                         "preset %s: bin at d = %g m, critical step %.9g s = %.12g x the default's (ratio %g)"
                         % (name, diameter, step, step / reference, ratio))
    if presets:
        name = sorted(presets)[0]
        lines = deck(os.path.join(workdir, name), stage="cut", preset="default", **FIXED)
        require_error(lines, "the bin in %s was built with presetSizeRatio = %s" % (os.path.join(workdir, name),
                                                                                    "%g" % presets[name][1]),
                      "the cut of a preset-%s bin with preset default" % name)
    return presets


def check_bad_presets(workdir):
    require_error(deck(os.path.join(workdir, "bogus"), preset="fastest"),
                  "preset = fastest is not a preset (valid: quick, default, converged)", "preset fastest")
    require_error(deck(os.path.join(workdir, "both"), preset="quick", particleDiameter=0.02),
                  "particleDiameter = 0.02 m and preset = quick", "preset quick with particleDiameter 0.02")
    # A soil whose presets.in gives none: a copy of the examples with an empty one.
    copy = os.path.join(workdir, "examples")
    shutil.copytree(os.path.join(EXAMPLES, "common"), os.path.join(copy, "common"))
    os.makedirs(os.path.join(copy, "coarse_soil"))
    for name in ("soil.in", "calibrated.in"):
        shutil.copy(os.path.join(EXAMPLES, "coarse_soil", name), os.path.join(copy, "coarse_soil"))
    open(os.path.join(copy, "coarse_soil", "presets.in"), "w").close()
    require_error(deck(os.path.join(workdir, "unmeasured"), examples_dir=copy, preset="converged"),
                  "preset = converged is not available for this soil", "a preset presets.in does not give")


def test():
    workdir = tempfile.mkdtemp(prefix="soil-presets-")
    check_bad_presets(workdir)
    presets = check_presets(workdir)
    print("presets: default and %s checked" % (", ".join(sorted(presets)) or "no other"))
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
