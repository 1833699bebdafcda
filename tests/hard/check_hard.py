# SPDX-License-Identifier: GPL-2.0-or-later
"""Hard cases of the parallel-bond model (issue 10): decks that push it to where DEM codes
blow up, each with a stated bound. Every subtest prints its measured figure ("figure:" line) and
fails when the bound does not hold. The table in tests/README.md lists them.
Usage: check_hard.py SUBTEST"""
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import decktest  # noqa: E402
import check_two_sphere as pair  # noqa: E402  (the two-sphere closed forms)
import check_tillage_reduced as tillage  # noqa: E402  (the reduced tillage scene's driver)

decktest.DECK_DIR = HERE
RANK_COUNTS = (1, 2, 4)


def figure(text):
    print("figure:", text)


# --- scenes written as data files (atom IDs independent of the processor grid) ------------------

class Sphere:
    def __init__(self, kind, diameter, density, position, velocity=(0, 0, 0), spin=(0, 0, 0)):
        self.type, self.diameter, self.density = kind, diameter, density
        self.position, self.velocity, self.spin = position, velocity, spin

    @property
    def radius(self):
        return self.diameter / 2

    @property
    def mass(self):
        return self.density * math.pi * self.diameter ** 3 / 6

    @property
    def inertia(self):
        return 0.4 * self.mass * self.radius ** 2


def kinetic_energy(spheres):
    return sum(0.5 * s.mass * sum(v * v for v in s.velocity) +
               0.5 * s.inertia * sum(w * w for w in s.spin) for s in spheres)


def write_data(path, spheres, ntypes, margin):
    """margin (m): beyond the spheres on every side, or one per axis (x, y, z)."""
    margins = margin if isinstance(margin, tuple) else (margin,) * 3
    low = [min(s.position[k] - s.radius for s in spheres) - margins[k] for k in range(3)]
    high = [max(s.position[k] + s.radius for s in spheres) + margins[k] for k in range(3)]
    with open(path, "w") as handle:
        handle.write("hard-case spheres (tests/hard/check_hard.py)\n\n%d atoms\n%d atom types\n"
                     % (len(spheres), ntypes))
        for k, axis in enumerate("xyz"):
            handle.write("%.17g %.17g %slo %shi\n" % (low[k], high[k], axis, axis))
        handle.write("\nAtoms\n\n")
        for n, s in enumerate(spheres, 1):
            handle.write("%d %d %.17g %.17g %.17g %.17g %.17g\n"
                         % ((n, s.type, s.diameter, s.density) + tuple(s.position)))
        handle.write("\nVelocities\n\n")
        for n, s in enumerate(spheres, 1):
            handle.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n"
                         % ((n,) + tuple(s.velocity) + tuple(s.spin)))


def wiggle(n, k, amplitude):
    """Deterministic pseudo-random value in [-amplitude, amplitude] for atom n, component k."""
    return amplitude * math.sin(12.9898 * n + 78.233 * k)


def per_pair(ntypes, value):
    """ntypes x ntypes value list for fix property/global peratomtypepair: value is a number or
    a function of the type pair (a, b)."""
    return " ".join("%.10g" % (value(a, b) if callable(value) else value)
                    for a in range(1, ntypes + 1) for b in range(1, ntypes + 1))


def model(ntypes, **values):
    """Deck variables of hard_common.in; each value a number or a function of the type pair."""
    defaults = {"contactKn": 1e4, "contactKt": 1e4, "friction": 0.5, "contactDamping": 0.0,
                "bondRm": 1.0, "bondKn": 1e9, "bondKs": 1e9, "bondSigma": 1e6, "bondTau": 1e6}
    scalars = {"ntypes": ntypes, "bondedTypes": ntypes, "bondGap": 0.001, "printEvery": 100,
               "steps": 1000}
    result = {}
    for name, value in dict(defaults, **values).items():
        result[name] = value if name in scalars or name not in defaults else per_pair(ntypes, value)
    for name, value in scalars.items():
        result.setdefault(name, value)
    return result


def bond_area(radius_multiplier, radius_a, radius_b):
    return math.pi * (radius_multiplier * min(radius_a, radius_b)) ** 2


class Result:
    def __init__(self, workdir):
        self.workdir = workdir
        self.energy = decktest.read_table(os.path.join(workdir, "energy.dat"))
        with open(os.path.join(workdir, "broken.csv")) as handle:
            self.log = handle.read()

    def kinetic(self):
        return [t + r for t, r in zip(self.energy["ke"], self.energy["erotate"])]

    def initial_kinetic(self):
        """Translational plus rotational kinetic energy on the thermo line of step 0 (J)."""
        lines = screen_text(self.workdir).splitlines()
        header = next(k for k, line in enumerate(lines) if line.split()[:2] == ["Step", "Atoms"])
        values = lines[header + 1].split()
        return float(values[2]) + float(values[3])

    def breaks(self):
        return decktest.read_csv(os.path.join(self.workdir, "broken.csv"))


def run_scene(deck, spheres, variables, ranks=1, expect_error=None, margin=0.05):
    workdir = tempfile.mkdtemp(prefix="soil-hard-%s-np%d-" % (deck.split(".")[0], ranks))
    write_data(os.path.join(workdir, "spheres.data"), spheres, variables["ntypes"], margin)
    decktest.run(deck, dict(variables, dataFile="spheres.data"), "launcher", ranks,
                 expect_error=expect_error, workdir_from=workdir)
    if expect_error is not None:
        return workdir
    return Result(workdir)


def run_for_error(deck, variables, ranks=1, timeout=120):
    """Runs a deck that must fail; returns its screen output (error->one writes there only)."""
    workdir = tempfile.mkdtemp(prefix="soil-hard-%s-np%d-" % (deck.split(".")[0], ranks))
    exe, env = decktest.command("launcher", ranks)
    args = exe + ["-in", os.path.join(HERE, deck), "-log", "log.liggghts", "-var", "deckdir", HERE]
    for name, value in variables.items():
        args += ["-var", name, str(value)]
    proc = subprocess.run(args, cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          encoding="utf-8", errors="replace", timeout=timeout)
    decktest.cleanup(workdir)
    decktest.require(proc.returncode != 0 and "ERROR" in proc.stdout,
                     "%s on %d ranks stops with an ERROR (rc %d)" % (deck, ranks, proc.returncode))
    return proc.stdout


def energy_rows_written(workdir):
    """Data lines of a failed run's energy.dat. An MPI abort may lose fix print's unflushed
    title line, so a missing title is no error here."""
    path = os.path.join(workdir, "energy.dat")
    if not os.path.exists(path):
        return []
    with open(path) as handle:
        return [line for line in handle if line.strip() and not line.startswith("#")]


def screen_text(workdir):
    with open(os.path.join(workdir, "log.liggghts"), errors="replace") as handle:
        return handle.read()


def model_critical_step(deck, spheres, variables):
    """The model's bonded critical time step (s), read from the error of a run with dt = 1 s;
    spheres None for the two-sphere decks."""
    variables = dict(variables, dt=1.0, steps=0)
    expected = "above the critical time step"
    if spheres is None:
        workdir = decktest.run(deck, variables, "launcher", expect_error=expected)
    else:
        workdir = run_scene(deck, spheres, variables, expect_error=expected)
    text = screen_text(workdir)
    decktest.cleanup(workdir)
    match = re.search(r"above the critical time step[^,]*, ([0-9.eE+-]+) s", text)
    if not match:
        raise decktest.DeckFailure("no critical time step in the error:\n" + text[-2000:])
    return float(match.group(1))


def require_finite(result, what):
    values = [v for column in result.energy.values() for v in column]
    decktest.require(all(math.isfinite(v) for v in values), "%s: every output finite" % what)


def require_breaks_logged_once(result, what):
    """Every broken bond logged once, with a mode, and the counts agree with the log."""
    rows = result.breaks()
    pairs = [(r["atomA"], r["atomB"]) for r in rows]
    decktest.require(len(set(pairs)) == len(pairs), "%s: no bond logged twice (%d rows)" % (what, len(rows)))
    decktest.require(all(r["mode"] in ("tension", "shear", "bending", "twist") for r in rows),
                     "%s: every logged break has its mode" % what)
    decktest.require(len(rows) == result.energy["broken"][-1],
                     "%s: %d logged breaks, %d counted" % (what, len(rows), result.energy["broken"][-1]))
    return rows


def require_same_logs(deck, spheres, variables, reference, what, margin=0.05):
    for ranks in RANK_COUNTS[1:]:
        result = run_scene(deck, spheres, variables, ranks, margin=margin)
        decktest.require(result.log == reference.log,
                         "%s: broken-bond log on %d ranks identical to 1 rank" % (what, ranks))
        decktest.cleanup(result.workdir)


# --- case 1: strong and unbreakable bonds with an ordinary skin --------------------------------

UNBREAKABLE = 1e12  # Pa, as PFC users write "never breaks"
ORDINARY_SKIN = 0.2 * pair.PARAMETERS["diameterA"]  # m


def check_strong_bonds():
    mode = "shear"
    steps = int(1.2 * pair.BREAK_STEP)
    rate = pair.loading_rate(mode)
    moderate, moderate_log = pair.run("strong_bonds.in", vx=0, vy=rate, steps=steps)
    strong, strong_log = pair.run("strong_bonds.in", vx=0, vy=rate, steps=steps, bondSigma=UNBREAKABLE,
                                  skin=ORDINARY_SKIN)
    index, record = pair.break_index(strong, strong_log, mode)
    closed = pair.MODES[mode][0]
    load = 2 * pair.restoring_load(mode, strong[index - 1])[0] - pair.restoring_load(mode, strong[index - 2])[0]
    figure("normal strength 1e12 Pa, skin 0.2 d: shear break load %.6g N, closed form %.6g N" % (load, closed))
    pair.require_close(load, closed, 0.01, "shear break load with normal strength 1e12 Pa and skin 0.2 d (N)")
    decktest.require(strong_log == moderate_log, "the same break (step, stresses) as with moderate strengths")

    mode = "tension"
    rate = pair.loading_rate(mode)
    factor = 5  # beyond the moderate bond's breaking stretch, well inside the skin
    variables = dict(vx=rate, vy=0, steps=int(factor * pair.BREAK_STEP), printEvery=10)
    strong, strong_log = pair.run("strong_bonds.in", bondSigma=UNBREAKABLE, bondTau=UNBREAKABLE,
                                  skin=ORDINARY_SKIN, **variables)
    moderate, moderate_log = pair.run("strong_bonds.in", **variables)
    decktest.require(not strong_log and all(r["intact"] == 1 for r in strong),
                     "bonds of strength 1e12 Pa stay intact at %d x the moderate breaking stretch" % factor)
    spring = pair.MODES[mode][1]
    error = max(abs(pair.restoring_load(mode, r)[0] - spring * pair.restoring_load(mode, r)[1]) /
                (spring * pair.restoring_load(mode, r)[1]) for r in strong[1:])
    figure("strength 1e12 Pa, skin 0.2 d: tension force against k A (d - d0), largest relative error %.3g" % error)
    decktest.require(error < 1e-6, "tension force is the closed form k A (d - d0)")
    broken_at = next(k for k, r in enumerate(moderate) if r["broken"] > 0)
    decktest.require(strong[:broken_at] == moderate[:broken_at],
                     "identical to the moderate bond until that one breaks (%d rows)" % broken_at)


def check_reach_guard():
    # Pulled apart at 1 m/s until the stretch passes the skin: the bond may not be lost silently.
    variables = dict(pair.PARAMETERS, bondSigma=UNBREAKABLE, bondTau=UNBREAKABLE, skin=ORDINARY_SKIN,
                     vx=1.0, vy=0, steps=int(2 * ORDINARY_SKIN / (1.0 * pair.PARAMETERS["dt"])))
    text = run_for_error("strong_bonds.in", variables)
    line = next((l for l in text.splitlines() if "intact bond between atoms 1 and 2" in l), None)
    decktest.require(line is not None, "the error names the two atoms:\n" + text[-2000:])
    figure("unbreakable bond pulled past the skin: " + line.strip()[:400])
    with_keyword = dict(variables, bending="on break_at_reach on")
    rows, log = pair.run("strong_bonds.in", **with_keyword)
    decktest.require(len(log) == 1 and log[0]["mode"] == "reach" and rows[-1]["broken"] == 1,
                     "with 'break_at_reach on' it breaks once, logged with mode reach (step %s)"
                     % (log[0]["step"] if log else "-"))


# --- case 9: non-finite values -------------------------------------------------------------------

def check_non_finite():
    steps = 100
    for poison in ("velocity", "force"):
        for ranks in (1, 2):
            variables = dict(pair.PARAMETERS, steps=steps, poisonForce=int(poison == "force"))
            text = run_for_error("nonfinite.in", variables, ranks)
            # The bond names the pair (1 and 2); the bonding fix, after the position update,
            # the atom.
            match = re.search(r"at step (\d+) reached the bond between atoms 1 and 2", text) or \
                re.search(r"of atom 2 at step (\d+)", text)
            decktest.require(match is not None, "%s on %d ranks: the error names the atom and the step:\n%s"
                             % (poison, ranks, text[-1500:]))
            step = int(match.group(1))
            # Both enter at step `steps`: the NaN velocity set between the runs, the inf force in
            # the setup of the second run (fix addforce acts there too).
            figure("%s poisoned at step %d on %d ranks: stopped at step %d" % (poison, steps, ranks, step))
            decktest.require(steps <= step <= steps + 1,
                             "%s NaN/inf on %d ranks: the run stops within one step" % (poison, ranks))


# --- case 10: periodic boundaries ----------------------------------------------------------------

RING_SPEED = 0.02  # m/s: amplitude of the ring's initial velocities, enough to break bonds


def check_periodic():
    """The bar of case 4 closed into a ring across a periodic x boundary (the box one spacing
    longer than the bar, so the last sphere bonds to the first), given pseudo-random velocities:
    every bond, the one across the boundary too, is created, bonds break, every break is logged
    once, and the log is the same on 1, 2 and 4 ranks."""
    bar, variables = bar_scene()
    spheres = [Sphere(1, s.diameter, s.density, s.position,
                      velocity=tuple(wiggle(n, k, RING_SPEED) for k in range(3)))
               for n, s in enumerate(bar)]
    variables = dict(variables, boundary="p f f", dt=BAR_STEP_FRACTION * model_critical_step(
        "prestretched_bar.in", bar, variables), steps=4000)
    margin = ((BAR_SPACING - BAR_DIAMETER) / 2, 0.05, 0.05)  # box length in x: BAR_SPHERES spacings
    result = run_scene("periodic.in", spheres, variables, margin=margin)
    require_finite(result, "periodic ring")
    text = screen_text(result.workdir)
    created = re.search(r"^\s*0\s+%d\s+\S+\s+\S+\s+\S+\s+(\d+)" % BAR_SPHERES, text, re.M)
    decktest.require(created and int(created.group(1)) == BAR_SPHERES,
                     "periodic ring: %d intact bonds at step 0 (%s), the one across the boundary included"
                     % (BAR_SPHERES, created.group(1) if created else "none"))
    rows = require_breaks_logged_once(result, "periodic ring")
    figure("periodic ring: %d of %d bonds broke (modes %s)"
           % (len(rows), BAR_SPHERES, ",".join(sorted(set(r["mode"] for r in rows)))))
    decktest.require(rows, "the periodic ring breaks")
    require_same_logs("periodic.in", spheres, variables, result, "periodic ring", margin)
    decktest.cleanup(result.workdir)


# --- case 2 and 3: the polydisperse block --------------------------------------------------------

LATTICE = 0.03  # m: spacing of the large spheres, which touch
LARGE, SMALL = 0.03, 0.01  # m: diameters, ratio 3
DENSITIES = {1: (80.0, 240.0), 2: (2700.0, 8100.0)}  # kg/m^3: the light large spheres are the lightest
BLOCK_BOND_GAP = 0.07  # bonds the small spheres to the four large ones around their face hole


def polydisperse_block(speed):
    """3 x 3 x 3 large spheres, 36 small ones in the face holes; velocities up to speed (m/s)."""
    sites = [(1, LARGE, (i * LATTICE, j * LATTICE, k * LATTICE))
             for i in range(3) for j in range(3) for k in range(3)]
    for axis in range(3):
        for level in range(3):
            for u in range(2):
                for v in range(2):
                    position = [(u + 0.5) * LATTICE, (v + 0.5) * LATTICE]
                    position.insert(axis, level * LATTICE)
                    sites.append((2, SMALL, tuple(position)))
    spheres = []
    for n, (kind, diameter, position) in enumerate(sites, 1):
        velocity = tuple(wiggle(n, k, speed) for k in range(3))
        spin = tuple(wiggle(n, k + 3, speed / (diameter / 2)) for k in range(3))
        spheres.append(Sphere(kind, diameter, DENSITIES[kind][n % 2], position, velocity, spin))
    return spheres


def critical_step_closed_form(spheres, variables_by_pair):
    """Smallest over the type pairs of the kernel's bonded-pair critical step (bondCriticalTimeSteps
    in parallel_bond_kernel.h), with each type's own smallest mass and radius."""
    types = sorted(set(s.type for s in spheres))
    smallest = {t: (min(s.mass for s in spheres if s.type == t),
                    min(s.radius for s in spheres if s.type == t)) for t in types}
    steps = []
    for a in types:
        for b in types:
            (mass_a, radius_a), (mass_b, radius_b) = smallest[a], smallest[b]
            p = variables_by_pair(a, b)
            steps.append(decktest.bonded_pair_time_steps(mass_a, radius_a, mass_b, radius_b, p["contactKn"],
                                                         p["contactKt"], p["bondKn"], p["bondKs"], p["bondRm"])[4])
    return min(steps)


def block_variables(contact_kn, bond_kn):
    """Contact and bond normal stiffness per type pair (shear equal to normal)."""
    # No friction: nothing dissipates, so the bound is sharp.
    return model(2, contactKn=contact_kn, contactKt=contact_kn, bondKn=bond_kn, bondKs=bond_kn,
                 friction=0.0, bondGap=BLOCK_BOND_GAP, skin=0.25 * LARGE)


BLOCK_SPEED = 0.01  # m/s
# Velocity Verlet keeps a linear system that starts unstrained below its initial kinetic energy
# at any stable step; contact springs that engage and let go make it piecewise linear, for which
# a mode at omega dt = h errs by up to h^2/4 of its energy: at 0.9 of the critical step, 20 %.
BLOCK_ENERGY_BOUND = 1 + 0.9 ** 2 / 4


def check_block_run(variables, dt, steps, what):
    spheres = polydisperse_block(BLOCK_SPEED)
    energy0 = kinetic_energy(spheres)
    result = run_scene("polydisperse_block.in", spheres, dict(variables, dt=dt, steps=steps))
    require_finite(result, what)
    kinetic = result.kinetic()
    decktest.require(abs(result.initial_kinetic() / energy0 - 1) < 1e-6,
                     "%s: starts with the data file's energy" % what)
    decktest.require(result.energy["broken"][-1] == 0 and result.energy["intact"][0] > 0,
                     "%s: %d bonds, none broken" % (what, result.energy["intact"][0]))
    ratio = max(kinetic) / energy0
    lightest = min(s.mass for s in spheres)
    speed_bound = math.sqrt(2 * BLOCK_ENERGY_BOUND * energy0 / lightest)
    fastest = max(result.energy["vmax"])
    figure("%s: max kinetic energy / initial %.4f (bound %.4f), min %.3f; max speed %.4g m/s "
           "(bound %.4g) over %d steps" % (what, ratio, BLOCK_ENERGY_BOUND, min(kinetic) / energy0,
                                           fastest, speed_bound, steps))
    decktest.require(ratio <= BLOCK_ENERGY_BOUND, "%s: kinetic energy bounded" % what)
    decktest.require(min(kinetic) < 0.9 * energy0, "%s: bonds store and give back energy" % what)
    decktest.require(fastest <= speed_bound, "%s: max speed bounded" % what)
    decktest.cleanup(result.workdir)


def check_time_step():
    variables = block_variables(1e4, 1e9)
    spheres = polydisperse_block(BLOCK_SPEED)
    critical = model_critical_step("polydisperse_block.in", spheres, variables)
    expected = critical_step_closed_form(
        spheres, lambda a, b: {"contactKn": 1e4, "contactKt": 1e4, "bondKn": 1e9, "bondKs": 1e9, "bondRm": 1.0})
    pair.require_close(critical, expected, 1e-4,
                       "model's critical step from each type's own mass and radius (s)")
    workdir = run_scene("polydisperse_block.in", spheres, dict(variables, dt=1.01 * critical, steps=10),
                        expect_error="above the critical time step")
    decktest.require(not energy_rows_written(workdir),
                     "at 1.01 x the critical step the run stops before its first step")
    decktest.cleanup(workdir)
    check_block_run(variables, 0.9 * critical, 100000, "0.9 x critical step")


def check_stiffness_contrast():
    contact_kn = 1e4  # N/m
    area_large = bond_area(1.0, LARGE / 2, LARGE / 2)
    area_mixed = bond_area(1.0, LARGE / 2, SMALL / 2)
    for ratio_large, ratio_mixed in ((1e4, 1e-3), (1e-3, 1e4)):
        def bond_kn(a, b):
            return contact_kn * (ratio_large / area_large if a == b == 1 else ratio_mixed / area_mixed)
        variables = block_variables(contact_kn, bond_kn)
        critical = model_critical_step("polydisperse_block.in", polydisperse_block(BLOCK_SPEED), variables)
        check_block_run(variables, 0.9 * critical, 20000,
                        "bond/contact stiffness %g (large-large), %g (large-small)" % (ratio_large, ratio_mixed))


# --- case 4: breakage cascades -------------------------------------------------------------------

BAR_SPHERES = 20
BAR_DIAMETER = 0.01  # m
BAR_SPACING = 1.005 * BAR_DIAMETER  # m: a surface gap, so that the contacts stay open
BAR_BOND_KN, BAR_SIGMA = 1e9, 1e4  # Pa/m, Pa: tension breaks at a stretch of 1e-5 m
BAR_PRESTRETCH = 0.99  # of the breaking stretch, per bond
BAR_STEP_FRACTION = 0.5  # of the model's critical step


def bar_scene():
    spheres = [Sphere(1, BAR_DIAMETER, 2500.0, (n * BAR_SPACING, 0.0, 0.0)) for n in range(BAR_SPHERES)]
    variables = model(1, bondKn=BAR_BOND_KN, bondKs=BAR_BOND_KN, bondSigma=BAR_SIGMA, bondTau=1e6,
                      bondGap=0.01, skin=0.2 * BAR_DIAMETER, steps=20000, printEvery=20,
                      stretch=BAR_PRESTRETCH * BAR_SIGMA / BAR_BOND_KN * (BAR_SPHERES - 1),
                      barStart=0.0, barEnd=(BAR_SPHERES - 1) * BAR_SPACING)
    return spheres, variables


def check_bar():
    spheres, variables = bar_scene()
    critical = model_critical_step("prestretched_bar.in", spheres, variables)
    variables["dt"] = BAR_STEP_FRACTION * critical
    result = run_scene("prestretched_bar.in", spheres, variables)
    require_finite(result, "released bar")
    spring = BAR_BOND_KN * bond_area(1.0, BAR_DIAMETER / 2, BAR_DIAMETER / 2)  # N/m
    bond_stretch = variables["stretch"] / (BAR_SPHERES - 1)  # m
    stored = (BAR_SPHERES - 1) * 0.5 * spring * bond_stretch ** 2  # J
    # Verlet from rest: a mode at omega dt = h reaches at most 1/(1 - h^2/4) of its energy as
    # kinetic energy; the chain's fastest mode is sqrt(2) times the pair's (1/critical).
    bound = 1 / (1 - 2 * BAR_STEP_FRACTION ** 2 / 4)
    ratio = max(result.kinetic()) / stored
    rows = require_breaks_logged_once(result, "released bar")
    figure("released bar: %d of %d bonds broke (modes %s); max kinetic energy / stored elastic "
           "energy %.4f (bound %.4f)" % (len(rows), BAR_SPHERES - 1,
                                         ",".join(sorted(set(r["mode"] for r in rows))), ratio, bound))
    decktest.require(rows, "the released bar breaks")
    decktest.require(ratio <= bound, "released bar: kinetic energy below the stored elastic energy")
    require_same_logs("prestretched_bar.in", spheres, variables, result, "released bar")
    decktest.cleanup(result.workdir)


IMPACT_SPEED = 10.0  # m/s
BLOCK_SIDE = 5
BLOCK_DIAMETER = 0.01  # m
IMPACTOR_DIAMETER, IMPACTOR_DENSITY = 0.03, 7800.0  # m, kg/m^3
IMPACT_STEP_FRACTION = 0.5


def impact_scene():
    spheres = [Sphere(1, BLOCK_DIAMETER, 2500.0, (i * BLOCK_DIAMETER, j * BLOCK_DIAMETER, k * BLOCK_DIAMETER))
               for i in range(BLOCK_SIDE) for j in range(BLOCK_SIDE) for k in range(BLOCK_SIDE)]
    centre = (BLOCK_SIDE - 1) * BLOCK_DIAMETER / 2
    top = (BLOCK_SIDE - 1) * BLOCK_DIAMETER + (BLOCK_DIAMETER + IMPACTOR_DIAMETER) / 2 + 1e-4
    spheres.append(Sphere(2, IMPACTOR_DIAMETER, IMPACTOR_DENSITY, (centre + 1e-3, centre, top),
                          (0.0, 0.0, -IMPACT_SPEED)))
    # The impactor's contact is stiffer than the block's, and it bonds to nothing (type 2).
    contact = lambda a, b: 1e6 if 2 in (a, b) else 1e4  # noqa: E731
    variables = model(2, contactKn=contact, contactKt=contact, bondKn=1e9, bondKs=1e9, bondSigma=1e6,
                      bondTau=1e6, bondedTypes=1, skin=0.2 * BLOCK_DIAMETER, boundary="m m m",
                      steps=3000, printEvery=10)
    return spheres, variables


def check_impact():
    spheres, variables = impact_scene()
    variables["dt"] = IMPACT_STEP_FRACTION * model_critical_step("impact.in", spheres, variables)
    result = run_scene("impact.in", spheres, variables)
    require_finite(result, "impact")
    energy0 = kinetic_energy(spheres)
    # Contacts that engage and let go: a mode at omega dt = h errs by up to h^2/4 of its energy.
    bound = 1 + IMPACT_STEP_FRACTION ** 2 / 4
    ratio = max(result.kinetic()) / energy0
    rows = require_breaks_logged_once(result, "impact")
    figure("impact at %g m/s: %d of %d bonds broke (modes %s); max kinetic energy / impactor's "
           "%.4f (bound %.4f)" % (IMPACT_SPEED, len(rows), result.energy["intact"][0] + result.energy["broken"][0],
                                  ",".join(sorted(set(r["mode"] for r in rows))), ratio, bound))
    decktest.require(len(rows) >= 10, "the impact breaks the block")
    decktest.require(ratio <= bound, "impact: kinetic energy never above the impactor's")
    require_same_logs("impact.in", spheres, variables, result, "impact")
    decktest.cleanup(result.workdir)


# --- case 5: large overlaps ---------------------------------------------------------------------

OVERLAP = 0.3  # of the diameter
OVERLAP_SIDE = 4
OVERLAP_CONTACT_KN = 1e4  # N/m
OVERLAP_STEP_FRACTION = 0.5


def overlap_scene():
    spacing = (1 - OVERLAP) * BLOCK_DIAMETER
    spheres = [Sphere(1, BLOCK_DIAMETER, 2500.0, (i * spacing, j * spacing, k * spacing))
               for i in range(OVERLAP_SIDE) for j in range(OVERLAP_SIDE) for k in range(OVERLAP_SIDE)]
    # Bonds strong enough to hold the packing together against its contact forces.
    variables = model(1, contactKn=OVERLAP_CONTACT_KN, contactKt=OVERLAP_CONTACT_KN, bondKn=1e9,
                      bondKs=1e9, bondSigma=1e6, bondTau=1e6, bondGap=0.0, skin=0.2 * BLOCK_DIAMETER,
                      steps=10000, printEvery=20)
    return spheres, variables


def contact_energy(spheres, kn):
    """Elastic energy of the linear contact springs of the packing, sum of kn delta^2 / 2 (J)."""
    energy = 0.0
    for n, a in enumerate(spheres):
        for b in spheres[n + 1:]:
            overlap = a.radius + b.radius - math.dist(a.position, b.position)
            energy += 0.5 * kn * overlap ** 2 if overlap > 0 else 0.0
    return energy


def check_large_overlap():
    spheres, variables = overlap_scene()
    variables["dt"] = OVERLAP_STEP_FRACTION * model_critical_step("large_overlap.in", spheres, variables)
    result = run_scene("large_overlap.in", spheres, variables)
    require_finite(result, "large overlaps")
    stored = contact_energy(spheres, OVERLAP_CONTACT_KN)
    bound = 1 + OVERLAP_STEP_FRACTION ** 2 / 4
    ratio = max(result.kinetic()) / stored
    speed_bound = math.sqrt(2 * bound * stored / spheres[0].mass)
    fastest = max(result.energy["vmax"])
    rows = require_breaks_logged_once(result, "large overlaps")
    figure("%d %% overlaps: max kinetic energy / stored contact energy %.4f (bound %.4f); max speed "
           "%.4g m/s (bound %.4g); %d bonds broke" % (100 * OVERLAP, ratio, bound, fastest, speed_bound, len(rows)))
    decktest.require(all(n == len(spheres) for n in result.energy["atoms"]), "large overlaps: no atom lost")
    decktest.require(ratio <= bound, "large overlaps: kinetic energy below the stored energy")
    decktest.require(fastest <= speed_bound, "large overlaps: max speed below what the stored energy allows")
    require_same_logs("large_overlap.in", spheres, variables, result, "large overlaps")
    decktest.cleanup(result.workdir)


# --- case 7: restart in the middle of a cut ------------------------------------------------------

CUT_STEPS, CUT_RESTART = 5000, 2000
CUT_TOOL_SPEED = 2.0  # m/s
CUT_DT = 2e-6  # s
CUT_MARGIN = 0.2  # m of box around the spheres: room for the soil the tool throws


def cut_scene():
    d = BLOCK_DIAMETER
    spheres = [Sphere(1, d, 2500.0, (i * d, j * d, k * d)) for i in range(8) for j in range(4) for k in range(4)]
    # The tool: a plate one sphere thick across the block, cutting its two upper layers.
    spheres += [Sphere(2, d, 2500.0, (-1.2 * d, j * d, k * d)) for j in range(4) for k in range(2, 5)]
    # The model of tests/decks/bonded_block.in.
    variables = model(2, contactKn=2e4, contactKt=2e4, bondKn=1e7, bondKs=1e7, bondSigma=3e3, bondTau=3e3,
                      bondedTypes=1, skin=0.2 * d, dt=CUT_DT, steps=CUT_STEPS, printEvery=100,
                      baseTop=0.2 * d, toolSpeed=CUT_TOOL_SPEED, restartStep=CUT_RESTART)
    return spheres, variables


def check_restart():
    spheres, variables = cut_scene()
    whole = run_scene("restart_cut.in", spheres, variables, ranks=2, margin=CUT_MARGIN)
    breaks = [int(r["step"]) for r in whole.breaks()]
    decktest.require(any(b <= CUT_RESTART for b in breaks) and any(b > CUT_RESTART for b in breaks),
                     "bonds break before and after the restart step %d (%d in all)" % (CUT_RESTART, len(breaks)))
    first = run_scene("restart_cut.in", spheres, dict(variables, stage=1), ranks=2, margin=CUT_MARGIN)
    decktest.run("restart_cut.in", dict(variables, stage=2, dataFile="spheres.data",
                                        energyFile="energy_resumed.dat", draughtFile="draught_resumed.dat"),
                 "launcher", 1, workdir_from=first.workdir)
    with open(os.path.join(first.workdir, "broken.csv")) as handle:
        resumed_log = handle.read().splitlines()
    whole_log = whole.log.splitlines()
    before = 1 + sum(1 for b in breaks if b <= CUT_RESTART)  # with the header
    decktest.require(resumed_log[:before] == whole_log[:before],
                     "cut restarted at step %d (2 ranks, then 1): the broken-bond log keeps the %d "
                     "breaks before the restart, byte for byte" % (CUT_RESTART, before - 1))
    keys = lambda row: row.split(",")[:4] + row.split(",")[7:8]  # noqa: E731  (step, time, A, B, mode)
    decktest.require([keys(r) for r in resumed_log] == [keys(r) for r in whole_log],
                     "the same %d breaks after it (step, atoms, mode)" % (len(whole_log) - before))
    noise = max(abs(float(a) - float(b)) / max(abs(float(b)), 1e-9)
                for x, y in zip(resumed_log[before:], whole_log[before:])
                for a, b in zip(x.split(",")[4:7] + x.split(",")[8:], y.split(",")[4:7] + y.split(",")[8:]))
    # Relative differences; for values below 1e-9 (coordinates near 0 m) relative to 1e-9.
    figure("restart at step %d of %d: %d breaks before, %d after; largest relative difference of a "
           "logged position or stress after it %.2g" % (CUT_RESTART, CUT_STEPS, before - 1,
                                                        len(whole_log) - before, noise))
    decktest.require(noise < 1e-6, "logged positions and stresses after the restart within floating-point noise")
    reference = decktest.read_table(os.path.join(whole.workdir, "draught.dat"))
    resumed = decktest.read_table(os.path.join(first.workdir, "draught_resumed.dat"))
    offset = reference["step"].index(resumed["step"][0])
    scale = max(abs(v) for v in reference["fx"])
    difference = max(abs(resumed[c][k] - reference[c][offset + k]) for c in ("fx", "fy", "fz")
                     for k in range(len(resumed["step"])))
    figure("restart at step %d of %d: largest draught difference after it %.3g N of %.3g N (%.2g)"
           % (CUT_RESTART, CUT_STEPS, difference, scale, difference / scale))
    decktest.require(len(resumed["step"]) == len(reference["step"]) - offset, "draught recorded to the end")
    decktest.require(difference <= 1e-9 * scale, "draught after the restart the same within floating-point noise")
    decktest.cleanup(whole.workdir)
    decktest.cleanup(first.workdir)


# --- case 8: long run ----------------------------------------------------------------------------

LONG_STEPS = 1000000
LONG_STEP_FRACTION = 0.5  # of the pair's critical step, as the tillage decks run
# Relative energy drift per step: at most 1 % over 1e5 steps, ten times the longest run of the
# project's decks (a tillage bin and cut, about 1.5e4 steps).
LONG_DRIFT_BOUND = 1e-7


def pair_energy(row):
    """Kinetic plus bond elastic energy of the free pair (J), the bond loads from the force and
    torque on B: F_B = F_n n + F_s, torque_B = M - arm_B n x F_s, M = M_twist n + M_bending."""
    p = pair.PARAMETERS
    kinetic = 0.0
    for atom, mass, radius in ((1, pair.MASS_A, pair.RADIUS_A), (2, pair.MASS_B, pair.RADIUS_B)):
        velocity, spin = pair.vector(row, "v", atom), pair.vector(row, "w", atom)
        kinetic += 0.5 * mass * pair.dot(velocity, velocity) + 0.2 * mass * radius ** 2 * pair.dot(spin, spin)
    line = pair.centre_line(row)
    normal = pair.unit(line)
    force = pair.vector(row, "f", 2)
    normal_force = pair.dot(force, normal)
    shear = pair.minus(force, pair.scaled(normal, normal_force))
    arm_b = pair.contact_arms(pair.length(line))[1]
    lever = [normal[1] * shear[2] - normal[2] * shear[1], normal[2] * shear[0] - normal[0] * shear[2],
             normal[0] * shear[1] - normal[1] * shear[0]]
    moment = [t + arm_b * l for t, l in zip(pair.vector(row, "tq", 2), lever)]
    twist = pair.dot(moment, normal)
    bending = pair.minus(moment, pair.scaled(normal, twist))
    elastic = (normal_force ** 2 / (2 * p["bondKn"] * pair.BOND_AREA) +
               pair.dot(shear, shear) / (2 * p["bondKs"] * pair.BOND_AREA) +
               twist ** 2 / (2 * p["bondKs"] * pair.BOND_POLAR) +
               pair.dot(bending, bending) / (2 * p["bondKn"] * pair.BOND_INERTIA))
    return kinetic + elastic


def check_long_run():
    p = pair.PARAMETERS
    # Relative velocity and spins in every direction; total momentum zero, so the pair stays put.
    relative, spins = (4e-3, 3e-3, 2e-3), {"A": (0.5, -0.3, 0.2), "B": (-1.0, 0.4, 0.6)}
    launch = {}
    for k, axis in enumerate("xyz"):
        launch["v%sA" % axis] = -relative[k] * pair.MASS_B / (pair.MASS_A + pair.MASS_B)
        launch["v%sB" % axis] = relative[k] * pair.MASS_A / (pair.MASS_A + pair.MASS_B)
        for atom in "AB":
            launch["w%s%s" % (axis, atom)] = spins[atom][k]
    variables = dict(p, steps=LONG_STEPS, printEvery=1000, **launch)
    dt = LONG_STEP_FRACTION * model_critical_step("long_run.in", None, variables)
    workdir = decktest.run("long_run.in", dict(variables, dt=dt), "launcher")
    table = decktest.read_table(os.path.join(workdir, "pair.dat"))
    rows = [dict(zip(table, values)) for values in zip(*table.values())]
    decktest.require(all(r["intact"] == 1 for r in rows), "the bond stays intact for %d steps" % LONG_STEPS)
    gap = min(pair.length(pair.centre_line(r)) for r in rows) - pair.RADIUS_A - pair.RADIUS_B
    decktest.require(gap > 0, "the spheres never touch (smallest gap %.3g m)" % gap)
    energies = [pair_energy(r) for r in rows]
    steps = [r["step"] for r in rows]
    mean_step, mean_energy = sum(steps) / len(steps), sum(energies) / len(energies)
    slope = (sum((s - mean_step) * (e - mean_energy) for s, e in zip(steps, energies)) /
             sum((s - mean_step) ** 2 for s in steps))
    drift = slope / mean_energy
    spread = (max(energies) - min(energies)) / mean_energy
    figure("long run, %d steps at dt = %.3g s: energy drift %.3g per step (bound %g), spread %.3g"
           % (LONG_STEPS, dt, drift, LONG_DRIFT_BOUND, spread))
    decktest.require(abs(drift) < LONG_DRIFT_BOUND, "energy drift per step bounded")
    decktest.cleanup(workdir)


# --- case 6: extreme tool motion ----------------------------------------------------------------

# The reduced tillage scene; the runs share one bin cache (each bin is built once).
TOOL_VARIANTS = (
    {"bladeSpeed": 5},
    {"bladeSpeed": 10, "bladeRakeAngle": 15},
    {"bladeSpeed": 10, "bladeRakeAngle": 90},
    # 0.2 m deep: a deeper bin, shorter and narrower than the reduced one to stay small.
    {"bladeSpeed": 10, "bladeDepth": 0.2, "binSoilDepth": 0.25, "binLength": 0.4, "binWidth": 0.3,
     "cutLength": 0.2, "steadyStartDistance": 0.1},
)
BLADE_SKIN_FRACTION = 0.1  # most of the skin the blade may travel in one step (blade.in)
BLADE_STEP_LINE = re.compile(r"blade travel per step (\S+) m = (\S+) x the neighbour skin (\S+) m")


def check_tool_motion():
    workdir = tempfile.mkdtemp(prefix="soil-hard-tool-")
    cache = os.path.join(workdir, "bins")
    for n, variant in enumerate(TOOL_VARIANTS):
        what = ", ".join("%s %g" % item for item in variant.items())
        extra = [arg for name, value in variant.items() for arg in ("--var", name, str(value))]
        output = os.path.join(workdir, "case%d" % n)
        code, text = tillage.driver(output, cache, *extra)
        if code != 0:
            raise decktest.DeckFailure("%s: the cut failed (exit %d):\n%s" % (what, code, text[-3000:]))
        with open(os.path.join(output, "cut.log"), errors="replace") as handle:
            log = handle.read()
        travel = BLADE_STEP_LINE.search(log)
        dangerous = [int(x) for x in re.findall(r"Dangerous builds = (\d+)", log)]
        series = tillage.run_tillage.read_series(os.path.join(output, "tillage.csv"))
        particles = set(series["particles"])
        figure("%s: blade travel per step %.3g x the skin (bound %g), dangerous builds %s, "
               "particles %s" % (what, float(travel.group(2)) if travel else float("nan"),
                                 BLADE_SKIN_FRACTION, dangerous, sorted(particles)))
        decktest.require(travel and float(travel.group(2)) <= BLADE_SKIN_FRACTION * (1 + 1e-9),
                         "%s: the blade travels at most %g of the skin per step" % (what, BLADE_SKIN_FRACTION))
        decktest.require(dangerous and max(dangerous) == 0, "%s: no dangerous neighbour build" % what)
        decktest.require(len(particles) == 1, "%s: no particle leaves the bin" % what)
    decktest.cleanup(workdir)


SUBTESTS = {
    "strong_bonds": check_strong_bonds,
    "reach_guard": check_reach_guard,
    "non_finite": check_non_finite,
    "periodic": check_periodic,
    "time_step": check_time_step,
    "stiffness_contrast": check_stiffness_contrast,
    "released_bar": check_bar,
    "impact": check_impact,
    "large_overlap": check_large_overlap,
    "restart": check_restart,
    "long_run": check_long_run,
    "tool_motion": check_tool_motion,
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_hard.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
