#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Virtual direct-shear test of bonded soil (cohesion parallel_bond/soil).

A shear box of bonded spheres is sheared at several normal stresses: the lower
half of the box is fixed, the upper half moves along +x at a constant slow
speed, a servo platen holds the normal force. The peak shear stresses give the
DEM soil's Mohr-Coulomb envelope, reported beside the input c and phi as a CSV,
a PNG plot and a text table. See README.md for every input and output."""
import argparse
import csv
import math
import os
import random
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

RULE_SETTINGS = {
    "tension_cutoff": "tension_cutoff on mohr_coulomb off",
    "cohesion": "tension_cutoff off mohr_coulomb off",
    "mohr_coulomb": "tension_cutoff on mohr_coulomb on",
}

# Sample geometry and loading path (SI). "small" is the pipeline check of the
# test suite: too few particles across the box for a meaningful envelope.
SCENES = {
    "full": {"box_length": 0.06, "lower_height": 0.02, "particle_diameter": 0.004,
             "shear_distance": 0.006, "shear_speed": 0.01,
             "normal_stresses": (5e3, 10e3, 20e3, 40e3)},
    "small": {"box_length": 0.036, "lower_height": 0.012, "particle_diameter": 0.006,
              "shear_distance": 0.003, "shear_speed": 0.03,
              "normal_stresses": (5e3, 15e3, 40e3)},
}
SIZE_SPREAD = 0.2          # diameters uniform in (1 +- SIZE_SPREAD) x particle_diameter
PACKING_GUESS = 0.6        # sizes the particle count for a sample of 2 x lower_height
POURING_FRACTION = 0.3     # solid fraction of the random column the particles fall from
SETTLE_CHECK_TIME = 0.02   # s between checks of the kinetic energy while settling
SETTLE_ENERGY_RATIO = 1e-3 # settled: kinetic energy / (total weight x mean diameter) below this
SETTLE_MAX_TIME = 2.0      # s
LOAD_CHECK_TIME = 0.01     # s between checks of the platen force while loading
LOAD_TOLERANCE = 0.02      # loaded: mean platen force within 2% of the target
LOAD_MAX_TIME = 1.0        # s
TIME_STEP_FRACTION = 0.25  # of the critical step of the smallest bonded pair
SERVO_RESPONSE_STEPS = 200 # servo time constant against the sample's stiffness
SERVO_MAX_SPEED = 0.05     # m/s
RECORD_DISPLACEMENT = 2e-5 # m of shear between records
SMOOTHING_WINDOW = 0.1     # of the particle diameter: moving average before the peak


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ranks", type=int, default=2, help="MPI ranks per LIGGGHTS run")
    parser.add_argument("--launcher", help="liggghts-soil (default: $SOIL_LAUNCHER, "
                        "<repo>/build/liggghts-soil, or liggghts-soil on PATH)")
    parser.add_argument("--output-dir", default="direct_shear_output", help="results directory")
    parser.add_argument("--small", action="store_true", help="small, fast sample (pipeline check)")
    parser.add_argument("--soil-cohesion", type=float, default=2000.0, help="c (Pa)")
    parser.add_argument("--soil-friction-angle", type=float, default=35.0, help="phi (degrees)")
    parser.add_argument("--soil-tensile-strength", type=float,
                        help="bond tensile strength overriding c cot(phi) (Pa)")
    parser.add_argument("--strength-rule", choices=sorted(RULE_SETTINGS), default="tension_cutoff")
    parser.add_argument("--normal-stresses", type=float, nargs="+",
                        help="platen normal stresses (Pa); default per scene")
    parser.add_argument("--bond-before-loading", action="store_true",
                        help="bond the settled sample, then load it (default: load, then bond)")
    parser.add_argument("--ball-normal-stiffness", type=float, default=6000.0,
                        help="PFC ball normal stiffness K_n (N/m); contact k_n = K_n/2")
    parser.add_argument("--ball-stiffness-ratio", type=float, default=1.0, help="K_s/K_n (-)")
    parser.add_argument("--particle-friction", type=float,
                        help="particle-particle friction coefficient (-); default tan(phi)")
    parser.add_argument("--wall-friction", type=float, default=0.0,
                        help="particle-box and particle-platen friction coefficient (-)")
    parser.add_argument("--bond-stiffness", type=float, default=1e7,
                        help="bond normal and shear stiffness (Pa/m)")
    parser.add_argument("--bond-radius-multiplier", type=float, default=1.0, help="R_m (-)")
    parser.add_argument("--bond-gap", type=float, default=0.05,
                        help="pairs closer than (1+G)(r_i+r_j) are bonded (-)")
    parser.add_argument("--particle-density", type=float, default=2650.0, help="(kg/m^3)")
    parser.add_argument("--local-damping", type=float, default=0.7, help="PFC local damping (-)")
    parser.add_argument("--seed", type=int, default=20120117, help="particle layout seed")
    return parser.parse_args()


def find_launcher(given):
    candidates = [given, os.environ.get("SOIL_LAUNCHER"), os.path.join(ROOT, "build", "liggghts-soil"),
                  shutil.which("liggghts-soil")]
    for path in candidates:
        if path and os.access(path, os.X_OK):
            return os.path.abspath(path)
    sys.exit("liggghts-soil not found: build the project or pass --launcher PATH")


# --- geometry ----------------------------------------------------------------

def write_stl(path, name, triangles):
    with open(path, "w") as handle:
        handle.write("solid %s\n" % name)
        for triangle in triangles:
            handle.write(" facet normal 0 0 0\n  outer loop\n")
            for vertex in triangle:
                handle.write("   vertex %.9g %.9g %.9g\n" % vertex)
            handle.write("  endloop\n endfacet\n")
        handle.write("endsolid %s\n" % name)


def rectangle(a, b, c, d):
    """Two triangles of the quadrilateral a-b-c-d (corners in order)."""
    return [(a, b, c), (a, c, d)]


def box_walls(length, z0, z1):
    """The four side walls of a square box over [0, length]^2, from z0 to z1."""
    walls = []
    for (x0, y0), (x1, y1) in (((0, 0), (length, 0)), ((length, 0), (length, length)),
                               ((length, length), (0, length)), ((0, length), (0, 0))):
        walls += rectangle((x0, y0, z0), (x1, y1, z0), (x1, y1, z1), (x0, y0, z1))
    return walls


def flange(length, width, z):
    """Horizontal ring at height z from the box rim outwards by `width`."""
    inner = [(0, 0), (length, 0), (length, length), (0, length)]
    outer = [(-width, -width), (length + width, -width), (length + width, length + width),
             (-width, length + width)]
    ring = []
    for k in range(4):
        i0, i1, o0, o1 = inner[k], inner[(k + 1) % 4], outer[k], outer[(k + 1) % 4]
        ring += rectangle(i0 + (z,), o0 + (z,), o1 + (z,), i1 + (z,))
    return ring


def random_particles(scene, seed):
    """Non-overlapping particles at random places (random sequential addition)
    in a column over the box floor, loose enough to place quickly, with
    diameters uniform in (1 +- SIZE_SPREAD) d; returns them and the column height."""
    rng = random.Random(seed)
    d = scene["particle_diameter"]
    d_min, d_max = d * (1 - SIZE_SPREAD), d * (1 + SIZE_SPREAD)
    length = scene["box_length"]
    mean_cube = (d_max ** 4 - d_min ** 4) / (4 * (d_max - d_min))  # E[d^3]
    solid = PACKING_GUESS * length * length * 2 * scene["lower_height"]
    count = int(round(solid / (math.pi / 6 * mean_cube)))
    height = solid / (POURING_FRACTION * length * length)
    cells = {}  # (i, j, k) of a d_max grid -> particles whose centre lies in it
    particles = []
    while len(particles) < count:
        diameter = rng.uniform(d_min, d_max)
        r = 0.5 * diameter
        centre = (rng.uniform(r, length - r), rng.uniform(r, length - r), rng.uniform(r, height - r))
        cell = tuple(int(x // d_max) for x in centre)
        near = (other for di in (-1, 0, 1) for dj in (-1, 0, 1) for dk in (-1, 0, 1)
                for other in cells.get((cell[0] + di, cell[1] + dj, cell[2] + dk), ()))
        if any(sum((a - b) ** 2 for a, b in zip(centre, o[1])) < (r + 0.5 * o[0]) ** 2 for o in near):
            continue
        particles.append((diameter, centre))
        cells.setdefault(cell, []).append(particles[-1])
    return particles, height


def write_data(path, particles, domain, density):
    with open(path, "w") as handle:
        handle.write("direct-shear particles (run_direct_shear.py)\n\n%d atoms\n2 atom types\n\n"
                     % len(particles))
        for axis, (lo, hi) in zip("xyz", domain):
            handle.write("%.9g %.9g %slo %shi\n" % (lo, hi, axis, axis))
        handle.write("\nAtoms\n\n")
        for tag, (diameter, (x, y, z)) in enumerate(particles, 1):
            handle.write("%d 1 %.9g %.9g %.9g %.9g %.9g\n" % (tag, diameter, density, x, y, z))


# --- model inputs ---------------------------------------------------------------

def model_inputs(args, scene):
    """Deck variables shared by both stages and the derived numbers the driver needs."""
    phi = math.radians(args.soil_friction_angle)
    c = args.soil_cohesion
    d = scene["particle_diameter"]
    r_min, r_max = 0.5 * d * (1 - SIZE_SPREAD), 0.5 * d * (1 + SIZE_SPREAD)
    kn = 0.5 * args.ball_normal_stiffness  # two equal balls in series (examples/README.md)
    kt = kn * args.ball_stiffness_ratio

    # Critical step of the smallest bonded pair, with the contact springs as well as the bond
    # springs (the model checks the bond springs only): the fastest of normal, twist and
    # shear-with-bending vibration, as in bondCriticalTimeSteps of the kernel.
    mass = args.particle_density * 4 / 3 * math.pi * r_min ** 3
    inertia = 0.4 * mass * r_min ** 2
    bond_radius = args.bond_radius_multiplier * r_min
    area = math.pi * bond_radius ** 2
    kb = args.bond_stiffness
    normal_sq = (kn + kb * area) * 2 / mass
    shear_sq = (kt + kb * area) * (2 / mass + 2 * r_min ** 2 / inertia)
    bending_sq = kb * 0.25 * area * bond_radius ** 2 * 2 / inertia
    twist_sq = kb * 0.5 * area * bond_radius ** 2 * 2 / inertia
    critical = 1 / math.sqrt(max(normal_sq, twist_sq, shear_sq + bending_sq))
    time_step = TIME_STEP_FRACTION * critical

    # Room for the particles' own motion between list builds: the bond model widens the
    # pairs' contact distance itself and guards its bonds at run time.
    skin = 0.2 * 2 * r_max

    tensile = ("print 'bond tensile strength from the strength rule'" if args.soil_tensile_strength is None
               else "fix soilTensile all property/global soilTensileStrength peratomtypepair 2 "
                    + " ".join([repr(args.soil_tensile_strength)] * 4))
    friction = args.particle_friction if args.particle_friction is not None else math.tan(phi)
    variables = {
        "exampleDir": HERE, "timeStep": time_step, "neighborSkin": skin,
        "contactNormalStiffness": kn, "contactShearStiffness": kt,
        "particleFriction": friction, "wallFriction": args.wall_friction,
        "bondRadiusMultiplier": args.bond_radius_multiplier,
        "bondNormalStiffness": kb, "bondShearStiffness": kb,
        "soilCohesion": c, "soilFrictionAngle": args.soil_friction_angle,
        "tensileStrengthCommand": tensile, "strengthRule": RULE_SETTINGS[args.strength_rule],
        "localDamping": args.local_damping, "gravity": 9.81, "particleDiameter": d,
    }
    return variables, {"time_step": time_step, "contact_stiffness": kn,
                       "particle_friction": friction}


def run_liggghts(launcher, ranks, deck, variables, workdir):
    command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks), launcher,
               "-in", os.path.join(HERE, deck), "-log", "log.liggghts"]
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    proc = subprocess.run(command, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          encoding="utf-8", errors="replace")
    if proc.returncode != 0 or "ERROR" in proc.stdout:
        sys.exit("%s failed in %s:\n%s" % (deck, workdir, proc.stdout[-3000:]))
    return proc.stdout


def read_table(path):
    with open(path) as handle:
        lines = handle.read().splitlines()
    header = lines[0].lstrip("#").split()
    rows = [[float(x) for x in line.split()] for line in lines[1:] if line.strip()]
    return {name: [row[k] for row in rows] for k, name in enumerate(header)}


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


def fit_envelope(points):
    """Least-squares line tau = c + sigma tan(phi) through (sigma, tau)."""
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


def plot(path, results, envelope, args, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (curves, mohr) = plt.subplots(1, 2, figsize=(11, 4.5))
    for result in results:
        label = "%.0f kPa" % (result["target"] / 1e3)
        line, = curves.plot([u * 1e3 for u in result["displacement"]],
                            [t / 1e3 for t in result["shear"]], lw=0.5, alpha=0.4)
        curves.plot([u * 1e3 for u in result["displacement"]], [t / 1e3 for t in result["smoothed"]],
                    color=line.get_color(), label=label)
        curves.plot(result["peak_displacement"] * 1e3, result["peak_shear"] / 1e3, "o",
                    color=line.get_color())
    curves.set_xlabel("shear displacement (mm)")
    curves.set_ylabel("shear stress (kPa)")
    curves.legend(title="normal stress")
    curves.set_title("shear stress vs displacement")

    sigmas = [r["peak_normal"] for r in results]
    taus = [r["peak_shear"] for r in results]
    top = 1.1 * max(sigmas)
    c_dem, phi_dem, _ = envelope
    mohr.plot([s / 1e3 for s in sigmas], [t / 1e3 for t in taus], "ko", label="DEM peaks")
    mohr.plot([0, top / 1e3], [c_dem / 1e3, (c_dem + top * math.tan(math.radians(phi_dem))) / 1e3],
              "k-", label="DEM fit: c = %.2f kPa, phi = %.1f deg" % (c_dem / 1e3, phi_dem))
    c_in, phi_in = args.soil_cohesion, args.soil_friction_angle
    mohr.plot([0, top / 1e3], [c_in / 1e3, (c_in + top * math.tan(math.radians(phi_in))) / 1e3],
              "r--", label="input: c = %.2f kPa, phi = %.1f deg" % (c_in / 1e3, phi_in))
    mohr.set_xlabel("normal stress at peak (kPa)")
    mohr.set_ylabel("peak shear stress (kPa)")
    mohr.set_xlim(0, top / 1e3)
    mohr.set_ylim(bottom=0)
    mohr.legend()
    mohr.set_title("Mohr-Coulomb envelope")
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def write_outputs(out, results, envelope, args, scene_name, derived, wall_time):
    with open(os.path.join(out, "direct_shear_curves.csv"), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["target_normal_stress_Pa", "shear_displacement_m", "shear_stress_Pa",
                         "shear_stress_smoothed_Pa", "normal_stress_Pa", "platen_z_m",
                         "bonds_intact", "bonds_broken"])
        for r in results:
            for k in range(len(r["displacement"])):
                writer.writerow([r["target"], r["displacement"][k], r["shear"][k], r["smoothed"][k],
                                 r["normal"][k], r["platen_z"][k], int(r["intact"][k]),
                                 int(r["broken"][k])])
    peak_columns = ["target_normal_stress_Pa", "normal_stress_at_peak_Pa", "peak_shear_stress_Pa",
                    "displacement_at_peak_m", "peak_at_end_of_travel", "solid_fraction", "bonds_created", "bonds_broken_at_peak",
                    "bonds_broken_at_end", "broken_tension", "broken_shear", "broken_bending",
                    "broken_twist"]
    with open(os.path.join(out, "direct_shear_peaks.csv"), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(peak_columns)
        for r in results:
            writer.writerow([r["target"], r["peak_normal"], r["peak_shear"], r["peak_displacement"],
                             int(r["peak_at_end"]), r["solid_fraction"], r["created"],
                             int(r["broken"][r["peak_index"]]), int(r["broken"][-1])]
                            + r["modes"])
    c_dem, phi_dem, r_squared = envelope
    with open(os.path.join(out, "direct_shear_envelope.csv"), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["quantity", "unit", "input", "dem"])
        writer.writerow(["cohesion", "Pa", args.soil_cohesion, c_dem])
        writer.writerow(["friction_angle", "deg", args.soil_friction_angle, phi_dem])
        writer.writerow(["fit_r_squared", "-", "", r_squared])

    lines = [
        "Virtual direct-shear test: %s sample, strength rule %s, bonds %s loading"
        % (scene_name, args.strength_rule, "before" if args.bond_before_loading else "after"),
        "particle friction %.3f, contact k_n %.0f N/m, bond stiffness %.3g Pa/m, time step %.3g s"
        % (derived["particle_friction"], derived["contact_stiffness"], args.bond_stiffness,
           derived["time_step"]),
        "",
        "%13s %14s %15s %12s %15s %15s" % ("sigma_N (kPa)", "at peak (kPa)", "tau_peak (kPa)",
                                            "u_peak (mm)", "solid fraction", "bonds broken"),
    ]
    for r in results:
        lines.append("%13.1f %14.2f %15.2f %11.2f%s %15.3f %9d/%d" % (
            r["target"] / 1e3, r["peak_normal"] / 1e3, r["peak_shear"] / 1e3,
            r["peak_displacement"] * 1e3, "*" if r["peak_at_end"] else " ", r["solid_fraction"],
            r["broken"][r["peak_index"]], r["created"]))
    if any(r["peak_at_end"] for r in results):
        lines.append("* no peak: still rising at the end of the travel, the value there is used")
    lines += ["",
              "%-20s %10s %10s" % ("", "input", "DEM"),
              "%-20s %10.2f %10.2f" % ("cohesion c (kPa)", args.soil_cohesion / 1e3, c_dem / 1e3),
              "%-20s %10.1f %10.1f" % ("friction angle (deg)", args.soil_friction_angle, phi_dem),
              "%-20s %10s %10.3f" % ("fit R^2", "", r_squared),
              "", "wall time %.0f s on %d MPI rank(s)" % (wall_time, args.ranks)]
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "direct_shear_table.txt"), "w") as handle:
        handle.write(table)
    return table


def main():
    args = parse_arguments()
    started = time.time()
    scene_name = "small" if args.small else "full"
    scene = SCENES[scene_name]
    stresses = args.normal_stresses or scene["normal_stresses"]
    if len(stresses) < 2 or min(stresses) <= 0:
        sys.exit("give at least two positive normal stresses")
    launcher = find_launcher(args.launcher)
    out = os.path.abspath(args.output_dir)
    work = os.path.join(out, "work")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    length, lower = scene["box_length"], scene["lower_height"]
    d = scene["particle_diameter"]
    travel = scene["shear_distance"]
    ring = travel + 2 * d  # flanges cover the uncovered strip of either half
    particles, column = random_particles(scene, args.seed)
    box_top = column + d
    domain = [(-ring - d, length + ring + travel + d), (-ring - d, length + ring + d),
              (-d, box_top + d)]
    write_data(os.path.join(work, "particles.data"), particles, domain, args.particle_density)
    count = len(particles)
    solid = sum(math.pi / 6 * p[0] ** 3 for p in particles)  # m^3
    write_stl(os.path.join(work, "lower_box.stl"), "lowerBox",
              rectangle((0, 0, 0), (length, 0, 0), (length, length, 0), (0, length, 0))
              + box_walls(length, 0, lower) + flange(length, ring, lower))
    write_stl(os.path.join(work, "upper_box.stl"), "upperBox",
              box_walls(length, lower, box_top) + flange(length, ring, lower))
    write_stl(os.path.join(work, "platen.stl"), "platen",
              rectangle((-ring, -ring, 0), (length + ring + travel, -ring, 0),
                        (length + ring + travel, length + ring, 0), (-ring, length + ring, 0)))

    model, derived = model_inputs(args, scene)
    dt = derived["time_step"]
    model.update({"lowerBoxFile": os.path.join(work, "lower_box.stl"),
                  "upperBoxFile": os.path.join(work, "upper_box.stl")})
    print("%s sample: %d particles, box %.0f mm square, shear plane at %.0f mm, time step %.3g s"
          % (scene_name, count, length * 1e3, lower * 1e3, dt))
    screen = run_liggghts(launcher, args.ranks, "prepare.in",
                          dict(model, dataFile=os.path.join(work, "particles.data"),
                               settleCheckTime=SETTLE_CHECK_TIME,
                               settleEnergyRatio=SETTLE_ENERGY_RATIO,
                               settleMaxTime=SETTLE_MAX_TIME), work)
    print([line for line in screen.splitlines() if line.startswith("settled:")][-1])

    area = length * length
    # Servo: velocity = vel_max kp (F_target - F)/F_target, i.e. a gain of vel_max kp / F_target
    # (m/(N s)); set against the sample's axial stiffness ~ (k_n / d) A / H so that the force
    # error decays over SERVO_RESPONSE_STEPS steps.
    sample_stiffness = derived["contact_stiffness"] / d * area / (2 * lower)
    gain = 1 / (sample_stiffness * SERVO_RESPONSE_STEPS * dt)
    shear_steps = int(round(travel / scene["shear_speed"] / dt))
    record_every = max(1, int(round(RECORD_DISPLACEMENT / scene["shear_speed"] / dt)))
    half_width = max(1, int(round(0.5 * SMOOTHING_WINDOW * d / RECORD_DISPLACEMENT)))
    results = []
    for stress in stresses:
        run_dir = os.path.join(work, "sigma_%g_Pa" % stress)
        os.makedirs(run_dir)
        target = stress * area
        variables = dict(model, restartFile=os.path.join(work, "settled.restart"),
                         platenFile=os.path.join(work, "platen.stl"), platenGap=0.1 * d,
                         platenCentreX=0.5 * length, platenCentreY=0.5 * length,
                         targetForce=target, servoMaxSpeed=SERVO_MAX_SPEED,
                         servoGain=gain * target / SERVO_MAX_SPEED, shearPlaneZ=lower,
                         bondGap=args.bond_gap, bondBeforeLoading=int(args.bond_before_loading),
                         loadCheckTime=LOAD_CHECK_TIME, loadTolerance=LOAD_TOLERANCE,
                         loadMaxTime=LOAD_MAX_TIME, shearSpeed=scene["shear_speed"],
                         shearSteps=shear_steps, recordEvery=record_every)
        step_started = time.time()
        screen = run_liggghts(launcher, args.ranks, "shear.in", variables, run_dir)
        loaded = [line for line in screen.splitlines() if line.startswith("loaded:")][-1]
        table = read_table(os.path.join(run_dir, "shear.dat"))
        result = analyse_curve(table, area, half_width)
        result.update({"target": stress, "solid_fraction": solid / (area * table["platenZ_m"][0]),
                       "displacement": table["displacement_m"],
                       "platen_z": table["platenZ_m"], "intact": table["intact"],
                       "broken": table["broken"],
                       "created": int(table["intact"][0] + table["broken"][0]),
                       "modes": [int(table[k][-1]) for k in ("brokenTension", "brokenShear",
                                                             "brokenBending", "brokenTwist")]})
        results.append(result)
        print(loaded)
        print("sigma_N %6.1f kPa: peak tau %6.2f kPa at %.2f mm (sigma at peak %.2f kPa), "
              "%d of %d bonds broken by then; %.0f s"
              % (stress / 1e3, result["peak_shear"] / 1e3, result["peak_displacement"] * 1e3,
                 result["peak_normal"] / 1e3, result["broken"][result["peak_index"]],
                 result["created"], time.time() - step_started))

    envelope = fit_envelope([(r["peak_normal"], r["peak_shear"]) for r in results])
    title = ("direct shear, %s sample, rule %s: input c = %.1f kPa, phi = %.0f deg"
             % (scene_name, args.strength_rule, args.soil_cohesion / 1e3, args.soil_friction_angle))
    plot(os.path.join(out, "direct_shear.png"), results, envelope, args, title)
    print(write_outputs(out, results, envelope, args, scene_name, derived, time.time() - started))
    print("results in", out)


if __name__ == "__main__":
    try:
        import matplotlib  # noqa: F401  (Debian's python3-matplotlib)
    except ImportError:
        if os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
                and os.path.exists("/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        sys.exit("matplotlib is missing: apt-get install python3-matplotlib")
    main()
