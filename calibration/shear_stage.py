# SPDX-License-Identifier: GPL-2.0-or-later
"""The shear stage of the calibration: choose the particle friction, the rolling
resistance and the bond strength scale of the tillage deck so that the virtual
direct shear of the bin's material (examples/direct_shear) recovers the input
friction angle and cohesion. The search (search_shear) is plain Python over an
evaluate(knob, scale) callable, so that it is tested on a known response;
ShearRuns runs and caches the direct-shear tests. Method and stopping rules:
calibration/README.md, "Shear stage"."""
import datetime
import glob
import hashlib
import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import run_tillage  # noqa: E402  (examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

DIRECT_SHEAR_DIR = os.path.join(ROOT, "examples", "direct_shear")
DIRECT_SHEAR = os.path.join(DIRECT_SHEAR_DIR, "run_direct_shear.py")
sys.path.insert(0, DIRECT_SHEAR_DIR)
import run_direct_shear  # noqa: E402  (its table of rolling models; its runs go through the command line)

# The rolling models the shear stage can set: the direct shear's, less none.
ROLLING_MODELS = sorted(name for name in run_direct_shear.ROLLING_MODELS if name != "none")
# The bin's particle density is rho_b over its packing, which only the bin run
# measures; the shear box takes rho_b over this guess (the box's solid fraction).
PACKING_GUESS = 0.6
# The largest change of the strength scale in one evaluation (a factor), so that a
# poor fit of c cannot throw the search far.
SCALE_STEP_LIMIT = 3.0


class ShearStageError(soil_tools.SoilError):
    """A shear stage that could not run: reported in RESULTS.md, exit status 1."""

    def __init__(self, message):
        super().__init__(message, soil_tools.RUN_FAILURE)


def particle_friction(classes, given):
    """The deck's particle friction coefficient: its default is tan(phi), an expression."""
    friction = run_tillage.effective_value(classes, given, "ballFrictionCoefficient")
    if friction.startswith("$"):
        return math.tan(math.radians(float(run_tillage.effective_value(classes, given, "soilFrictionAngle"))))
    return float(friction)


PRESET_LINE = re.compile(r"^variable presetDiameter_(\w+) index (\S+)$")


def preset_diameters(soil):
    """{preset: particle diameter (m)} of the presets the soil's presets.in gives
    (examples/common/preset.in); the default preset is the deck's own size."""
    with open(run_tillage.soil_file(soil, "presets.in")) as handle:
        return {m.group(1): float(m.group(2)) for m in map(PRESET_LINE.match, (l.strip() for l in handle)) if m}


def preset_scaling(soil, preset, default_diameter):
    """(particle diameter, d / default size) of a preset: the springs are given at the
    default size and scale with this ratio, the bond stiffnesses per area with its inverse."""
    if preset == "default":
        return default_diameter, 1.0
    diameter = preset_diameters(soil)[preset]
    return diameter, diameter / default_diameter


def direct_shear_arguments(soil, variables, options):
    """The direct-shear options that give the tillage deck's soil, particles and
    contact model (with `variables`, the deck overrides, applied; at options.preset's
    particle size, with its springs scaled as examples/common/preset.in scales them)."""
    given, classes = run_tillage.case_inputs(soil, variables, options.ranks, options.reduced)

    def text(name):
        return run_tillage.effective_value(classes, given, name)

    def number(name):
        return float(text(name))
    phi = number("soilFrictionAngle")
    friction = particle_friction(classes, given)
    diameter, ratio = preset_scaling(soil, getattr(options, "preset", "default"), number("particleDiameter"))
    return [
        "--scene", options.shear_scene, "--specimens", str(options.shear_specimens),
        # The working depth's stresses in every box: the small box's own (up to 40 kPa, for 6 mm
        # particles) squeeze the bin's soft 20 mm particles through the platen.
        "--normal-stresses"] + ["%g" % stress for stress in run_direct_shear.SCENES["tillage"]["normal_stresses"]] + [
        "--size-distribution", "three_sizes",
        "--particle-diameter", repr(diameter),
        "--particle-size-spread", repr(number("particleSizeSpread")),
        "--particle-density", repr(number("soilBulkDensity") / PACKING_GUESS),
        "--soil-cohesion", repr(number("soilCohesion")), "--soil-friction-angle", repr(phi),
        "--strength-rule", text("bondStrengthRule"),
        "--bond-strength-scale", repr(number("bondStrengthScale")),
        "--strength-scatter-cov", repr(number("bondStrengthScatterCov")),
        "--strength-weibull-modulus", repr(number("bondStrengthWeibullModulus")),
        "--strength-scatter-seed", str(int(number("bondStrengthScatterSeed"))),
        "--ball-normal-stiffness", repr(number("ballNormalStiffness") * ratio),
        "--ball-stiffness-ratio", repr(number("ballStiffnessRatio")),
        "--particle-friction", repr(friction),
        "--bond-stiffness", repr(number("bondNormalStiffness") / ratio),
        "--bond-shear-stiffness", repr(number("bondShearStiffness") / ratio),
        "--bond-radius-multiplier", repr(number("bondRadiusMultiplier")),
        "--bond-gap", repr(number("bondGap")),
        "--bond-bending", text("bondBending"), "--bond-twisting", text("bondTwisting"),
        "--bond-break-at-reach", text("bondBreakAtReach"),
        "--rolling-friction", text("rollingFriction"),
        "--rolling-friction-coefficient", repr(number("rollingFrictionCoefficient")),
        "--rolling-viscous-damping", repr(number("rollingViscousDamping")),
        "--rolling-stiffness-factor", repr(number("rollingStiffnessFactor")),
        "--local-damping", repr(number("localDamping")),
    ]


class ShearRuns:
    """The direct-shear c and phi of one soil's deck, as a function of the deck
    overrides, cached on disk like the draught runs (calibration/README.md, "Cache")."""

    def __init__(self, soil, options):
        self.soil = soil
        self.options = options
        self.launcher = soil_tools.find_tool("launcher", options.launcher)
        files = sorted(glob.glob(os.path.join(DIRECT_SHEAR_DIR, "*.in"))) + [DIRECT_SHEAR, soil_tools.__file__] + \
            [os.path.join(run_tillage.COMMON_DIR, name) for name in ("strength_rule.in", "time_step.in")]
        self.settings = {"decks": soil_tools.file_digest(files), "build": soil_tools.build_digest(self.launcher),
                         "ranks": options.shear_ranks}
        self.cache_dir = os.path.join(options.cache_dir, soil, "shear")
        os.makedirs(self.cache_dir, exist_ok=True)
        self.history = []

    def key(self, arguments):
        text = json.dumps({"soil": self.soil, "arguments": arguments, "settings": self.settings}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def measure(self, variables):
        """The direct shear of the deck with `variables`: c (Pa), phi (deg), their
        intervals, the lowest R^2 and the peaks; cached."""
        arguments = direct_shear_arguments(self.soil, variables, self.options)
        key = self.key(arguments)
        path = os.path.join(self.cache_dir, key + ".json")
        if os.path.exists(path):
            with open(path) as handle:
                record = json.load(handle)
            record["cached"] = True
        else:
            record = self.run(arguments, os.path.join(self.cache_dir, key))
            with open(path, "w") as handle:
                json.dump(record, handle, indent=1)
            record["cached"] = False
        record["variables"] = dict(variables)
        self.history.append(record)
        return record

    def run(self, arguments, output_dir):
        command = [sys.executable, DIRECT_SHEAR, "--ranks", str(self.options.shear_ranks),
                   "--output-dir", output_dir, "--launcher", self.launcher]
        command += arguments
        code, lines = soil_tools.run(command, ROOT)
        if code != 0:
            raise ShearStageError("the direct shear failed (exit %d): %s" % (code, lines[-1] if lines else "no output"))
        envelope = {row["quantity"]: row for row in soil_tools.read_csv(os.path.join(output_dir, "direct_shear_envelope.csv"))}
        peaks = soil_tools.read_csv(os.path.join(output_dir, "direct_shear_peaks.csv"))
        wall = next((float(line.split()[2]) for line in lines if line.startswith("wall time ")), float("nan"))

        def quantity(name):
            row = envelope[name]
            return {k: float(row[k]) for k in ("input", "dem", "ci95_low", "ci95_high")}
        return {"arguments": arguments, "output_dir": output_dir, "wall_time_s": wall,
                "build": self.settings["build"][:12],
                "finished": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
                "cohesion_Pa": quantity("cohesion"), "friction_angle_deg": quantity("friction_angle"),
                "fit_r_squared_lowest": float(envelope["fit_r_squared_lowest"]["dem"]),
                "peaks": [{"seed": int(p["specimen_seed"]), "normal_Pa": float(p["normal_stress_at_peak_Pa"]),
                           "shear_Pa": float(p["peak_shear_stress_Pa"]), "at_end": int(p["peak_at_end_of_travel"])}
                          for p in peaks]}


def same_result(first, second):
    """(phi - target, c) pairs equal to 1e-9 of c: a change of the strength scale that
    moved nothing (the direct shear is deterministic, so an unbroken bond set gives the
    same peaks to the last digit)."""
    return all(abs(a - b) <= 1e-9 * max(abs(first[1]), 1.0) for a, b in zip(first, second))


def next_scale(scale, cohesion, target):
    """c is close to proportional to the bond strengths: scale by target/c, at most
    SCALE_STEP_LIMIT either way (and up by that much where the fit gave c <= 0)."""
    ratio = target / cohesion if cohesion > 0 else SCALE_STEP_LIMIT
    return scale * min(SCALE_STEP_LIMIT, max(1 / SCALE_STEP_LIMIT, ratio))


class ShearSearch:
    """The state of search_shear: the evaluations made, phi's bracket once phi - target
    has changed sign (a, fa), and the knob of the nearest phi where it did not change
    sign at the bracket end (the end, or the start where phi moved the wrong way),
    kept from then on."""

    def __init__(self, evaluate, targets, options, bracket, describe):
        self.evaluate, self.targets, self.options = evaluate, targets, options
        self.low, self.high = bracket
        self.describe = describe
        self.count = 0
        self.a = self.fa = None
        self.nearest = None

    def run(self, x, s):
        """phi - phi_target and c at knob x and strength scale s."""
        self.count += 1
        phi, c = self.evaluate(x, s)
        return phi - self.targets["phi"], c

    def end_for(self, f):
        return self.high if f < 0 else self.low

    def finish(self, x, s, f, c, outcome, converged, usable):
        return {"knob": x, "scale": s, "phi": f + self.targets["phi"], "c": c, "outcome": outcome,
                "converged": converged, "usable": usable, "moved": self.count > 1}

    def ended(self, x, s, f, c):
        """The result if (x, s) ends the search, else None."""
        phi_ok = abs(f) <= self.options.phi_tolerance
        c_ok = abs(c / self.targets["c"] - 1) <= self.options.cohesion_tolerance
        if phi_ok and c_ok:
            return self.finish(x, s, f, c, "converged" if self.count > 1 else "converged at the start", True, True)
        at_end = x == (self.end_for(f) if self.nearest is None else self.nearest)
        if self.a is None and at_end and not phi_ok and c_ok:
            return self.finish(x, s, f, c, "phi %s %.1f deg at %s (target %.1f deg); c within tolerance"
                               % ("reaches only" if f < 0 else "is still", f + self.targets["phi"],
                                  self.describe(x), self.targets["phi"]), False, True)
        return None

    def next_knob(self, x, f):
        if self.nearest is not None:
            return self.nearest
        if abs(f) <= self.options.phi_tolerance:
            return x
        if self.a is None:
            return self.end_for(f)
        return x - f * (x - self.a) / (f - self.fa)

    def update_bracket(self, x, f, x_new, f_new):
        if x_new == x or self.nearest is not None:
            return
        if f * f_new < 0:
            self.a, self.fa = x, f
        elif self.a is not None:
            self.fa *= 0.5  # Illinois: halve the retained end so that it cannot stall
        else:  # no sign change at the end: phi cannot be reached; keep the nearer
            self.nearest = x if abs(f_new) > abs(f) else x_new


def search_shear(evaluate, targets, start, options, bracket=(-1.0, 1.0), describe="knob = %g".__mod__):
    """The friction knob x on `bracket` for phi (phi rises with x), the strength scale
    for c (next_scale), both updated after every evaluation, from start = (x, scale);
    evaluate(x, scale) -> (phi_deg, c_Pa). x goes first to the bracket end on the side
    phi must move to, then by Illinois steps on phi - phi_target once it has changed
    sign; it stays where phi is within tolerance. Ends when
    - one evaluation has phi within options.phi_tolerance (deg) and c within
      options.cohesion_tolerance (relative): converged;
    - phi is still off at that bracket end and c within its tolerance: phi cannot
      be reached (usable: the nearest phi, and c, for the next stage);
    - a new strength scale changed neither phi nor c (no bond fails in the box; not usable);
    - options.shear_evaluations are spent.
    describe(x) names x in the messages. Returns {"knob", "scale", "phi", "c",
    "outcome", "converged", "usable", "moved"}."""
    search = ShearSearch(evaluate, targets, options, bracket, describe)
    x, s = start
    f, c = search.run(x, s)
    result = search.ended(x, s, f, c)
    while result is None and search.count < options.shear_evaluations:
        s_new = next_scale(s, c, targets["c"])
        x_new = search.next_knob(x, f)
        f_new, c_new = search.run(x_new, s_new)
        if x_new == x and s_new != s and same_result((f, c), (f_new, c_new)):
            return search.finish(x_new, s_new, f_new, c_new, (
                "c stays %.0f Pa and phi %.1f deg from strength scale %.4g to %.4g: no bond fails in the box "
                "(the peaks are not bond strength), so the scale cannot set c here"
                % (c_new, f_new + targets["phi"], s, s_new)), False, False)
        search.update_bracket(x, f, x_new, f_new)
        x, s, f, c = x_new, s_new, f_new, c_new
        result = search.ended(x, s, f, c)
    return result or search.finish(x, s, f, c, "no convergence in %d direct shears" % options.shear_evaluations,
                                   False, False)


def friction_settings(knob, base_friction, options):
    """The particle friction and rolling resistance mu_r of a knob value in [-1, 1]:
    below 0 the friction goes from the deck's (0) to options.friction_min (-1) without
    rolling resistance; above 0 mu_r goes from 0 to options.rolling_max (1) at the
    deck's friction. phi rises with the knob over the whole range."""
    if knob < 0:
        return (1 + knob) * base_friction - knob * options.friction_min, 0.0
    return base_friction, knob * options.rolling_max


def shear_stage(runs, variables, options, start=(0.0, 1.0)):
    """The shear stage for one soil at the deck overrides `variables` (K_n among
    them), from start = (knob, strength scale): the search over the direct shears,
    and the overrides it chose."""
    given, classes = run_tillage.case_inputs(runs.soil, variables, options.ranks, options.reduced)
    targets = {"phi": float(run_tillage.effective_value(classes, given, "soilFrictionAngle")),
               "c": float(run_tillage.effective_value(classes, given, "soilCohesion"))}
    # The friction the knob starts from: the deck's with the user's overrides, not a stage's.
    base_given, base_classes = run_tillage.case_inputs(runs.soil, dict(options.var), options.ranks, options.reduced)
    base_friction = particle_friction(base_classes, base_given)
    if not options.friction_min < base_friction:
        raise ShearStageError("--friction-min %g must be below the deck's particle friction %g"
                              % (options.friction_min, base_friction))

    def chosen(knob, scale):
        friction, mu_r = friction_settings(knob, base_friction, options)
        values = {k: v for k, v in variables.items()
                  if k not in ("rollingFriction", "rollingFrictionCoefficient", "ballFrictionCoefficient")}
        values["bondStrengthScale"] = "%.6g" % scale
        if knob < 0:
            values["ballFrictionCoefficient"] = "%.6g" % friction
        # mu_r = 0 is the deck without a rolling model, not a model with a zero limit.
        if mu_r > 0:
            values.update(rollingFriction=options.rolling_model, rollingFrictionCoefficient="%.6g" % mu_r)
        return values

    def describe(knob):
        friction, mu_r = friction_settings(knob, base_friction, options)
        return "friction %.4g, %s" % (friction, "mu_r = %g" % mu_r if mu_r > 0 else "no rolling resistance")

    def evaluate(knob, scale):
        record = runs.measure(chosen(knob, scale))
        phi, c = record["friction_angle_deg"]["dem"], record["cohesion_Pa"]["dem"]
        print("  %s shear: %s, strength scale %.4g, K_n %s N/m -> phi %.2f deg, c %.0f Pa%s"
              % (runs.soil, describe(knob), scale, variables.get("ballNormalStiffness", "(deck)"), phi, c,
                 " [cached]" if record["cached"] else ""), flush=True)
        return phi, c
    found = search_shear(evaluate, targets, start, options, describe=describe)
    found["variables"] = chosen(found["knob"], found["scale"])
    found["targets"] = targets
    found["settings"] = describe(found["knob"])
    return found
