#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Virtual direct-shear test of bonded soil (cohesion parallel_bond/soil).

Several specimens (random samples with different seeds) are sheared at
several normal stresses each: the lower half of the box is fixed, the upper
half moves along +x at a constant slow speed, a servo platen holds the normal
force. Each specimen's peak shear stresses give its Mohr-Coulomb line; the
DEM soil's c and phi are their mean over the specimens with a 95% Student-t
interval, reported beside the input c and phi as CSV files, a PNG plot and a
text table. Needs python3-matplotlib. See README.md for every input and output."""
import argparse
import importlib.util
import math
import os
import re
import shutil
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import soil_tools  # noqa: E402  (examples/soil_tools.py)
from soil_tools import SoilError, write_csv  # noqa: E402
from shear_box import make_specimen, write_box  # noqa: E402  (the box's meshes and the poured particles)

# Sample geometry and loading path (SI; lengths in particle diameters d, so that
# --particle-diameter scales the box with the particles). "small" is the pipeline
# check of the test suite: too few particles across the box for a meaningful
# envelope. "tillage" is the calibration's box for the tillage bin's particles
# (calibration/README.md): 12 d across (10 of the largest), 8 d high, at the normal
# stresses of the blade's working depth, sheared 30% of L: the loose bin material
# still hardens at 10% (examples/direct_shear/README.md).
SCENES = {
    "full": {"particle_diameter": 0.004, "box_diameters": 15, "lower_diameters": 5, "travel_diameters": 1.5,
             "shear_speed": 0.01, "normal_stresses": (5e3, 10e3, 20e3, 40e3), "specimens": 3},
    "small": {"particle_diameter": 0.006, "box_diameters": 6, "lower_diameters": 2, "travel_diameters": 0.5,
              "shear_speed": 0.03, "normal_stresses": (5e3, 15e3, 40e3), "specimens": 2},
    "tillage": {"particle_diameter": 0.018, "box_diameters": 12, "lower_diameters": 4, "travel_diameters": 3.6,
                "shear_speed": 0.01, "normal_stresses": (0.5e3, 2e3, 4e3), "specimens": 2},
}
SETTLE_CHECK_TIME = 0.02   # s between checks of the kinetic energy while settling
SETTLE_ENERGY_RATIO = 1e-3 # settled: kinetic energy / (total weight x mean diameter) below this
SETTLE_MAX_TIME = 2.0      # s
LOAD_CHECK_TIME = 0.01     # s between checks of the platen force while loading
LOAD_TOLERANCE = 0.02      # loaded: mean platen force within 2% of the target
LOAD_MAX_TIME = 16.0       # s (the calibrated fine soil's loosest specimen took 8.8 s at 0.5 kPa)
GRAVITY = 9.81             # m/s^2
SERVO_RESPONSE_STEPS = 200 # servo time constant against the sample's stiffness (shear.in)
SERVO_MAX_SPEED = 0.05     # m/s
RECORD_DIAMETERS = 0.005   # of the particle diameter: shear travel between records
SMOOTHING_WINDOW = 0.1     # of the particle diameter: moving average before the peak
MIN_PARTICLES_ACROSS = 10  # box length / particle diameter below which a warning is printed
CONFIDENCE = 0.95          # of the interval of c and phi over the specimens
# --rolling-friction names and LIGGGHTS' rolling_friction models.
ROLLING_MODELS = {"none": "off", "cdt": "cdt", "epsd": "epsd", "epsd2": "epsd2", "epsd3": "epsd3"}

# The density scalings checked to keep c and phi inside the unscaled test's 95 % intervals
# (README.md, "Check of the scaling"): (the checked soil's cohesion (Pa), F), least cohesive
# first. c rises with the shear's inertial number, so a soil takes the F of the least
# cohesive check at least as cohesive as it; one more cohesive than every check, none.
CHECKED_DENSITY_SCALING = ((2000.0, 4.0), (10000.0, 2.0))

SETTLED_LINE = re.compile(r"^settled: t = (\S+) s, kinetic energy ratio (\S+)")
TIME_STEP_LINE = re.compile(r"^time step (\S+) s = (\S+) x the critical step (\S+) s")
LOADED_LINE = re.compile(r"^loaded: platen force (\S+) N \(target (\S+) N\), platen at (\S+) m")


def argument_parser():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    run = parser.add_argument_group("runs and specimens")
    run.add_argument("--ranks", type=int, default=2, help="MPI ranks per LIGGGHTS run")
    run.add_argument("--launcher", help="liggghts-soil (default: $SOIL_LAUNCHER, PATH, "
                     "<repo>/build/liggghts-soil)")
    run.add_argument("--output-dir", default=os.path.join(os.path.dirname(HERE), "output", "direct_shear"),
                     help="results directory (default examples/output/direct_shear)")
    run.add_argument("--scene", choices=sorted(SCENES), default="full",
                     help="sample: full (default), small (pipeline check) or tillage (the calibration's)")
    run.add_argument("--specimens", type=int,
                     help="specimens, seeds --seed, --seed + 1, ... (>= 2; default per scene)")
    run.add_argument("--seed", type=int, default=20120117, help="particle layout seed of the first specimen")
    run.add_argument("--normal-stresses", type=float, nargs="+",
                     help="platen normal stresses (Pa); default per scene")
    run.add_argument("--bond-before-loading", action="store_true",
                     help="bond the settled sample, then load it (default: load, then bond)")
    sample = parser.add_argument_group("sample")
    sample.add_argument("--particle-diameter", type=float,
                        help="median particle diameter d (m); the box scales with it (default per scene)")
    sample.add_argument("--particle-size-spread", type=float, default=0.2,
                        help="s: diameters in d (1 +- s), in [0, 0.5) (-)")
    sample.add_argument("--size-distribution", choices=("uniform", "three_sizes"), default="uniform",
                        help="uniform in d (1 +- s), or equal numbers of d (1 - s), d, d (1 + s) as the tillage bin")
    sample.add_argument("--particle-density", type=float, default=2650.0, help="(kg/m^3)")
    sample.add_argument("--local-damping", type=float, default=0.7, help="PFC local damping (-)")
    run.add_argument("--density-scaling", type=float,
                     help="F: particle density x F and gravity / F, so that every weight and force stays and the "
                          "time step grows by sqrt(F) (quasi-static mass scaling, README.md; >= 1; default by "
                          "--soil-cohesion: 4 up to 2 kPa, 2 up to 10 kPa, 1 above)")
    run.add_argument("--time-step-fraction", type=float, default=0.5,
                     help="time step over the critical step of the smallest bonded pair, in (0, 1) (default 0.5)")
    add_bond_options(parser.add_argument_group("bonds (strengths from c and phi of the soil)"))
    add_contact_options(parser.add_argument_group("particle contacts"))
    return parser


def add_bond_options(bonds):
    bonds.add_argument("--soil-cohesion", type=float, default=2000.0, help="c (Pa)")
    bonds.add_argument("--soil-friction-angle", type=float, default=35.0, help="phi (degrees)")
    bonds.add_argument("--soil-tensile-strength", type=float,
                       help="bond tensile strength overriding c cot(phi) (Pa)")
    bonds.add_argument("--bond-strength-scale", type=float, default=1.0,
                       help="multiplies the cohesion and tensile strength the bond strengths come from (> 0, -)")
    bonds.add_argument("--strength-rule", default="tension_cutoff",
                       help="bondStrengthRule of examples/common/strength_rule.in")
    bonds.add_argument("--strength-scatter-cov", type=float, default=0.0,
                       help="per-bond strength scatter, normal with this coefficient of variation (0: none)")
    bonds.add_argument("--strength-weibull-modulus", type=float, default=0.0,
                       help="per-bond strength scatter, Weibull with this modulus (0: none)")
    bonds.add_argument("--strength-scatter-seed", type=int, default=1, help="seed of the per-bond factors")
    bonds.add_argument("--bond-stiffness", type=float, default=1e7,
                       help="bond normal stiffness (Pa/m)")
    bonds.add_argument("--bond-shear-stiffness", type=float, help="bond shear stiffness (Pa/m); default --bond-stiffness")
    bonds.add_argument("--bond-radius-multiplier", type=float, default=1.0, help="R_m (-)")
    bonds.add_argument("--bond-gap", type=float, default=0.05,
                       help="pairs closer than (1+G)(r_i+r_j) are bonded (-)")
    for name, what in (("bending", "bonds carry bending moment"), ("twisting", "bonds carry twisting moment"),
                       ("break-at-reach", "a bond stretched to the edge of its neighbour reach breaks as mode reach"
                                          " (off: stops the run)")):
        bonds.add_argument("--bond-" + name, choices=("on", "off"), default="on", help="%s (default on)" % what)


def add_contact_options(contacts):
    contacts.add_argument("--ball-normal-stiffness", type=float, default=6000.0,
                          help="PFC ball normal stiffness K_n (N/m); contact k_n = K_n/2")
    contacts.add_argument("--ball-stiffness-ratio", type=float, default=1.0, help="K_s/K_n (-)")
    contacts.add_argument("--particle-friction", type=float,
                          help="particle-particle friction coefficient (-); default tan(phi)")
    contacts.add_argument("--wall-friction", type=float, default=0.0,
                          help="particle-box and particle-platen friction coefficient (-)")
    contacts.add_argument("--rolling-friction", choices=sorted(ROLLING_MODELS), default="none",
                          help="rolling resistance of particle contacts (LIGGGHTS rolling_friction)")
    contacts.add_argument("--rolling-friction-coefficient", type=float, default=0.1,
                          help="mu_r, in [0, 1] (-)")
    contacts.add_argument("--rolling-viscous-damping", type=float, default=0.3, help="eta_r of epsd, epsd3, in [0, 1] (-)")
    contacts.add_argument("--rolling-stiffness-factor", type=float, default=2.25, help="epsd3 rolling spring factor, >= 1 (-)")


def parse_arguments(argv):
    """The options, with each scene's defaults filled in and every range checked."""
    args = argument_parser().parse_args(argv)
    scene = SCENES[args.scene]
    args.specimens = scene["specimens"] if args.specimens is None else args.specimens
    args.normal_stresses = args.normal_stresses or scene["normal_stresses"]
    if args.particle_diameter is None:
        args.particle_diameter = scene["particle_diameter"]
    if args.bond_shear_stiffness is None:
        args.bond_shear_stiffness = args.bond_stiffness
    args.density_scaling_origin = "given"
    if args.density_scaling is None:
        args.density_scaling, args.density_scaling_origin = default_density_scaling(args.soil_cohesion)
    for name, value, valid, text in (
            ("--particle-diameter", args.particle_diameter, args.particle_diameter > 0, "> 0 m"),
            ("--particle-size-spread", args.particle_size_spread, 0 <= args.particle_size_spread < 0.5, "[0, 0.5)"),
            ("--bond-strength-scale", args.bond_strength_scale, args.bond_strength_scale > 0, "> 0"),
            ("--rolling-friction-coefficient", args.rolling_friction_coefficient,
             0 <= args.rolling_friction_coefficient <= 1, "[0, 1]"),
            ("--rolling-viscous-damping", args.rolling_viscous_damping, 0 <= args.rolling_viscous_damping <= 1, "[0, 1]"),
            ("--rolling-stiffness-factor", args.rolling_stiffness_factor, args.rolling_stiffness_factor >= 1, ">= 1"),
            ("--density-scaling", args.density_scaling, args.density_scaling >= 1, ">= 1"),
            ("--time-step-fraction", args.time_step_fraction, 0 < args.time_step_fraction < 1, "(0, 1)")):
        if not (math.isfinite(value) and valid):
            raise SoilError("%s %g is outside its valid range %s" % (name, value, text))
    if args.specimens < 2:
        raise SoilError("--specimens %d: at least 2 are needed for an interval" % args.specimens)
    if len(args.normal_stresses) < 2 or min(args.normal_stresses) <= 0:
        raise SoilError("--normal-stresses: at least two positive normal stresses (Pa) are needed")
    return args


def default_density_scaling(cohesion):
    """F for a soil of cohesion c (Pa) and why: that of the least cohesive check at least as
    cohesive (CHECKED_DENSITY_SCALING), else 1."""
    for checked, factor in CHECKED_DENSITY_SCALING:
        if cohesion <= checked:
            return factor, "the default for c <= %g kPa, checked at c = %g kPa" % (checked / 1e3, checked / 1e3)
    return 1.0, "the default for c above %g kPa, the most cohesive check" % (CHECKED_DENSITY_SCALING[-1][0] / 1e3)


def scene_geometry(args):
    """The sample's lengths (m) for the scene and particle diameter of args."""
    scene = SCENES[args.scene]
    d = args.particle_diameter
    return {"particle_diameter": d, "box_length": scene["box_diameters"] * d,
            "lower_height": scene["lower_diameters"] * d, "shear_distance": scene["travel_diameters"] * d,
            "shear_speed": scene["shear_speed"], "size_spread": args.particle_size_spread,
            "size_distribution": args.size_distribution}


def require_matplotlib():
    """Checked before the runs, not after them."""
    if importlib.util.find_spec("matplotlib") is None:
        raise SoilError("the plot needs matplotlib: install python3-matplotlib (Debian's /usr/bin/python3 has it)")


# --- model inputs ---------------------------------------------------------------

def model_inputs(args, scene, work):
    """Deck variables of model.in, shared by both stages."""
    phi = math.radians(args.soil_friction_angle)
    d, spread = scene["particle_diameter"], scene["size_spread"]
    kn = 0.5 * args.ball_normal_stiffness  # two equal balls in series (examples/README.md)
    scale = args.bond_strength_scale
    tensile = ("print 'bond tensile strength from the strength rule'" if args.soil_tensile_strength is None
               else "fix soilTensile all property/global soilTensileStrength peratomtypepair 2 "
                    + " ".join([repr(scale * args.soil_tensile_strength)] * 4))
    friction = args.particle_friction if args.particle_friction is not None else math.tan(phi)
    return {
        "exampleDir": HERE, "timeStepFraction": args.time_step_fraction,
        "smallestRadius": 0.5 * d * (1 - spread), "largestDiameter": d * (1 + spread),
        "particleDensity": args.particle_density * args.density_scaling,
        "contactNormalStiffness": kn, "contactShearStiffness": kn * args.ball_stiffness_ratio,
        "particleFriction": friction, "wallFriction": args.wall_friction,
        "bondRadiusMultiplier": args.bond_radius_multiplier,
        "bondNormalStiffness": args.bond_stiffness, "bondShearStiffness": args.bond_shear_stiffness,
        "bondCohesion": scale * args.soil_cohesion, "soilFrictionAngle": args.soil_friction_angle,
        "rollingModel": ROLLING_MODELS[args.rolling_friction],
        "rollingFrictionCoefficient": args.rolling_friction_coefficient,
        "rollingViscousDamping": args.rolling_viscous_damping, "rollingStiffnessFactor": args.rolling_stiffness_factor,
        "tensileStrengthCommand": tensile, "bondStrengthRule": args.strength_rule,
        "bondStrengthScatterCov": args.strength_scatter_cov, "bondStrengthWeibullModulus": args.strength_weibull_modulus,
        "bondStrengthScatterSeed": args.strength_scatter_seed,
        "bondBending": args.bond_bending, "bondTwisting": args.bond_twisting,
        "bondBreakAtReach": args.bond_break_at_reach,
        "localDamping": args.local_damping, "gravity": GRAVITY / args.density_scaling, "particleDiameter": d,
        "lowerBoxFile": os.path.join(work, "lower_box.stl"), "upperBoxFile": os.path.join(work, "upper_box.stl"),
    }


def slow_down(args):
    """sqrt(F): with the density x F and gravity / F the sample's motions take sqrt(F)
    times as long (forces unchanged, accelerations / F), so the settling and loading
    times and their checks stretch by it and the servo's speed limit shrinks by it (the
    loading is the unscaled one, step for step); the time step grows by the same factor.
    Only the shear keeps its speed in m/s, and so runs sqrt(F) times faster."""
    return math.sqrt(args.density_scaling)


def run_liggghts(launcher, ranks, deck, variables, workdir):
    """Screen lines of one stage; a failure is a SoilError with LIGGGHTS' message."""
    command = soil_tools.liggghts_command(launcher, os.path.join(HERE, deck), ranks, variables, log="log.liggghts")
    code, lines = soil_tools.run(command, workdir)
    return soil_tools.check_run(code, lines, "in %s (%s)" % (deck, workdir), os.path.join(workdir, "log.liggghts"))


def prepare_specimen(launcher, args, model, specimen):
    """Pours and settles the specimen (prepare.in); returns the time step (s) and
    the settling line."""
    screen = run_liggghts(launcher, args.ranks, "prepare.in",
                          dict(model, dataFile=os.path.join(specimen["dir"], "particles.data"),
                               settleCheckTime=SETTLE_CHECK_TIME * slow_down(args),
                               settleEnergyRatio=SETTLE_ENERGY_RATIO,
                               settleMaxTime=SETTLE_MAX_TIME * slow_down(args)), specimen["dir"])
    source = "the screen output of prepare.in in " + specimen["dir"]
    time_step = float(soil_tools.last_match(screen, TIME_STEP_LINE, "'time step'", source).group(1))
    return time_step, soil_tools.last_match(screen, SETTLED_LINE, "'settled:'", source).group(0)


# --- analysis -----------------------------------------------------------------

def moving_average(values, half_width):
    out = []
    for k in range(len(values)):
        window = values[max(0, k - half_width):k + half_width + 1]
        out.append(sum(window) / len(window))
    return out


def analyse_curve(table, area, half_width):
    """Shear and normal stress at the shear plane (nominal area), their
    smoothed peak and where it occurs."""
    shear = [-f / area for f in table["upperForceX_N"]]  # the box pushes the sample along +x
    normal = [(f + w) / area for f, w in zip(table["platenForceZ_N"], table["upperWeight_N"])]
    smoothed = moving_average(shear, half_width)
    normal_smoothed = moving_average(normal, half_width)
    peak = max(range(len(smoothed)), key=smoothed.__getitem__)
    # Still rising at the end of the travel: no peak, the value there stands in for it
    # (as D3080 takes the stress at 10% relative displacement when there is no peak).
    at_end = peak >= len(smoothed) - 1 - half_width
    return {"shear": shear, "normal": normal, "smoothed": smoothed, "peak_index": peak,
            "peak_at_end": at_end,
            "peak_shear": smoothed[peak], "peak_normal": normal_smoothed[peak],
            "peak_displacement": table["displacement_m"][peak]}


def shear_specimen(launcher, args, model, scene, specimen, stress):
    """Loads, bonds and shears the specimen at one normal stress (shear.in); returns
    its curve, peak and bond counts."""
    length, d = scene["box_length"], scene["particle_diameter"]
    area = length * length
    run_dir = os.path.join(specimen["dir"], "sigma_%g_Pa" % stress)
    os.makedirs(run_dir)
    started = time.time()
    variables = dict(model, restartFile=os.path.join(specimen["dir"], "settled.restart"),
                     platenFile=os.path.join(os.path.dirname(specimen["dir"]), "platen.stl"),
                     platenGap=0.1 * d, platenCentreX=0.5 * length, platenCentreY=0.5 * length,
                     targetForce=stress * area, servoMaxSpeed=SERVO_MAX_SPEED / slow_down(args),
                     servoResponseSteps=SERVO_RESPONSE_STEPS,
                     # axial stiffness of the sample ~ (k_n / d) A / H, H = 2 x lower half
                     sampleStiffness=model["contactNormalStiffness"] / d * area / (2 * scene["lower_height"]),
                     shearPlaneZ=scene["lower_height"], bondGap=args.bond_gap,
                     bondBeforeLoading=int(args.bond_before_loading), loadCheckTime=LOAD_CHECK_TIME * slow_down(args),
                     loadTolerance=LOAD_TOLERANCE, loadMaxTime=LOAD_MAX_TIME * slow_down(args),
                     shearSpeed=scene["shear_speed"],
                     shearDistance=scene["shear_distance"], recordDisplacement=RECORD_DIAMETERS * d)
    screen = run_liggghts(launcher, args.ranks, "shear.in", variables, run_dir)
    loaded = soil_tools.last_match(screen, LOADED_LINE, "'loaded:'", "the screen output of shear.in in " + run_dir)
    table = soil_tools.read_table(os.path.join(run_dir, "shear.dat"))
    half_width = max(1, int(round(0.5 * SMOOTHING_WINDOW / RECORD_DIAMETERS)))
    result = analyse_curve(table, area, half_width)
    result.update({"target": stress, "seed": specimen["seed"], "loaded": loaded.group(0),
                   "solid_fraction": specimen["solid"] / (area * table["platenZ_m"][0]),
                   "displacement": table["displacement_m"], "platen_z": table["platenZ_m"],
                   "intact": table["intact"], "broken": table["broken"],
                   "created": int(table["intact"][0] + table["broken"][0]),
                   "modes": [int(table[k][-1]) for k in ("brokenTension", "brokenShear",
                                                         "brokenBending", "brokenTwist")],
                   "wall_s": time.time() - started})
    return result


def fit_envelope(points):
    """Least-squares line tau = c + sigma tan(phi) through (sigma, tau): c (Pa), phi
    (degrees), R^2."""
    n = len(points)
    mean_s = sum(p[0] for p in points) / n
    mean_t = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mean_s) ** 2 for p in points)
    sxt = sum((p[0] - mean_s) * (p[1] - mean_t) for p in points)
    slope = sxt / sxx
    intercept = mean_t - slope * mean_s
    residual = sum((p[1] - intercept - slope * p[0]) ** 2 for p in points)
    total = sum((p[1] - mean_t) ** 2 for p in points)
    return intercept, math.degrees(math.atan(slope)), 1 - residual / total if total > 0 else 1.0


def student_t_quantile(probability, dof):
    """The quantile of Student's t distribution with dof degrees of freedom (bisection
    on its CDF, integrated by Simpson's rule: well below 1e-6 for dof >= 1)."""
    norm = math.gamma(0.5 * (dof + 1)) / (math.sqrt(dof * math.pi) * math.gamma(0.5 * dof))

    def cdf(t):  # t >= 0; substitution x = atan(u) keeps the heavy tail finite
        steps = 2000
        h = math.atan(t) / steps
        f = [norm * (1 + math.tan(k * h) ** 2 / dof) ** (-0.5 * (dof + 1)) / math.cos(k * h) ** 2
             for k in range(steps + 1)]
        return 0.5 + h / 3 * (f[0] + f[-1] + 4 * sum(f[1:-1:2]) + 2 * sum(f[2:-1:2]))
    low, high = 0.0, 1e3
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if cdf(mid) < probability else (low, mid)
    return 0.5 * (low + high)


def interval(values):
    """Mean of the specimens' values and its CONFIDENCE Student-t interval
    mean +- t(1 - (1 - CONFIDENCE)/2, n - 1) s / sqrt(n) (s: sample standard deviation)."""
    n = len(values)
    mean = sum(values) / n
    spread = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = student_t_quantile(1 - 0.5 * (1 - CONFIDENCE), n - 1) * spread / math.sqrt(n)
    return {"mean": mean, "low": mean - half, "high": mean + half, "std": spread}


def envelope_over_specimens(results, specimens):
    """Each specimen's fit, and c and phi over the specimens with their interval."""
    fits = []
    for specimen in specimens:
        mine = [r for r in results if r["seed"] == specimen["seed"]]
        c, phi, r_squared = fit_envelope([(r["peak_normal"], r["peak_shear"]) for r in mine])
        fits.append(dict(specimen, cohesion=c, friction_angle=phi, r_squared=r_squared))
    return {"fits": fits, "cohesion": interval([f["cohesion"] for f in fits]),
            "friction_angle": interval([f["friction_angle"] for f in fits])}


# --- outputs ------------------------------------------------------------------

def plot(path, results, envelope, args, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (curves, mohr) = plt.subplots(1, 2, figsize=(11, 4.5))
    first = envelope["fits"][0]["seed"]
    for result in (r for r in results if r["seed"] == first):
        line, = curves.plot([u * 1e3 for u in result["displacement"]],
                            [t / 1e3 for t in result["shear"]], lw=0.5, alpha=0.4)
        curves.plot([u * 1e3 for u in result["displacement"]], [t / 1e3 for t in result["smoothed"]],
                    color=line.get_color(), label="%.0f kPa" % (result["target"] / 1e3))
        curves.plot(result["peak_displacement"] * 1e3, result["peak_shear"] / 1e3, "o", color=line.get_color())
    curves.set_xlabel("shear displacement (mm)")
    curves.set_ylabel("shear stress (kPa)")
    curves.legend(title="normal stress")
    curves.set_title("shear stress vs displacement (specimen seed %d)" % first)

    top = 1.1 * max(r["peak_normal"] for r in results) / 1e3

    def line(c, phi):
        return [0, top], [c / 1e3, c / 1e3 + top * math.tan(math.radians(phi))]
    for k, fit in enumerate(envelope["fits"]):
        mine = [r for r in results if r["seed"] == fit["seed"]]
        dots, = mohr.plot([r["peak_normal"] / 1e3 for r in mine], [r["peak_shear"] / 1e3 for r in mine],
                          "os^vD"[k % 5], label="specimen seed %d" % fit["seed"])
        mohr.plot(*line(fit["cohesion"], fit["friction_angle"]), color=dots.get_color(), lw=0.7)
    c, phi = envelope["cohesion"], envelope["friction_angle"]
    mohr.plot(*line(c["mean"], phi["mean"]), "k-",
              label="DEM: c = %.2f [%.2f, %.2f] kPa, phi = %.1f [%.1f, %.1f] deg"
              % (c["mean"] / 1e3, c["low"] / 1e3, c["high"] / 1e3, phi["mean"], phi["low"], phi["high"]))
    mohr.plot(*line(args.soil_cohesion, args.soil_friction_angle), "r--",
              label="input: c = %.2f kPa, phi = %.1f deg" % (args.soil_cohesion / 1e3, args.soil_friction_angle))
    mohr.set_xlabel("normal stress at peak (kPa)")
    mohr.set_ylabel("peak shear stress (kPa)")
    mohr.set_xlim(0, top)
    mohr.set_ylim(bottom=0)
    mohr.legend(fontsize=7)
    mohr.set_title("Mohr-Coulomb envelope (95%% interval over %d specimens)" % len(envelope["fits"]))
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def write_tables(out, results, envelope, args, box_ratio):
    """The curves, peaks, specimens and envelope CSV files."""
    write_csv(os.path.join(out, "direct_shear_curves.csv"),
              ["specimen_seed", "target_normal_stress_Pa", "shear_displacement_m", "shear_stress_Pa",
               "shear_stress_smoothed_Pa", "normal_stress_Pa", "platen_z_m", "bonds_intact", "bonds_broken"],
              [[r["seed"], r["target"], r["displacement"][k], r["shear"][k], r["smoothed"][k], r["normal"][k],
                r["platen_z"][k], int(r["intact"][k]), int(r["broken"][k])]
               for r in results for k in range(len(r["displacement"]))])
    write_csv(os.path.join(out, "direct_shear_peaks.csv"),
              ["specimen_seed", "target_normal_stress_Pa", "normal_stress_at_peak_Pa", "peak_shear_stress_Pa",
               "displacement_at_peak_m", "peak_at_end_of_travel", "solid_fraction", "bonds_created",
               "bonds_broken_at_peak", "bonds_broken_at_end", "broken_tension", "broken_shear", "broken_bending",
               "broken_twist"],
              [[r["seed"], r["target"], r["peak_normal"], r["peak_shear"], r["peak_displacement"],
                int(r["peak_at_end"]), r["solid_fraction"], r["created"], int(r["broken"][r["peak_index"]]),
                int(r["broken"][-1])] + r["modes"] for r in results])
    write_csv(os.path.join(out, "direct_shear_specimens.csv"),
              ["specimen_seed", "particles", "cohesion_Pa", "friction_angle_deg", "fit_r_squared"],
              [[f["seed"], f["count"], f["cohesion"], f["friction_angle"], f["r_squared"]] for f in envelope["fits"]])
    c, phi = envelope["cohesion"], envelope["friction_angle"]
    write_csv(os.path.join(out, "direct_shear_envelope.csv"),
              ["quantity", "unit", "input", "dem", "ci95_low", "ci95_high", "std_over_specimens"],
              [["cohesion", "Pa", args.soil_cohesion, c["mean"], c["low"], c["high"], c["std"]],
               ["friction_angle", "deg", args.soil_friction_angle, phi["mean"], phi["low"], phi["high"], phi["std"]],
               ["fit_r_squared_lowest", "-", "", min(f["r_squared"] for f in envelope["fits"]), "", "", ""],
               ["specimens", "-", "", len(envelope["fits"]), "", "", ""],
               ["box_length_over_particle_diameter", "-", "", box_ratio, "", "", ""]])


def table_text(results, envelope, args, header, wall_time):
    lines = header + ["", "%8s %13s %14s %15s %12s %15s %15s" % (
        "specimen", "sigma_N (kPa)", "at peak (kPa)", "tau_peak (kPa)", "u_peak (mm)", "solid fraction",
        "bonds broken")]
    for r in results:
        lines.append("%8d %13.1f %14.2f %15.2f %11.2f%s %15.3f %9d/%d" % (
            r["seed"], r["target"] / 1e3, r["peak_normal"] / 1e3, r["peak_shear"] / 1e3,
            r["peak_displacement"] * 1e3, "*" if r["peak_at_end"] else " ", r["solid_fraction"],
            r["broken"][r["peak_index"]], r["created"]))
    if any(r["peak_at_end"] for r in results):
        lines.append("* no peak: still rising at the end of the travel, the value there is used")
    lines += ["", "%8s %10s %12s %8s" % ("specimen", "c (kPa)", "phi (deg)", "fit R^2")]
    lines += ["%8d %10.2f %12.1f %8.3f" % (f["seed"], f["cohesion"] / 1e3, f["friction_angle"], f["r_squared"])
              for f in envelope["fits"]]
    c, phi = envelope["cohesion"], envelope["friction_angle"]
    lines += ["",
              "%-20s %10s %10s   %s" % ("", "input", "DEM", "95%% interval over %d specimens" % len(envelope["fits"])),
              "%-20s %10.2f %10.2f   [%.2f, %.2f]" % ("cohesion c (kPa)", args.soil_cohesion / 1e3,
                                                     c["mean"] / 1e3, c["low"] / 1e3, c["high"] / 1e3),
              "%-20s %10.1f %10.1f   [%.1f, %.1f]" % ("friction angle (deg)", args.soil_friction_angle,
                                                     phi["mean"], phi["low"], phi["high"]),
              "", "wall time %.0f s on %d MPI rank(s)" % (wall_time, args.ranks)]
    return "\n".join(lines) + "\n"


# --- the test -------------------------------------------------------------------

def box_size_lines(scene):
    """The box size in particle diameters, and a warning below MIN_PARTICLES_ACROSS."""
    d = scene["particle_diameter"]
    ratio = scene["box_length"] / d
    lines = ["shear box %.0f mm = %.1f particle diameters across (d = %.1f mm, largest %.1f mm), "
             "lower half %.1f diameters high" % (scene["box_length"] * 1e3, ratio, d * 1e3,
                                                d * (1 + scene["size_spread"]) * 1e3, scene["lower_height"] / d)]
    if ratio < MIN_PARTICLES_ACROSS:
        lines.append("WARNING: the shear box is only %.1f particles across (fewer than %d): the walls "
                     "dominate, and c and phi are not those of the bulk soil" % (ratio, MIN_PARTICLES_ACROSS))
    return ratio, lines


def main(argv=None):
    args = parse_arguments(argv)
    require_matplotlib()
    launcher = soil_tools.find_tool("launcher", args.launcher)
    started = time.time()
    scene_name = args.scene
    scene = scene_geometry(args)
    out = os.path.abspath(args.output_dir)
    work = os.path.join(out, "work")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    write_box(work, scene)
    model = model_inputs(args, scene, work)
    box_ratio, box_lines = box_size_lines(scene)
    print("\n".join(box_lines))

    specimens, results, time_step = [], [], None
    for k in range(args.specimens):
        specimen = make_specimen(work, scene, args.seed + k, model["particleDensity"])
        time_step, settled = prepare_specimen(launcher, args, model, specimen)
        print("specimen seed %d: %d particles, time step %.3g s; %s" % (specimen["seed"], specimen["count"],
                                                                        time_step, settled))
        specimens.append(specimen)
        for stress in args.normal_stresses:
            result = shear_specimen(launcher, args, model, scene, specimen, stress)
            results.append(result)
            print("  %s\n  sigma_N %6.1f kPa: peak tau %6.2f kPa at %.2f mm (sigma at peak %.2f kPa), "
                  "%d of %d bonds broken by then; %.0f s"
                  % (result["loaded"], stress / 1e3, result["peak_shear"] / 1e3, result["peak_displacement"] * 1e3,
                     result["peak_normal"] / 1e3, result["broken"][result["peak_index"]], result["created"],
                     result["wall_s"]))

    envelope = envelope_over_specimens(results, specimens)
    title = ("direct shear, %s sample, rule %s: input c = %.1f kPa, phi = %.0f deg"
             % (scene_name, args.strength_rule, args.soil_cohesion / 1e3, args.soil_friction_angle))
    plot(os.path.join(out, "direct_shear.png"), results, envelope, args, title)
    write_tables(out, results, envelope, args, box_ratio)
    header = ["Virtual direct-shear test: %s sample, %d specimens, strength rule %s, bonds %s loading"
              % (scene_name, args.specimens, args.strength_rule, "before" if args.bond_before_loading else "after"),
              "particle friction %.3f, rolling friction %s (mu_r %.3g), contact k_n %.0f N/m, bond stiffness "
              "%.3g / %.3g Pa/m (normal / shear), bond strength scale %.4g, time step %.3g s (%g x critical), "
              "density scaling %g (%s; particle density %g kg/m^3, gravity %.4g m/s^2)"
              % (model["particleFriction"], args.rolling_friction, args.rolling_friction_coefficient,
                 model["contactNormalStiffness"], args.bond_stiffness, args.bond_shear_stiffness,
                 args.bond_strength_scale, time_step, args.time_step_fraction, args.density_scaling,
                 args.density_scaling_origin, model["particleDensity"], model["gravity"])] + box_lines
    table = table_text(results, envelope, args, header, time.time() - started)
    with open(os.path.join(out, "direct_shear_table.txt"), "w") as handle:
        handle.write(table)
    print(table + "results in " + out)
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("run_direct_shear.py", main))
