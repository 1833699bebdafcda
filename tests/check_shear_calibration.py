# SPDX-License-Identifier: GPL-2.0-or-later
"""The shear stage of the calibration (calibration/shear_stage.py) and the
inputs it sets.
  search      the friction knob's (friction, mu_r); the search on known
              responses: it reaches both tolerances from a far start, keeps a start that already meets them (one evaluation,
              'moved' false), says which bound phi cannot pass and still brings c
              within its tolerance there (or at the start, where the bound was
              further off), stops after the evaluations allowed or (not
              usable) when a new strength scale changes neither phi nor c, and
              limits a step of the strength scale; shear_stage() on a known
              response of the deck overrides (the fine soil: friction lowered);
              the direct shear gets the deck's bond switches;
  scale       bondStrengthScale and --bond-strength-scale multiply the cohesion
              the bonds get: a small direct shear with c = 1000 Pa and scale 2
              has the peaks, to the last digit, of c = 2000 Pa and scale 1; zero
              is refused by the deck and by the driver, with the range;
  mini        calibrate.py --stage shear on the reduced scene's particles in the
              small box, two direct shears: the CSV of every direct shear, the
              envelope PNG and RESULTS.md written; a second invocation takes both
              from the cache; a bad --rolling-max is one line and exit 2."""
import argparse
import os
import sys
import tempfile

import decktest
from decktest import soil_tools

CALIBRATE = os.path.join(decktest.ROOT, "calibration", "calibrate.py")
DIRECT_SHEAR = os.path.join(decktest.ROOT, "examples", "direct_shear", "run_direct_shear.py")
sys.path.insert(0, os.path.dirname(CALIBRATE))
import shear_stage  # noqa: E402

TARGETS = {"phi": 35.0, "c": 2000.0}


def search_options(evaluations=8):
    return argparse.Namespace(phi_tolerance=2.0, cohesion_tolerance=0.1, shear_evaluations=evaluations)


def search(response, start, evaluations=8):
    """The search with the knob as mu_r itself, on [0, 0.5]."""
    return shear_stage.search_shear(response, TARGETS, start, search_options(evaluations), bracket=(0.0, 0.5),
                                    describe="mu_r = %g".__mod__)


class Response:
    """phi rises with mu_r and a little with the bond strengths; c is close to
    proportional to the strength scale: the shape the direct shears showed."""

    def __init__(self, phi_at_zero=18.0, phi_per_rolling=40.0):
        self.phi_at_zero, self.phi_per_rolling = phi_at_zero, phi_per_rolling
        self.calls = []

    def __call__(self, mu_r, scale):
        self.calls.append((mu_r, scale))
        phi = self.phi_at_zero + self.phi_per_rolling * mu_r * (1 - 0.5 * mu_r) + 1.5 * (scale - 1)
        return phi, 750.0 * scale * (1 + 0.8 * mu_r)


def check_search():
    response = Response()
    found = search(response, (0.0, 1.0))
    phi, c = response(found["knob"], found["scale"])
    decktest.require(found["converged"] and found["moved"] and abs(phi - 35) <= 2 and abs(c / 2000 - 1) <= 0.1
                     and len(response.calls) <= 9,
                     "from mu_r 0, scale 1 (phi 18 deg, c 750 Pa) to mu_r %.4g, scale %.4g: phi %.2f deg, c %.0f Pa "
                     "in %d evaluations (%s)" % (found["knob"], found["scale"], phi, c, len(response.calls) - 1,
                                                 found["outcome"]))
    again = Response()
    kept = search(again, (found["knob"], found["scale"]))
    decktest.require(kept["converged"] and not kept["moved"] and len(again.calls) == 1 and
                     (kept["knob"], kept["scale"]) == (found["knob"], found["scale"]),
                     "a start within both tolerances is kept after one evaluation (%s)" % kept["outcome"])
    weak = Response(phi_per_rolling=10.0)
    short = search(weak, (0.0, 1.0))
    _, c = weak(short["knob"], short["scale"])
    decktest.require(not short["converged"] and short["usable"] and short["outcome"].startswith("phi reaches only")
                     and "at mu_r = 0.5 " in short["outcome"] and abs(c / 2000 - 1) <= 0.1 and len(weak.calls) <= 9,
                     "phi that cannot reach 35 deg inside the mu_r bracket: said so, at the bracket end, with c "
                     "%.0f Pa within 10%%: %s" % (c, short["outcome"]))
    kept_short = search(weak, (short["knob"], short["scale"]))
    decktest.require(not kept_short["moved"] and kept_short["usable"],
                     "started there, it stays after one evaluation (%s)" % kept_short["outcome"])
    strong = Response(phi_at_zero=40.0)
    above = search(strong, (0.2, 1.0))
    decktest.require(not above["converged"] and above["usable"] and above["outcome"].startswith("phi is still") and
                     "at mu_r = 0 " in above["outcome"],
                     "phi above the target at mu_r = 0 is said so: %s" % above["outcome"])
    def backwards(x, scale):  # phi rises as the knob goes down: the fine soil's poured samples
        return 34.5 - 3.6 * x, 4500.0 * scale
    fine = shear_stage.search_shear(backwards, {"phi": 25.0, "c": 10000.0}, (0.0, 1.0), search_options(),
                                    bracket=(-1.0, 1.0))
    decktest.require(not fine["converged"] and fine["usable"] and fine["knob"] == 0.0 and
                     fine["outcome"].startswith("phi is still 34.5 deg at knob = 0 ") and
                     abs(4500.0 * fine["scale"] / 10000 - 1) <= 0.1,
                     "phi further off at the bracket end: back to the start, nearer, with c within 10%%: %s"
                     % fine["outcome"])
    check_search_stops()


def check_search_stops():
    """Where the search gives up (not usable): a scale that moves nothing, the evaluations
    spent; and its two steps: the friction knob's mapping and the strength-scale step."""
    def unbroken(x, scale):  # the fine soil at its K_n*: above scale 2 no bond fails in the box
        return 20.0 + 10.0 * x, 2000.0 * min(scale, 2.0)
    calls = []
    stuck = shear_stage.search_shear(lambda x, s: calls.append((x, s)) or unbroken(x, s), {"phi": 35.0, "c": 8000.0},
                                     (0.5, 1.0), search_options(), bracket=(0.0, 0.5))
    decktest.require(not stuck["usable"] and stuck["outcome"].startswith("c stays 4000 Pa and phi 25.0 deg from "
                                                                         "strength scale") and len(calls) == 3,
                     "a scale that changes neither phi nor c ends the search, not usable, after %d direct shears: %s"
                     % (len(calls), stuck["outcome"]))
    slow = Response()
    capped = search(slow, (0.0, 1.0), 2)
    decktest.require(not capped["converged"] and not capped["usable"] and len(slow.calls) == 2 and
                     capped["outcome"] == "no convergence in 2 direct shears",
                     "2 evaluations allowed: 2 made, then '%s'" % capped["outcome"])
    knobs = argparse.Namespace(friction_min=0.1, rolling_max=0.5)
    settings = [shear_stage.friction_settings(k, 0.7, knobs) for k in (-1.0, -0.5, 0.0, 0.5, 1.0)]
    expected = [(0.1, 0.0), (0.4, 0.0), (0.7, 0.0), (0.7, 0.25), (0.7, 0.5)]
    decktest.require(all(abs(a - b) <= 1e-12 for got, want in zip(settings, expected) for a, b in zip(got, want)),
                     "the friction knob -1, -0.5, 0, 0.5, 1: (friction, mu_r) = %s" % settings)
    limit = shear_stage.SCALE_STEP_LIMIT
    decktest.require(shear_stage.next_scale(1.0, 100.0, 2000.0) == limit and
                     shear_stage.next_scale(1.0, 1e5, 2000.0) == 1 / limit and
                     shear_stage.next_scale(1.0, -50.0, 2000.0) == limit and
                     shear_stage.next_scale(2.0, 1000.0, 2000.0) == 4.0,
                     "the strength scale moves by c_target / c, at most x%g either way, up where c <= 0" % limit)


class DeckResponse:
    """ShearRuns' measure() on a known response of the deck overrides: phi from the
    particle friction and mu_r, c from the strength scale; for shear_stage()."""
    soil = "fine"

    def __init__(self):
        self.seen = []

    def measure(self, variables):
        self.seen.append(dict(variables))
        friction = float(variables.get("ballFrictionCoefficient", 0.4663))
        mu_r = float(variables["rollingFrictionCoefficient"]) if "rollingFriction" in variables else 0.0
        phi = 12.0 + 48.0 * friction + 20.0 * mu_r
        c = 4500.0 * float(variables["bondStrengthScale"])
        return {"friction_angle_deg": {"dem": phi}, "cohesion_Pa": {"dem": c}, "cached": False}


def check_stage_overrides():
    """The fine soil's phi is over its 25 deg at the deck's friction: the stage lowers the
    friction (no rolling model) and sets the strength scale, in deck overrides."""
    runs = DeckResponse()
    options = argparse.Namespace(ranks=1, reduced=False, var=[], friction_min=0.1, rolling_max=0.5,
                                 rolling_model="epsd2", phi_tolerance=2.0, cohesion_tolerance=0.1,
                                 shear_evaluations=8)
    found = shear_stage.shear_stage(runs, {"ballNormalStiffness": "2e4"}, options)
    final = found["variables"]
    record = runs.measure(final)
    decktest.require(found["converged"] and found["knob"] < 0 and "rollingFriction" not in final and
                     final["ballNormalStiffness"] == "2e4" and abs(record["friction_angle_deg"]["dem"] - 25) <= 2 and
                     abs(record["cohesion_Pa"]["dem"] / 10000 - 1) <= 0.1,
                     "fine soil, phi over its input: friction %s, no rolling model, scale %s, K_n kept: %s"
                     % (final["ballFrictionCoefficient"], final["bondStrengthScale"], found["outcome"]))
    decktest.require(runs.seen[0] == {"ballNormalStiffness": "2e4", "bondStrengthScale": "1"} and
                     runs.seen[1]["ballFrictionCoefficient"] == "0.1",
                     "the first direct shear is the deck's, the second at --friction-min: %s" % runs.seen[:2])
    arguments = shear_stage.direct_shear_arguments("coarse", {"bondBending": "off", "bondBreakAtReach": "off"},
                                                   argparse.Namespace(ranks=1, reduced=False, shear_scene="tillage",
                                                                      shear_specimens=2))
    switches = {name: arguments[arguments.index(name) + 1]
                for name in ("--bond-bending", "--bond-twisting", "--bond-break-at-reach")}
    decktest.require(switches == {"--bond-bending": "off", "--bond-twisting": "on", "--bond-break-at-reach": "off"},
                     "the direct shear gets the deck's bond switches: %s" % switches)


def direct_shear(workdir, name, *extra):
    command = [sys.executable, DIRECT_SHEAR, "--scene", "small", "--ranks", "2", "--normal-stresses", "5e3", "15e3",
               "--output-dir", os.path.join(workdir, name), "--launcher", soil_tools.find_tool("launcher")] + list(extra)
    return soil_tools.run(command, decktest.ROOT, timeout=900)


def peaks(workdir, name):
    return [(row["specimen_seed"], row["target_normal_stress_Pa"], row["peak_shear_stress_Pa"])
            for row in decktest.read_csv(os.path.join(workdir, name, "direct_shear_peaks.csv"))]


def check_scale():
    workdir = tempfile.mkdtemp(prefix="soil-strength-scale-")
    for name, extra in (("plain", ["--soil-cohesion", "2000"]),
                        ("scaled", ["--soil-cohesion", "1000", "--bond-strength-scale", "2"])):
        code, lines = direct_shear(workdir, name, *extra)
        decktest.require(code == 0, "direct shear %s: exit %d (%s)" % (" ".join(extra), code, lines[-1]))
    plain, scaled = peaks(workdir, "plain"), peaks(workdir, "scaled")
    decktest.require(len(plain) == 4 and plain == scaled,
                     "c 1000 Pa x scale 2 gives the peaks of c 2000 Pa: %s" % ", ".join(p[2] for p in plain))
    code, lines = direct_shear(workdir, "zero", "--bond-strength-scale", "0")
    decktest.require(code == 2 and lines[-1] == "run_direct_shear.py: error: --bond-strength-scale 0 is outside "
                                                "its valid range > 0",
                     "direct shear: --bond-strength-scale 0 refused, exit 2 (%d): %s" % (code, lines[-1]))
    message = "ERROR: bondStrengthScale = 0 is outside its valid range (> 0)"
    decktest.require(message in decktest.coarse_deck_screen("bondStrengthScale", "0", workdir),
                     "tillage deck: bondStrengthScale 0 stops with '%s'" % message)
    decktest.cleanup(workdir)


def calibrate(workdir, *extra):
    return decktest.run_calibrate(workdir, "--stage", "shear", "--shear-scene", "small", "--shear-evaluations", "2",
                                  "--shear-specimens", "2", *extra)


def check_mini():
    workdir = tempfile.mkdtemp(prefix="soil-shear-calibration-")
    code, lines = calibrate(workdir, "--rolling-max", "1.5")
    decktest.require(code == 2 and lines[-1].endswith("error: --rolling-max must be in (0, 1] and --friction-min >= 0")
                     and not os.path.exists(os.path.join(workdir, "runs")),
                     "--rolling-max 1.5: exit 2 (%d) before any run: %s" % (code, lines[-1]))
    first_code, first_lines = calibrate(workdir)
    print("\n".join(first_lines))
    rows = decktest.read_csv(os.path.join(workdir, "calibration_shear_runs.csv"))
    # The small box is too coarse to reach 35 deg: the stage stops after its two evaluations.
    decktest.require(first_code in (0, 1) and 1 <= len(rows) <= 2 and all(r["cached"] == "0" for r in rows),
                     "calibrate.py --stage shear: exit %d, %d direct shears run" % (first_code, len(rows)))
    decktest.require(rows[0]["rollingFriction"] == "" and rows[0]["bondStrengthScale"] == "1" and
                     all(r["rollingFriction"] == "epsd2" and float(r["rollingFrictionCoefficient"]) > 0
                         for r in rows[1:]),
                     "the first direct shear is the deck's (no rolling model, strength scale 1), later ones epsd2")
    with open(os.path.join(workdir, "RESULTS.md")) as handle:
        results = handle.read()
    decktest.require("## Direct shear of the bin's material" in results and "| coarse | phi 35.0 deg, c 2.00 kPa |"
                     in results and "## Micro-parameters" in results,
                     "RESULTS.md has the direct shear beside the input and the micro-parameters")
    decktest.require(os.path.getsize(os.path.join(workdir, "shear_envelopes.png")) > 0, "shear_envelopes.png written")
    second_code, _ = calibrate(workdir)
    again = decktest.read_csv(os.path.join(workdir, "calibration_shear_runs.csv"))
    decktest.require(second_code == first_code and all(r["cached"] == "1" for r in again) and
                     [r["friction_angle_deg"] for r in again] == [r["friction_angle_deg"] for r in rows],
                     "a second invocation takes every direct shear from the cache, with the same results")
    decktest.cleanup(workdir)


SUBTESTS = {"search": lambda: (check_search(), check_stage_overrides()), "scale": check_scale, "mini": check_mini}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_shear_calibration.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
