# SPDX-License-Identifier: GPL-2.0-or-later
"""Runs LIGGGHTS decks through one of the extension's entry points and reads
what they write. Entry points:
  launcher  liggghts-soil (our launcher)
  preload   Debian's liggghts with LD_PRELOAD=libliggghts_soil_preload.so
  overlay   liggghts-soil-overlay (LIGGGHTS built from source with src_extension)
The tools are found as examples/soil_tools.py finds them; CTest sets their
environment variables (SOIL_LAUNCHER, SOIL_PRELOAD_LIBRARY, SOIL_STOCK_LIGGGHTS,
SOIL_OVERLAY, SOIL_BLADE, SOIL_UEE)."""
import math
import os
import shutil
import subprocess
import sys
import tempfile

TESTS_DIR = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(TESTS_DIR)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import soil_tools  # noqa: E402  (examples/soil_tools.py)

DECK_DIR = os.path.join(TESTS_DIR, "decks")
ENTRY_POINTS = ("launcher", "preload", "overlay")
read_table = soil_tools.read_table
read_csv = soil_tools.read_csv


class DeckFailure(AssertionError):
    pass


def entry_points_available():
    """The launcher and preload always; the overlay when it was built."""
    return [e for e in ENTRY_POINTS if e != "overlay" or os.environ.get("SOIL_OVERLAY")]


def command(entry, ranks):
    """(mpirun prefix and executable, environment) of an entry point."""
    if entry not in ENTRY_POINTS:
        raise ValueError("unknown entry point " + entry)
    env = dict(os.environ)
    exported = ()
    if entry == "preload":
        env["LD_PRELOAD"] = soil_tools.find_tool("preload")
        exported = ("LD_PRELOAD",)
    exe = soil_tools.find_tool({"launcher": "launcher", "preload": "stock", "overlay": "overlay"}[entry])
    return soil_tools.mpirun(ranks, exported) + [exe], env


def run(deck, variables=None, entry="launcher", ranks=1, timeout=600, expect_error=None,
        workdir_from=None):
    """Runs tests/decks/<deck> in a fresh directory (or in workdir_from, to
    continue from the files an earlier run left); returns that directory.
    With expect_error, the run must fail with that text on screen."""
    workdir = workdir_from or tempfile.mkdtemp(
        prefix="soil-%s-%s-np%d-" % (deck.split(".")[0], entry, ranks))
    exe, env = command(entry, ranks)
    args = exe + ["-in", os.path.join(DECK_DIR, deck), "-log", "log.liggghts", "-var", "deckdir", DECK_DIR]
    for name, value in (variables or {}).items():
        args += ["-var", name, str(value)]
    code, lines = soil_tools.run(args, workdir, env=env, timeout=timeout)
    screen = "\n".join(lines)
    if expect_error is not None:
        if code == 0 and not soil_tools.error_lines(lines):
            raise DeckFailure("%s ran although it should fail with %r" % (deck, expect_error))
        if expect_error not in screen:
            raise DeckFailure("%s failed without the expected message %r:\n%s"
                              % (deck, expect_error, screen[-3000:]))
        return workdir
    if code != 0 or soil_tools.error_lines(lines):
        raise DeckFailure("%s failed (%s, %d ranks, rc %d):\n%s" % (deck, entry, ranks, code, screen[-4000:]))
    return workdir


def require(condition, message):
    if not condition:
        raise DeckFailure(message)
    print("ok:", message)


def main(test):
    """Runs test() and turns a failure into a non-zero exit with its message."""
    try:
        test()
    except (DeckFailure, soil_tools.SoilError) as failure:
        print("FAILED:", failure)
        sys.exit(1)


def run_calibrate(workdir, *extra):
    """calibration/calibrate.py on the coarse soil's reduced scene, its cache, outputs and
    RESULTS.md in workdir: (exit status, output lines)."""
    command = [sys.executable, os.path.join(ROOT, "calibration", "calibrate.py"), "--soil", "coarse", "--reduced",
               "--cache-dir", os.path.join(workdir, "runs"), "--output-dir", workdir,
               "--results", os.path.join(workdir, "RESULTS.md")] + list(extra)
    return soil_tools.run(command, workdir, timeout=900)


def coarse_deck_screen(name, value, workdir):
    """The screen output of examples/coarse_soil/soil.in run by hand (the launcher, no
    log) with one input set: for the decks' own input checks, which stop it early."""
    examples = os.path.join(ROOT, "examples")
    proc = subprocess.run([os.environ["SOIL_LAUNCHER"], "-in", os.path.join(examples, "coarse_soil", "soil.in"),
                           "-log", "none", "-var", "examplesDir", examples, "-var", name, value],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8", errors="replace",
                          timeout=120, cwd=workdir)
    return proc.stdout


def cleanup(workdir):
    if not os.environ.get("SOIL_KEEP_TEST_OUTPUT"):
        shutil.rmtree(workdir, ignore_errors=True)


def bonded_pair_time_steps(mass_a, radius_a, mass_b, radius_b, contact_kn, contact_kt, bond_kn, bond_ks,
                           bond_rm):
    """1/omega (s) of the normal, shear, bending and twist modes of two bonded spheres and the
    critical step, the smallest with shear and bending combined: the closed forms of the kernel's
    bondCriticalTimeSteps (src_extension/README.md, "Critical time step")."""
    inertia_a, inertia_b = 0.4 * mass_a * radius_a ** 2, 0.4 * mass_b * radius_b ** 2
    bond_radius = bond_rm * min(radius_a, radius_b)
    area = math.pi * bond_radius ** 2
    inverse_mass = 1 / mass_a + 1 / mass_b
    inverse_inertia = 1 / inertia_a + 1 / inertia_b
    rolling = radius_a ** 2 / inertia_a + radius_b ** 2 / inertia_b
    normal = (contact_kn + bond_kn * area) * inverse_mass
    shear = (contact_kt + bond_ks * area) * (inverse_mass + rolling)
    bending = bond_kn * math.pi * bond_radius ** 4 / 4 * inverse_inertia
    twist = bond_ks * math.pi * bond_radius ** 4 / 2 * inverse_inertia
    return [1 / math.sqrt(w) for w in (normal, shear, bending, twist, max(normal, twist, shear + bending))]
