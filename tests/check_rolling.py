#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Rolling resistance (LIGGGHTS' rolling_friction) combined with the parallel bond:
tests/decks/rolling_bonded_pair.in spins a bonded, overlapping pair of equal spheres like
gears (omega and -omega about z), so the only torques are the bond's bending moment and the
rolling torque. Closed forms, with F_n = kn*overlap, r_eff = r/2, relative rotation 2 omega:
  no rolling model:  torque on A = -kn_bond * I_bond * 2 omega * t          (bond bending)
  cdt:    the rolling torque is mu_r F_n r_eff from the first step
  epsd2:  a spring k_r = kt r_eff^2 winds up by k_r 2 omega dt per step, capped at mu_r F_n r_eff
  epsd, epsd3: once mobilised, mu_r F_n r_eff (before that a dashpot adds to the spring)
always against the relative rotation, for both bond models, and the same on 1 and 2 ranks.
deck_inputs: the tillage decks refuse out-of-range rolling inputs and unknown rolling or
bond-moment names."""
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import decktest  # noqa: E402

RADIUS = 0.005          # m
OVERLAP = 1e-5          # m
CONTACT_KN = 1e4        # N/m
CONTACT_KT = 1e4        # N/m
MU_ROLL = 0.1           # coefficientRollingFriction (-)
DT = 1e-6               # s
BOND_KN = 1e7           # Pa/m, as in the deck
BOND_RADIUS = 0.5 * RADIUS
BOND_INERTIA = math.pi * BOND_RADIUS ** 4 / 4  # m^4
R_EFF = RADIUS / 2
NORMAL_FORCE = CONTACT_KN * OVERLAP                # N
ROLLING_LIMIT = MU_ROLL * NORMAL_FORCE * R_EFF     # N m


def run(rolling, model, omega, steps, ranks=1):
    variables = {"radius": RADIUS, "density": 2500, "overlap": OVERLAP, "omega": omega, "dt": DT,
                 "steps": steps, "contactKn": CONTACT_KN, "contactKt": CONTACT_KT, "friction": 0.5,
                 "rollingFriction": rolling, "rollingCoefficient": MU_ROLL, "rollingDamping": 0.3,
                 "cohesionModel": model}
    workdir = decktest.run("rolling_bonded_pair.in", variables, ranks=ranks)
    table = decktest.read_table(os.path.join(workdir, "torque.dat"))
    decktest.cleanup(workdir)
    decktest.require(all(n == 1 for n in table["intact"]),
                     "%s, %s, %d rank(s): the bond stays intact" % (rolling, model, ranks))
    return table


def close(a, b, tolerance):
    return abs(a - b) <= tolerance * max(abs(a), abs(b), 1e-300)


def check_model(model):
    omega = 1.0  # rad/s
    steps = 400
    plain = run("off", model, omega, steps)
    bending = [-BOND_KN * BOND_INERTIA * 2 * omega * s * DT for s in plain["step"]]
    worst = max(abs(t - b) / abs(b) for t, b in zip(plain["tqA"], bending))
    decktest.require(worst < 1e-6, "%s, no rolling model: torque on A is the bond's bending moment "
                                   "-kn I 2 omega t (largest relative error %.2g)" % (model, worst))
    decktest.require(all(close(f, NORMAL_FORCE, 1e-9) for f in plain["fxB"]),
                     "%s: contact normal force kn*overlap = %g N" % (model, NORMAL_FORCE))

    spring = CONTACT_KT * R_EFF ** 2 * 2 * omega * DT  # epsd2 wind-up per step (N m)
    expected = {"cdt": lambda s: ROLLING_LIMIT, "epsd2": lambda s: min(s * spring, ROLLING_LIMIT)}
    for rolling, torque in sorted(expected.items()):
        for ranks in (1, 2):
            table = run(rolling, model, omega, steps, ranks)
            rolled = [p - t for p, t in zip(plain["tqA"], table["tqA"])]  # against +z on A
            worst = max(abs(r - torque(s)) / ROLLING_LIMIT for r, s in zip(rolled, table["step"]))
            decktest.require(worst < 1e-6, "%s, %s, %d rank(s): rolling torque against the relative "
                                           "rotation as its closed form, limit mu_r F_n r_eff = %.4g N m "
                                           "(largest error %.2g of it)" % (rolling, model, ranks,
                                                                          ROLLING_LIMIT, worst))
            balance = max(abs(a + b) for a, b in zip(table["tqA"], table["tqB"]))
            decktest.require(balance < 1e-12, "%s, %s, %d rank(s): equal and opposite torques on A "
                                              "and B (%.2g N m)" % (rolling, model, ranks, balance))

    # epsd, epsd3: a softer spring with a dashpot; faster spin so they mobilise within the run.
    omega = 20.0
    steps = 1000
    plain = run("off", model, omega, steps)
    for rolling in ("epsd", "epsd3"):
        table = run(rolling, model, omega, steps)
        rolled = [p - t for p, t in zip(plain["tqA"], table["tqA"])]
        decktest.require(all(r > 0 for r in rolled),
                         "%s, %s: the rolling torque opposes the relative rotation at every step"
                         % (rolling, model))
        decktest.require(close(rolled[-1], ROLLING_LIMIT, 1e-6),
                         "%s, %s: mobilised rolling torque %.6g N m = mu_r F_n r_eff %.6g N m"
                         % (rolling, model, rolled[-1], ROLLING_LIMIT))


def check_deck_inputs():
    """The tillage decks' rolling and bond-moment inputs: out-of-range values stop the deck before
    any particle exists, with the input and its range; the driver refuses unknown names."""
    examples = os.path.join(decktest.ROOT, "examples")
    for name, value, message in (
            ("rollingFrictionCoefficient", "-0.1", "rollingFrictionCoefficient = -0.1 is outside its valid range [0, 1]"),
            ("rollingViscousDamping", "1.5", "rollingViscousDamping = 1.5 is outside its valid range [0, 1]"),
            ("rollingStiffnessFactor", "0.5", "rollingStiffnessFactor = 0.5 is outside its valid range (>= 1)")):
        screen = decktest.coarse_deck_screen(name, value, tempfile.gettempdir())
        decktest.require("ERROR: " + message in screen, "deck by hand: %s %s stops with '%s'" % (name, value, message))
    workdir = tempfile.mkdtemp(prefix="soil-rolling-driver-")
    for name, value, message in (
            ("rollingFriction", "epsd9", "rollingFriction = epsd9 is not a rolling model (valid: none, cdt, epsd, epsd2, epsd3)"),
            ("bondBending", "yes", "bondBending = yes is not on or off"),
            ("bondTwisting", "1", "bondTwisting = 1 is not on or off"),
            ("bondBreakAtReach", "maybe", "bondBreakAtReach = maybe is not on or off")):
        proc = subprocess.run([sys.executable, os.path.join(examples, "run_tillage.py"), "--soil", "coarse",
                               "--reduced", "--var", name, value, "--output-dir", os.path.join(workdir, "out"),
                               "--cache-dir", os.path.join(workdir, "bins")], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, encoding="utf-8", errors="replace", timeout=300)
        decktest.require(proc.returncode == 2 and message in proc.stdout,
                         "driver: --var %s %s refused by the deck with %r (exit %d)"
                         % (name, value, message, proc.returncode))
    decktest.cleanup(workdir)


SUBTESTS = {"parallel_bond": lambda: check_model("parallel_bond"),
            "parallel_bond/soil": lambda: check_model("parallel_bond/soil"),
            "deck_inputs": check_deck_inputs}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_rolling.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
