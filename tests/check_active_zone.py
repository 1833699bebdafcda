# SPDX-License-Identifier: GPL-2.0-or-later
"""The active zone (fix active_zone/mesh, examples/common/active_zone.in) on
the reduced tillage scene (examples/run_tillage.py --reduced, coarse soil, a
fresh bin cache), cut with the zone on 2 ranks, off on 2 ranks and on 1 and 4 ranks
(the cuts on 1 and 4 ranks start from the bin built on 2, --bin-ranks 2):
  - L printed at the start of the cut is activeZoneSafetyFactor x
    D (cot alpha + cot beta*), with beta* from soil-uee --csv;
  - frozen particles never move: their largest displacement since the start
    of the cut is exactly 0 in every row of active_zone.csv; particles are
    activated once and for good (frozen + activated constant, frozen never
    rising), some are frozen at the start and some still at the end;
  - 1, 2 and 4 ranks freeze and activate the same particles at the same steps
    (active_zone.csv identical; with 4 ranks some own no blade triangle);
  - the steady draught with the zone is within DRAUGHT_BOUND of the draught
    without it;
  - without the zone (activeZone 0) nothing is frozen and no log is written.
Bad input fails with a message naming the keyword or variable and its range:
the fix's distance, mesh, frozen_group and unknown keywords (a small deck
through the launcher), activeZone and activeZoneSafetyFactor (the driver).
Tools from the environment: SOIL_LAUNCHER, SOIL_BLADE, SOIL_UEE."""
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
DEPTH, RAKE = 0.1, 45.0  # the reduced scene's D and the deck's alpha
L_LINE = re.compile(r"active zone: L = (\S+) x D \(cot alpha \+ cot beta\*\) = \S+ x (\S+) m = (\S+) m")


def cut_screen(output_dir):
    with open(os.path.join(output_dir, "cut.log")) as handle:
        return handle.read()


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


def check_frozen_stay(log, label):
    start_frozen = log[0]["frozen"] + log[0]["activated"]
    decktest.require(0 < log[-1]["frozen"] < start_frozen,
                     "%s: %d particles frozen at the start, %d still frozen at the end"
                     % (label, start_frozen, log[-1]["frozen"]))
    decktest.require(all(row["frozen"] + row["activated"] == start_frozen for row in log) and
                     all(b["frozen"] <= a["frozen"] for a, b in zip(log, log[1:])),
                     "%s: activated once and for good (frozen + activated = %d in all %d rows, frozen never rises)"
                     % (label, start_frozen, len(log)))
    moved = max(row["frozen_max_displacement_m"] for row in log)
    decktest.require(moved == 0.0, "%s: frozen particles never moved (largest displacement %g m)" % (label, moved))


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
    )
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
                             "activeZoneSafetyFactor = -1 is outside its valid range (> 0)")):
        code, text = driver(os.path.join(workdir, "bad"), os.path.join(workdir, "bad-bins"), *extra, ranks=1)
        decktest.require(code != 0 and expected in text,
                         "driver with %s fails with %r (exit %d)" % (" ".join(extra), expected, code))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-active-zone-")
    check_bad_fix_input(workdir)
    check_bad_deck_input(workdir)
    cache = os.path.join(workdir, "bins")
    zone_dir, off_dir, serial_dir = (os.path.join(workdir, name) for name in ("zone", "off", "zone-ranks"))
    zone, _ = run_case(zone_dir, cache)
    check_reach(cut_screen(zone_dir))
    zone_log = read_log(zone_dir)
    check_frozen_stay(zone_log, "2 ranks")

    for ranks in (1, 4):
        ranks_dir = "%s-%d" % (serial_dir, ranks)
        code, _ = driver(ranks_dir, cache, "--bin-ranks", str(RANKS), ranks=ranks)
        decktest.require(code == 0, "the zone case on %d ranks runs (exit %d)" % (ranks, code))
        decktest.require(read_log(ranks_dir) == zone_log,
                         "%d and 2 ranks: the same particles frozen and activated at the same steps (%d rows)"
                         % (ranks, len(zone_log)))

    off, _ = run_case(off_dir, cache, "--var", "activeZone", "0")
    decktest.require("active zone" not in cut_screen(off_dir) and
                     not os.path.exists(os.path.join(off_dir, "active_zone.csv")),
                     "activeZone 0: no zone, no log")
    difference = zone["draught_mean_N"] - off["draught_mean_N"]
    decktest.require(abs(difference) <= DRAUGHT_BOUND * off["draught_mean_N"],
                     "steady draught %.1f N with the zone, %.1f N without: difference %.1f N within %g%%"
                     % (zone["draught_mean_N"], off["draught_mean_N"], difference, 100 * DRAUGHT_BOUND))
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
