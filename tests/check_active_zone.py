# SPDX-License-Identifier: GPL-2.0-or-later
"""The active zone (fix active_zone/mesh, examples/common/active_zone.in) on
the reduced tillage scene (examples/run_tillage.py --reduced, coarse soil, a
fresh bin cache), cut with the travelling window (the default) on 2 ranks, the
wake-only zone (activeZoneRefreeze 0) on 2, 1 and 4 ranks (the cuts on 1 and 4
ranks start from the bin built on 2, --bin-ranks 2), and without a zone on 2:
  - L printed at the start of the cut is activeZoneSafetyFactor x
    D (cot alpha + cot beta*), with beta* from soil-uee --csv; the window's
    thresholds and its draught bound are printed;
  - frozen particles never move: their largest displacement since they froze
    is exactly 0 in every row of active_zone.csv, also for soil frozen again;
    frozen - refrozen + activated is the number frozen at the start in every
    row, the frozen share is frozen / particles; wake only: nothing freezes
    again, frozen never rises, some are frozen at the start and some still at
    the end;
  - wake only, 1, 2 and 4 ranks freeze and activate the same particles at the
    same steps (active_zone.csv identical; with 4 ranks some own no blade triangle);
  - the steady draught with either zone is within DRAUGHT_BOUND of the draught
    without one, and with the window within DRAUGHT_BOUND plus the window's
    printed bound;
  - without the zone (activeZone 0) nothing is frozen and no log is written.
Bad input fails with a message naming the keyword or variable and its range:
the fix's distance, mesh, frozen_group, rest keywords and unknown keywords (a
small deck through the launcher), activeZone, activeZoneSafetyFactor and the
window's variables (the driver). Tools from the environment: SOIL_LAUNCHER,
SOIL_BLADE, SOIL_UEE."""
import csv
import math
import os
import re
import subprocess
import tempfile

import decktest
from check_tillage_reduced import RANKS, driver, run_case

# Relative bound on |draught(zone) - draught(no zone)| / draught(no zone). The
# zone perturbs the cut as a new insertion seed does, and on the reduced scene
# the steady draught of three seeds spreads by a sample std of 1.75% of its
# mean (examples/README.md, "Active zone"); the difference of two such draughts
# has a std of sqrt(2) x 1.75% = 2.5%: three of those.
DRAUGHT_BOUND = 0.075
DEPTH, RAKE = 0.1, 45.0
REST = "rest_speed 0.01 rest_acceleration 0.5 rest_time 0.01 wake_speed 0.1 wake_distance 0.03 every 10"
# (a rest keyword's setting in REST, its replacement, the error expected)
BAD_REST = (
    ("rest_speed 0.01", "rest_speed 0", "rest_speed = 0 is outside its valid range (a speed V > 0 in m/s)"),
    ("rest_acceleration 0.5", "rest_acceleration -1",
     "rest_acceleration = -1 is outside its valid range (an acceleration A > 0 in m/s^2)"),
    ("rest_time 0.01", "rest_time 0", "rest_time = 0 is outside its valid range (a time T > 0 in s)"),
    ("wake_speed 0.1", "wake_speed 0.005", "wake_speed = 0.005 m/s is outside its valid range (> rest_speed = 0.01 m/s)"),
    ("wake_distance 0.03", "wake_distance 0",
     "wake_distance = 0 is outside its valid range (a length > 0 in m, from moving soil)"),
    ("every 10", "every 0", "every = 0 is outside its valid range (an integer number of steps >= 1"),
    ("every 10", "every 2.5", "every = 2.5 is outside its valid range"),
    (" wake_distance 0.03", "", "missing keyword 'wake_distance' (rest_speed, rest_acceleration, rest_time, "
     "wake_speed, wake_distance and every go together"),
)  # the reduced scene's D and the deck's alpha
BOUND_LINE = re.compile(r"active zone: refreeze draught bound M A \+ rho W H v V = .* = (\S+) N")
L_LINE = re.compile(r"active zone: L = (\S+) x D \(cot alpha \+ cot beta\*\) = \S+ x (\S+) m = (\S+) m")


def cut_screen(output_dir):
    with open(os.path.join(output_dir, "cut.log")) as handle:
        return handle.read()


def particles(screen):
    """The particle count of the cut's summary line."""
    match = re.search(r"particles: (\d+) at the start of the cut", screen)
    decktest.require(match is not None, "the cut prints its particle count")
    return int(match.group(1))


def read_log(output_dir):
    with open(os.path.join(output_dir, "active_zone.csv")) as handle:
        return [{name: float(value) for name, value in row.items()} for row in csv.DictReader(handle)]


def uee_failure_angle():
    command = [os.environ["SOIL_UEE"], "--width", "0.1", "--rake", str(RAKE), "--depth", str(DEPTH),
               "--density", "1600", "--cohesion", "2000", "--phi", "35", "--delta", "23",
               "--speed", "1.0", "--csv"]
    row = next(csv.DictReader(subprocess.check_output(command, encoding="utf-8").splitlines()))
    return float(row["beta_N_gamma_deg"])


def check_reach(screen):
    match = L_LINE.search(screen)
    decktest.require(match is not None, "the cut prints L at its start")
    factor, reach, distance = (float(value) for value in match.groups())
    beta = math.radians(uee_failure_angle())
    expected = DEPTH * (1.0 / math.tan(math.radians(RAKE)) + 1.0 / math.tan(beta))
    decktest.require(abs(reach - expected) <= 1e-8 * expected,
                     "UEE reach %.10g m = D (cot alpha + cot beta*) = %.10g m" % (reach, expected))
    decktest.require(abs(distance - factor * reach) <= 1e-9 * distance,
                     "L = %g m = safety factor %g x reach" % (distance, factor))


def check_frozen_stay(log, label, natoms):
    start = log[0]["frozen"] + log[0]["activated"] - log[0]["refrozen"]
    decktest.require(all(row["frozen"] - row["refrozen"] + row["activated"] == start for row in log),
                     "%s: frozen - refrozen + activated = %d (frozen at the start) in all %d rows"
                     % (label, start, len(log)))
    decktest.require(all(abs(row["frozen_share"] - row["frozen"] / natoms) <= 1e-12 for row in log),
                     "%s: frozen share = frozen / %d particles in every row" % (label, natoms))
    moved = max(row["frozen_max_displacement_m"] for row in log)
    decktest.require(moved == 0.0, "%s: frozen particles never moved while frozen (largest displacement %g m)"
                     % (label, moved))


def check_wake_only(log, label):
    start = log[0]["frozen"] + log[0]["activated"]
    decktest.require(0 < log[-1]["frozen"] < start and all(row["refrozen"] == 0 for row in log) and
                     all(b["frozen"] <= a["frozen"] for a, b in zip(log, log[1:])),
                     "%s: %d particles frozen at the start, %d still frozen at the end, none frozen again, "
                     "frozen never rises" % (label, start, log[-1]["frozen"]))


def check_bad_fix_input(workdir):
    """The fix's own checks, in a small deck with a one-triangle mesh."""
    with open(os.path.join(workdir, "tool.stl"), "w") as stl:
        stl.write("solid tool\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.1 0 0\n"
                  "   vertex 0 0.1 0\n  endloop\n endfacet\nendsolid tool\n")
    deck = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -1 1 -1 1 -1 1 units box
create_box 2 box
fix tool all mesh/surface file tool.stl type 2
group frozen initialize
fix zone all active_zone/mesh ${zoneArgs}
"""
    with open(os.path.join(workdir, "zone_input.in"), "w") as handle:
        handle.write(deck)
    cases = (
        ("mesh tool distance -0.1 frozen_group frozen", "distance = -0.1 is outside its valid range (a length L > 0 in m"),
        ("mesh tool distance 0 frozen_group frozen", "distance = 0 is outside its valid range"),
        ("mesh nosuch distance 0.2 frozen_group frozen", "mesh 'nosuch' is not the ID of a fix mesh/surface"),
        ("mesh tool frozen_group frozen", "missing keyword 'distance'"),
        ("mesh tool distance 0.2", "missing keyword 'frozen_group'"),
        ("distance 0.2 frozen_group frozen", "missing keyword 'mesh'"),
        ("mesh tool distance 0.2 frozen_group nosuch", "frozen_group 'nosuch' must be an existing group"),
        ("mesh tool distance 0.2 frozen_group all", "frozen_group 'all' must be an existing group other than 'all'"),
        ("mesh tool distance 0.2 frozen_group frozen reach 1", "unknown keyword 'reach' (valid: mesh, distance, frozen_group"),
        ("mesh tool distance 0.2 frozen_group", "keyword 'frozen_group' without value"),
    ) + tuple(("mesh tool distance 0.2 frozen_group frozen " + REST.replace(good, bad), expected)
              for good, bad, expected in BAD_REST)
    exe, env = decktest.command("launcher", 1)
    for args, expected in cases:
        proc = subprocess.run(exe + ["-in", "zone_input.in", "-log", "none", "-var", "zoneArgs", args],
                              cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              encoding="utf-8", errors="replace", timeout=120)
        decktest.require(proc.returncode != 0 and "ERROR" in proc.stdout and expected in proc.stdout,
                         "fix active_zone/mesh %s: fails with %r" % (args, expected))


def check_bad_deck_input(workdir):
    for extra, expected in ((["--var", "activeZone", "2"], "activeZone = 2 is outside its valid range (0 or 1)"),
                            (["--var", "activeZoneSafetyFactor", "-1"],
                             "activeZoneSafetyFactor = -1 is outside its valid range (> 0)"),
                            (["--var", "activeZoneRefreeze", "3"],
                             "activeZoneRefreeze = 3 is outside its valid range (0 or 1)"),
                            (["--var", "activeZoneRestSpeed", "0"],
                             "activeZoneRestSpeed = 0 m/s is outside its valid range (> 0)"),
                            (["--var", "activeZoneWakeSpeed", "0.01"],
                             "activeZoneWakeSpeed = 0.01 m/s is outside its valid range (> activeZoneRestSpeed")):
        code, text = driver(os.path.join(workdir, "bad"), os.path.join(workdir, "bad-bins"), *extra, ranks=1)
        decktest.require(code != 0 and expected in text,
                         "driver with %s fails with %r (exit %d)" % (" ".join(extra), expected, code))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-active-zone-")
    check_bad_fix_input(workdir)
    check_bad_deck_input(workdir)
    cache = os.path.join(workdir, "bins")
    window_dir, wake_dir, off_dir = (os.path.join(workdir, name) for name in ("window", "wake", "off"))
    window, window_screen = run_case(window_dir, cache)
    screen = cut_screen(window_dir)
    check_reach(screen)
    bound = BOUND_LINE.search(screen)
    decktest.require(bound is not None and "active zone: refreeze at rest for rest_time" in screen,
                     "the cut prints the window's thresholds and its draught bound")
    window_log = read_log(window_dir)
    check_frozen_stay(window_log, "window, 2 ranks", particles(window_screen))

    wake, wake_screen = run_case(wake_dir, cache, "--var", "activeZoneRefreeze", "0")
    wake_log = read_log(wake_dir)
    check_frozen_stay(wake_log, "wake only, 2 ranks", particles(wake_screen))
    check_wake_only(wake_log, "wake only, 2 ranks")
    for ranks in (1, 4):
        ranks_dir = "%s-%d" % (wake_dir, ranks)
        code, _ = driver(ranks_dir, cache, "--bin-ranks", str(RANKS), "--var", "activeZoneRefreeze", "0",
                         ranks=ranks)
        decktest.require(code == 0, "the wake-only case on %d ranks runs (exit %d)" % (ranks, code))
        decktest.require(read_log(ranks_dir) == wake_log,
                         "wake only, %d and 2 ranks: the same particles frozen and activated at the same steps "
                         "(%d rows)" % (ranks, len(wake_log)))

    off, _ = run_case(off_dir, cache, "--var", "activeZone", "0")
    decktest.require("active zone" not in cut_screen(off_dir) and
                     not os.path.exists(os.path.join(off_dir, "active_zone.csv")),
                     "activeZone 0: no zone, no log")
    for label, case, allowed in (("wake only", wake, DRAUGHT_BOUND * off["draught_mean_N"]),
                                 ("window", window, DRAUGHT_BOUND * off["draught_mean_N"] + float(bound.group(1)))):
        difference = case["draught_mean_N"] - off["draught_mean_N"]
        decktest.require(abs(difference) <= allowed,
                         "%s: steady draught %.1f N, %.1f N without a zone: difference %.1f N within %.1f N"
                         % (label, case["draught_mean_N"], off["draught_mean_N"], difference, allowed))
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
