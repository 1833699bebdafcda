# SPDX-License-Identifier: GPL-2.0-or-later
"""cohesion parallel_bond/soil through LIGGGHTS, on two bonded spheres
(decks/soil_two_spheres.in):
  tension      a pulled bond breaks at F = sigma_c * A for each strength rule
               (c cot(phi), the soilTensileStrength override, c);
  shear        a sheared bond breaks at F = tau_c * A: c for every rule without
               compression, and for mohr_coulomb c + sigma_n tan(phi) at three
               compressive stresses set by a prescribed approach (within 1%);
  bad_inputs   invalid soil properties, settings and rule names stop the run
               with our message.
The rule goes to the deck by name (-var bondStrengthRule), which maps it to
the model's settings through examples/common/strength_rule.in.
Usage: check_soil_strength.py tension|shear|bad_inputs"""
import concurrent.futures
import math
import os
import sys

import decktest

# As in the deck.
RADIUS = 0.005             # m
BOND_STIFFNESS = 1e9       # Pa/m, normal and shear
STEP_MOTION = 1e-9         # m per time step
AREA = math.pi * RADIUS ** 2
COHESION = 2000.0          # Pa
FRICTION_ANGLE = 35.0      # degrees

# A break is resolved to one step's stress increment (<= 4e-4 of the smallest
# strength here), so this is far inside the 1% the issue asks for.
TOLERANCE = 1e-3

def cot(degrees):
    return 1.0 / math.tan(math.radians(degrees))


def property_command(name, value):
    return "fix extra all property/global %s peratomtypepair 1 %r" % (name, value)


def run_break(rule, shear, strength, approach=0.0, cohesion=COHESION,
              friction_angle=FRICTION_ANGLE, extra=None):
    """Runs one two-sphere break; returns (bond loads at the last intact step,
    broken-bond log row). `strength` (Pa) only sizes the run."""
    variables = {"bondStrengthRule": rule, "shear": int(shear), "approach": approach,
                 "cohesion": cohesion, "frictionAngle": friction_angle,
                 "loadSteps": int(1.2 * strength / BOND_STIFFNESS / STEP_MOTION) + 100}
    if extra:
        variables["extraProperty"] = extra
    workdir = decktest.run("soil_two_spheres.in", variables)
    log = decktest.read_csv(os.path.join(workdir, "broken.csv"))
    table = decktest.read_table(os.path.join(workdir, "loads.dat"))
    decktest.cleanup(workdir)
    decktest.require(len(log) == 1, "%s: exactly one bond broke (%d)" % (rule, len(log)))
    break_step = int(log[0]["step"])
    row = table["step"].index(break_step - 1)
    force = [table[k][row] for k in ("fx", "fy", "fz")]
    position = [table[k][row] for k in ("x", "y", "z")]
    decktest.require(all(table[k][row + 1] == 0.0 for k in ("fx", "fy", "fz")),
                     "%s: the bond force vanishes at the break (step %d)" % (rule, break_step))
    # Atom 1 sits at the origin, so atom 2's position is the centre line.
    distance = math.sqrt(sum(p * p for p in position))
    normal = [p / distance for p in position]
    compression = sum(f * n for f, n in zip(force, normal))  # force on atom 2, +: pushed away
    shear_force = math.sqrt(sum((f - compression * n) ** 2 for f, n in zip(force, normal)))
    loads = {"tension": -compression / AREA, "compression": compression / AREA,
             "shear": shear_force / AREA}
    return loads, log[0]


def check_break(label, loads, log, mode, expected):
    """The last intact stress lies within TOLERANCE below the strength and the
    logged stress at the break within TOLERANCE above it."""
    measured = loads[mode]
    logged = float(log["sigma_max_Pa" if mode == "tension" else "tau_max_Pa"])
    decktest.require(log["mode"] == mode, "%s: broke in %s (logged %s)" % (label, mode, log["mode"]))
    decktest.require(
        expected * (1 - TOLERANCE) <= measured < expected,
        "%s: last intact %s stress %.2f Pa, closed form %.2f Pa (%.4f%%)"
        % (label, mode, measured, expected, 100 * (measured / expected - 1)))
    decktest.require(expected <= logged <= expected * (1 + TOLERANCE),
                     "%s: logged %s stress at the break %.2f Pa" % (label, mode, logged))


def test_tension():
    c_cot_phi = COHESION * cot(FRICTION_ANGLE)
    cases = [
        ("tension_cutoff c cot(phi)", "tension_cutoff", {}, c_cot_phi),
        ("tension_cutoff c cot(phi), fine soil c 10 kPa phi 25", "tension_cutoff",
         {"cohesion": 1e4, "friction_angle": 25.0}, 1e4 * cot(25.0)),
        ("tension_cutoff soilTensileStrength 1500", "tension_cutoff",
         {"extra": property_command("soilTensileStrength", 1500.0)}, 1500.0),
        ("cohesion c", "cohesion", {}, COHESION),
        ("mohr_coulomb c cot(phi)", "mohr_coulomb", {}, c_cot_phi),
        ("mohr_coulomb soilTensileStrength 1500", "mohr_coulomb",
         {"extra": property_command("soilTensileStrength", 1500.0)}, 1500.0),
    ]
    for label, rule, options, expected in cases:
        loads, log = run_break(rule, False, expected, **options)
        check_break("pull, " + label, loads, log, "tension", expected)


def test_shear():
    for rule in ("tension_cutoff", "cohesion", "mohr_coulomb"):
        loads, log = run_break(rule, True, COHESION)
        check_break("shear without compression, %s: tau_c = c" % rule, loads, log, "shear", COHESION)

    tan_phi = math.tan(math.radians(FRICTION_ANGLE))
    envelope = []
    for approach in (2.5e-6, 5e-6, 1e-5):
        prescribed = BOND_STIFFNESS * approach
        loads, log = run_break("mohr_coulomb", True, COHESION + prescribed * tan_phi, approach)
        # The bond's own compressive stress at the break (the centre line has
        # turned a little while shearing) sets the strength it must meet.
        compression = loads["compression"]
        decktest.require(abs(compression / prescribed - 1) < 0.01,
                         "approach %g m: bond compressive stress %.1f Pa, k_n * approach %.1f Pa"
                         % (approach, compression, prescribed))
        check_break("mohr_coulomb shear at sigma_n %.0f Pa: tau_c = c + sigma_n tan(phi)"
                    % compression, loads, log, "shear", COHESION + compression * tan_phi)
        envelope.append((compression, loads["shear"]))

    # The break stresses themselves trace the envelope: slope tan(phi), intercept c.
    (s1, t1), (s3, t3) = envelope[0], envelope[-1]
    slope = (t3 - t1) / (s3 - s1)
    intercept = t1 - slope * s1
    decktest.require(abs(slope / tan_phi - 1) < 0.01 and abs(intercept / COHESION - 1) < 0.01,
                     "mohr_coulomb breaks: slope %.4f (tan phi %.4f), intercept %.1f Pa (c %.0f)"
                     % (slope, tan_phi, intercept, COHESION))

    loads, log = run_break("tension_cutoff", True, COHESION, 1e-5)
    check_break("tension_cutoff shear at sigma_n %.0f Pa: tau_c = c (no friction term)"
                % loads["compression"], loads, log, "shear", COHESION)


TYPE_PAIR = "cohesion_model parallel_bond/soil, atom types 1-1: "
BAD_INPUTS = [
    ({"frictionAngle": 0}, TYPE_PAIR + "soilFrictionAngle must be in (0, 90) degrees"),
    ({"frictionAngle": -10}, TYPE_PAIR + "soilFrictionAngle must be in (0, 90) degrees"),
    ({"frictionAngle": 90}, TYPE_PAIR + "soilFrictionAngle must be in (0, 90) degrees"),
    ({"frictionAngle": 120}, TYPE_PAIR + "soilFrictionAngle must be in (0, 90) degrees"),
    ({"cohesion": 0}, TYPE_PAIR + "soilCohesion must be > 0 (Pa)"),
    ({"cohesion": -100}, TYPE_PAIR + "soilCohesion must be > 0 (Pa)"),
    ({"extraProperty": property_command("soilTensileStrength", 0.0)},
     TYPE_PAIR + "soilTensileStrength must be > 0 (Pa)"),
    ({"extraProperty": property_command("soilTensileStrength", -5.0)},
     TYPE_PAIR + "soilTensileStrength must be > 0 (Pa)"),
    ({"extraProperty": property_command("soilTensileStrength", 1500.0),
      "bondStrengthRule": "cohesion"},
     TYPE_PAIR + "soilTensileStrength is not used by the cohesion rule"),
    ({"extraProperty": property_command("bondNormalStrength", 3000.0)},
     "remove the fix property/global bondNormalStrength (one source of truth)"),
    ({"extraProperty": property_command("bondShearStrength", 3000.0)},
     "remove the fix property/global bondShearStrength (one source of truth)"),
    ({"bondRuleSettings": "tension_cutoff off mohr_coulomb on"},
     "cohesion parallel_bond/soil: 'mohr_coulomb on' needs 'tension_cutoff on'"),
    ({"bondStrengthRule": "coulomb"},
     "ERROR: bondStrengthRule = coulomb is not a strength rule (valid: tension_cutoff, cohesion, mohr_coulomb)"),
    # Missing properties: LIGGGHTS' own message names the property.
    ({"extraProperty": "unfix soilC"},
     "Could not locate a fix/property storing value(s) for soilCohesion"),
    ({"extraProperty": "unfix soilPhi"},
     "Could not locate a fix/property storing value(s) for soilFrictionAngle"),
]


def rejected(case):
    variables, message = case
    return decktest.run("soil_two_spheres.in", dict(variables, loadSteps=1), expect_error=message)


def test_bad_inputs():
    # A failing run spends ~2 s idle in mpirun's abort handling: run them side by side.
    with concurrent.futures.ThreadPoolExecutor(max_workers=7) as pool:
        workdirs = list(pool.map(rejected, BAD_INPUTS))
    for (variables, message), workdir in zip(BAD_INPUTS, workdirs):
        decktest.require(True, "%s rejected: %r" % (variables, message))
        decktest.cleanup(workdir)


TESTS = {"tension": test_tension, "shear": test_shear, "bad_inputs": test_bad_inputs}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        sys.exit(__doc__)
    decktest.main(TESTS[sys.argv[1]])
