# SPDX-License-Identifier: GPL-2.0-or-later
"""Two-sphere decks of the parallel bond (cohesion parallel_bond, fix parallel_bond/create),
compared with the closed forms of Potyondy & Cundall (2004):
  tension, shear, bending, twist  prescribed quasi-static loading breaks the bond in that mode
                                  at F = sigma*A, F = tau*A, M = sigma*I/R, M = tau*J/R (1%)
  oscillation  a free bonded pair vibrates with period 2 pi sqrt(m_red / (kn A)) (1%) and
               keeps kinetic + bond energy within 1e-6 over 1e5 steps
  no_reform    a broken bond never re-forms when the spheres touch again
  moments_off  'bending off' / 'twisting off' transmit no such moment and never break by it
  periodic_tension, periodic_shear, periodic_bending, periodic_twist
               the same break in a box periodic in x, y and z, the bond across the boundary of
               each axis in turn (the closed forms' axes turned onto it), on 1 and 2 ranks (the
               ranks split along that axis): the closed forms, and the same log on 1 and 2 ranks
  periodic_image  an oblique bonded pair in free motion across the x boundary of a box 0..0.1 m, at
               centres where B's image x + L rounds otherwise than A's x - L (so the two ranks'
               own ghost images give two different centre lines), on 1 and 2 ranks (one sphere
               each): at every step the force on B is bit for bit minus the force on A, and every
               position, velocity, force and torque is the 1-rank run's bit for bit
Usage: check_two_sphere.py SUBTEST"""
import math
import sys

import decktest

# Sphere A (type 1) and a smaller sphere B (type 2), so that R = R_m min(r_A, r_B) is tested;
# normal and shear values differ, so that a model swapping them fails.
PARAMETERS = {
    "diameterA": 0.010, "diameterB": 0.008,  # m
    "density": 2500.0,  # kg/m^3
    "initialGap": 0.002,  # surface gap / (r_A + r_B): the contact spring stays out of the loading
    "bondGap": 0.005,  # fix parallel_bond/create gap G: bonds the gapped pair
    "radiusMultiplier": 0.8,
    "bondKn": 2e8, "bondKs": 1e8,  # Pa/m
    "bondSigma": 8e3, "bondTau": 5e3,  # Pa
    "contactKn": 2e3, "contactKt": 2e3,  # N/m
    "friction": 0.5,
    "dt": 1e-6,  # s
    "skin": 5e-4,  # m
    "printEvery": 1,
    "bending": "on", "twisting": "on",
}
RADIUS_A = PARAMETERS["diameterA"] / 2  # m
RADIUS_B = PARAMETERS["diameterB"] / 2  # m
DISTANCE_0 = (RADIUS_A + RADIUS_B) * (1 + PARAMETERS["initialGap"])  # centre distance at bonding (m)


def contact_arms(distance):
    """Distances (m) from the centres of A and B to the contact point, mid-gap or mid-overlap."""
    arm_a = (distance + RADIUS_A - RADIUS_B) / 2
    return arm_a, distance - arm_a


ARM_A, ARM_B = contact_arms(DISTANCE_0)
BOND_RADIUS = PARAMETERS["radiusMultiplier"] * min(RADIUS_A, RADIUS_B)  # m
BOND_AREA = math.pi * BOND_RADIUS ** 2  # m^2
BOND_INERTIA = math.pi * BOND_RADIUS ** 4 / 4  # m^4
BOND_POLAR = math.pi * BOND_RADIUS ** 4 / 2  # m^4
MASS_A = PARAMETERS["density"] * 4 / 3 * math.pi * RADIUS_A ** 3  # kg
MASS_B = PARAMETERS["density"] * 4 / 3 * math.pi * RADIUS_B ** 3  # kg
SIGMA = PARAMETERS["bondSigma"]  # Pa
TAU = PARAMETERS["bondTau"]  # Pa

# The closed-form load is reached between two steps, never on one, so round-off cannot move the
# break by a step; about 2000 steps of loading resolve the break load to 0.05%.
BREAK_STEP = 2000.37

# Per mode: closed-form load at break (N or N m), the bond spring carrying that load (N/m or
# N m/rad), the strength and the log column it is compared with.
MODES = {
    "tension": (SIGMA * BOND_AREA, PARAMETERS["bondKn"] * BOND_AREA, SIGMA, "sigma_max_Pa"),
    "shear": (TAU * BOND_AREA, PARAMETERS["bondKs"] * BOND_AREA, TAU, "tau_max_Pa"),
    "bending": (SIGMA * BOND_INERTIA / BOND_RADIUS, PARAMETERS["bondKn"] * BOND_INERTIA, SIGMA,
                "sigma_max_Pa"),
    "twist": (TAU * BOND_POLAR / BOND_RADIUS, PARAMETERS["bondKs"] * BOND_POLAR, TAU, "tau_max_Pa"),
}


# The frame of a run: the closed forms' x, y, z (x along the bond) are the deck's axes
# AXIS, AXIS + 1, AXIS + 2 (cyclic, a rotation: moments keep their sign); with PERIODIC the box is
# periodic and the bond crosses the boundary of axis AXIS.
FRAME = {"axis": 0, "periodic": False}
BOX_LENGTH = 0.1  # m: two_sphere_common.in's box, -0.05..0.05 in each axis


def to_deck(v):
    """A vector of the closed forms' frame in the deck's axes."""
    deck = [0.0] * 3
    for c in range(3):
        deck[(FRAME["axis"] + c) % 3] = v[c]
    return deck


def vector(row, quantity, atom):
    deck = [row["%s%s%d" % (quantity, axis, atom)] for axis in "xyz"]
    return [deck[(FRAME["axis"] + c) % 3] for c in range(3)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def minus(a, b):
    return [x - y for x, y in zip(a, b)]


def scaled(a, s):
    return [x * s for x in a]


def length(a):
    return math.sqrt(dot(a, a))


def unit(a):
    return scaled(a, 1 / length(a))


def centre_line(row):
    line = minus(vector(row, "", 2), vector(row, "", 1))
    if FRAME["periodic"]:  # B's image nearest A
        line[0] -= BOX_LENGTH * round(line[0] / BOX_LENGTH)
    return line


def frame_variables(ranks):
    """Deck variables of the frame: in the periodic one, A just inside the upper boundary of the
    axis, B across it (given wrapped), and on 2 ranks the ranks split along the axis, so that each
    owns one sphere and sees the other as a ghost image."""
    if not FRAME["periodic"]:
        return {}
    a = [BOX_LENGTH / 2 - 0.4 * DISTANCE_0, 0.0, 0.0]
    b = [a[0] + DISTANCE_0 - BOX_LENGTH, 0.0, 0.0]
    grid = ["2" if ranks == 2 else "1"] + ["1", "1"]
    variables = {"boundaryStyle": "p p p", "processorGrid": " ".join(to_deck(grid))}
    for name, centre in (("a", to_deck(a)), ("b", to_deck(b))):
        variables.update({name + axis: value for axis, value in zip("xyz", centre)})
    return variables


def run(deck, **variables):
    """Runs a two-sphere deck; returns its pair.dat as a list of rows and its broken-bond log."""
    return run_deck(deck, 1, **variables)[:2]


def run_deck(deck, ranks, **variables):
    """run on that many ranks; also returns the broken-bond log's text."""
    variables = dict(PARAMETERS, **dict(variables, **frame_variables(ranks)))
    workdir = decktest.run(deck, variables, "launcher", ranks)
    table = decktest.read_table(workdir + "/pair.dat")
    log = decktest.read_csv(workdir + "/broken.csv")
    with open(workdir + "/broken.csv") as handle:
        text = handle.read()
    decktest.cleanup(workdir)
    return [dict(zip(table, values)) for values in zip(*table.values())], log, text


def loading_rate(mode):
    """Deformation rate (m/s or rad/s) that reaches the closed-form break at BREAK_STEP."""
    closed, spring = MODES[mode][:2]
    return closed / spring / (BREAK_STEP * PARAMETERS["dt"])


def rotation_variables(mode, steps):
    """Spins A and B about their own centres at omega_A = ratio * omega_B. Bending: about a
    tangent axis with omega_A r_A = -omega_B r_B (arms to the contact point), so that neither
    contact point moves and there is no shear. Twist: about the bond axis, where any ratio is pure
    twist; unequal rates check that the relative spin is what counts."""
    axis, ratio = ((0, 1, 0), -ARM_B / ARM_A) if mode == "bending" else ((1, 0, 0), -0.5)
    omega_b = loading_rate(mode) / (1 - ratio)
    return {"axisX": axis[0], "axisY": axis[1], "axisZ": axis[2],
            "omegaA": ratio * omega_b, "omegaB": omega_b, "steps": steps}


def restoring_load(mode, row):
    """(load, deformation) of one row: the bond's force or moment on B against the prescribed
    motion (positive when it resists it), and the deformation of the bond spring."""
    line = centre_line(row)
    normal = unit(line)
    if mode == "tension":
        return -dot(vector(row, "f", 2), normal), length(line) - DISTANCE_0
    if mode == "shear":
        # B moves along y; the shear plane turns with the normal, so the shear displacement is
        # the integral of cos(angle) du = d0 asinh(u / d0).
        shear_direction = unit(minus([0, 1, 0], scaled(normal, normal[1])))
        return (-dot(vector(row, "f", 2), shear_direction),
                DISTANCE_0 * math.asinh(line[1] / DISTANCE_0))
    spin = minus(vector(row, "w", 2), vector(row, "w", 1))
    return -dot(vector(row, "tq", 2), unit(spin)), length(spin) * row["time"]


def require_close(measured, expected, tolerance, what):
    error = abs(measured / expected - 1)
    decktest.require(error < tolerance, "%s = %.6g, expected %.6g (%.4f%%)"
                     % (what, measured, expected, 100 * error))


def break_index(rows, log, mode):
    """Row of the step at which the one bond broke, checked against the log and the counts."""
    decktest.require(len(log) == 1, "exactly one broken bond in the log (%d)" % len(log))
    record = log[0]
    decktest.require(record["mode"] == mode, "log break mode %s, expected %s" % (record["mode"], mode))
    step = int(record["step"])
    index = next(k for k, row in enumerate(rows) if row["broken"] > 0)
    decktest.require(rows[index]["step"] == step,
                     "count of broken bonds rises at the logged step %d" % step)
    before, after = rows[:index], rows[index:]
    decktest.require(all(r["created"] == 1 and r["intact"] == 1 and r["bondsPerAtom"] == 2
                         for r in before), "one intact bond (2 per-atom counts) before step %d" % step)
    decktest.require(all(r["created"] == 1 and r["intact"] == 0 and r["broken"] == 1 and
                         r[mode] == 1 and r["bondsPerAtom"] == 0 for r in after),
                     "no intact bond, one broken in mode %s from step %d on" % (mode, step))
    return index, record


def require_no_load(rows, what):
    """No force and no torque on B in these rows (no bond and no contact)."""
    largest = max(length(vector(r, "f", 2)) + length(vector(r, "tq", 2)) for r in rows)
    decktest.require(largest == 0.0, "no force or torque on B %s (largest %g)" % (what, largest))


def check_break(mode, ranks=1):
    """Checks the break against the closed forms; returns the broken-bond log's text."""
    closed, spring, strength, stress_column = MODES[mode]
    steps = int(1.2 * BREAK_STEP)
    if mode in ("tension", "shear"):
        velocity = loading_rate(mode)
        motion = to_deck([velocity if mode == "tension" else 0, velocity if mode == "shear" else 0, 0])
        rows, log, text = run_deck("two_sphere_translate.in", ranks, vx=motion[0], vy=motion[1], vz=motion[2],
                              steps=steps)
    else:
        variables = rotation_variables(mode, steps)
        axis = to_deck([variables["axisX"], variables["axisY"], variables["axisZ"]])
        variables.update(axisX=axis[0], axisY=axis[1], axisZ=axis[2])
        rows, log, text = run_deck("two_sphere_rotate.in", ranks, **variables)
    index, record = break_index(rows, log, mode)
    # The load the intact bond would carry at the break step, from the last two intact steps.
    measured = 2 * restoring_load(mode, rows[index - 1])[0] - restoring_load(mode, rows[index - 2])[0]
    require_close(measured, closed, 0.01, "%s: load on B at break (from forces and torques)" % mode)
    reconstructed = spring * restoring_load(mode, rows[index])[1]
    require_close(reconstructed, closed, 0.01,
                  "%s: load at break (prescribed deformation x bond spring)" % mode)
    require_close(float(record[stress_column]), strength, 0.01, "%s: logged %s" % (mode, stress_column))
    last_intact = rows[index - 1]
    if mode == "shear":
        # The shear force acts at the contact point, so it also turns B about its centre.
        shear_force = restoring_load(mode, last_intact)[0]
        arm_b = contact_arms(length(centre_line(last_intact)))[1]
        require_close(length(vector(last_intact, "tq", 2)), shear_force * arm_b, 0.01,
                      "shear: torque on B from the shear force at the contact point (N m)")
    if mode in ("bending", "twist"):
        force = max(length(vector(r, "f", 2)) for r in rows[:index])
        decktest.require(force < 1e-6 * TAU * BOND_AREA,
                         "%s: pure moment, no force on B while intact (%g N)" % (mode, force))
    require_no_load(rows[index:], "after the break")
    return text


def check_periodic_break(mode):
    FRAME["periodic"] = True
    for axis in range(3):
        FRAME["axis"] = axis
        logs = [check_break(mode, ranks) for ranks in (1, 2)]
        decktest.require(logs[0] == logs[1], "%s across the periodic %s boundary: the same broken-bond "
                         "log on 1 and 2 ranks" % (mode, "xyz"[axis]))


# periodic_image: x of A and B (m) in the box 0..L, L = 0.1 m. Rounded in the last bits, the
# centre line differs between (x_B + L) - x_A (B's image, on A's rank) and x_B - (x_A - L)
# (A's image, on B's rank); the test checks that the centres are such a case.
IMAGE_BOX = (0.0, 0.1)
IMAGE_CENTRES = {"ax": 0.0974, "ay": 0.05, "az": 0.05, "bx": 0.0028, "by": 0.0551, "bz": 0.0449}
IMAGE_MOTION = {"vAx": -0.004, "vAy": 0.011, "vAz": 0.006, "vBx": 0.009, "vBy": -0.003, "vBz": -0.007,
                "wAx": 3.0, "wAy": -2.0, "wAz": 5.0, "wBx": -4.0, "wBy": 1.0, "wBz": 2.5}
IMAGE_STEPS = 300
IMAGE_COLUMNS = ("x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "tqx", "tqy", "tqz")


def read_dump(path):
    """[{atom id: {column: value}}] per dumped step of a LIGGGHTS dump custom text file."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    frames, k = [], 0
    while k < len(lines):
        count = int(lines[k + 3])
        columns = lines[k + 8].split()[2:]
        atoms = {}
        for line in lines[k + 9:k + 9 + count]:
            row = dict(zip(columns, (float(v) for v in line.split())))
            atoms[int(row["id"])] = row
        frames.append(atoms)
        k += 9 + count
    return frames


def check_periodic_image():
    length = IMAGE_BOX[1] - IMAGE_BOX[0]
    a, b = IMAGE_CENTRES["ax"], IMAGE_CENTRES["bx"]
    decktest.require((b + length) - a != b - (a - length),
                     "the centres round: (x_B + L) - x_A = %r, x_B - (x_A - L) = %r"
                     % ((b + length) - a, b - (a - length)))
    runs = {}
    for ranks in (1, 2):
        variables = dict(PARAMETERS, boundaryStyle="p p p", processorGrid="%d 1 1" % ranks, boxLow=IMAGE_BOX[0],
                         boxHigh=IMAGE_BOX[1], steps=IMAGE_STEPS, **dict(IMAGE_CENTRES, **IMAGE_MOTION))
        workdir = decktest.run("two_sphere_periodic_image.in", variables, "launcher", ranks)
        frames = read_dump(workdir + "/forces.dump")
        rows = decktest.read_table(workdir + "/pair.dat")
        decktest.cleanup(workdir)
        decktest.require(len(frames) == IMAGE_STEPS + 1 and all(i == 1 for i in rows["intact"]),
                         "%d ranks: one intact bond over %d dumped steps" % (ranks, len(frames)))
        runs[ranks] = frames
    force = max(abs(f[1]["fx"]) + abs(f[1]["fy"]) + abs(f[1]["fz"]) for f in runs[1])
    decktest.require(force > 0, "the bond carries a force (largest |fx|+|fy|+|fz| on A %g N)" % force)
    for ranks, frames in runs.items():
        # == on finite doubles is bit for bit, but for the sign of a zero (the bond's first step).
        opposite = [step for step, f in enumerate(frames)
                    if any(not f[2][c] == -f[1][c] for c in ("fx", "fy", "fz"))]
        decktest.require(not opposite, "%d ranks: the force on B is minus the force on A bit for bit at every "
                         "step (differs at %d steps, first %s)" % (ranks, len(opposite), opposite[:1]))
    differing = [(step, atom, c) for step, (one, two) in enumerate(zip(runs[1], runs[2])) for atom in (1, 2)
                 for c in IMAGE_COLUMNS if one[atom][c].hex() != two[atom][c].hex()]
    decktest.require(not differing, "2 ranks give the 1-rank positions, velocities, forces and torques bit "
                     "for bit (differ: %d values, first %s)" % (len(differing), differing[:1]))


def check_oscillation():
    spring = PARAMETERS["bondKn"] * BOND_AREA  # N/m
    reduced_mass = MASS_A * MASS_B / (MASS_A + MASS_B)  # kg
    omega = math.sqrt(spring / reduced_mass)  # rad/s
    amplitude = 1e-5  # m: below the initial gap (no contact) and the breaking stretch
    # omega dt = 1e-3: velocity Verlet's energy error ~ (omega dt)^2 / 4 stays below 1e-6.
    dt = 1e-3 / omega
    relative_speed = amplitude * omega  # m/s
    steps = 100000
    rows, log = run("two_sphere_oscillation.in", dt=dt, steps=steps, printEvery=10,
                    vA=-relative_speed * MASS_B / (MASS_A + MASS_B),
                    vB=relative_speed * MASS_A / (MASS_A + MASS_B))
    decktest.require(not log and all(r["intact"] == 1 and r["broken"] == 0 for r in rows),
                     "the bond stays intact for %d steps" % steps)
    gap = min(length(centre_line(r)) for r in rows) - RADIUS_A - RADIUS_B
    decktest.require(gap > 0, "the spheres never touch (smallest gap %.3g m)" % gap)

    stretch = [length(centre_line(r)) - DISTANCE_0 for r in rows]
    times = [r["time"] for r in rows]
    crossings = [times[k] - stretch[k] * (times[k + 1] - times[k]) / (stretch[k + 1] - stretch[k])
                 for k in range(len(rows) - 1) if stretch[k] * stretch[k + 1] < 0]
    decktest.require(len(crossings) > 20, "%d zero crossings of the stretch" % len(crossings))
    period = 2 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    require_close(period, 2 * math.pi / omega, 0.01, "oscillation period (s)")

    inertia_a = 0.4 * MASS_A * RADIUS_A ** 2  # kg m^2
    inertia_b = 0.4 * MASS_B * RADIUS_B ** 2  # kg m^2

    def energy(row):
        normal_force = dot(vector(row, "f", 2), unit(centre_line(row)))  # N
        return (0.5 * MASS_A * dot(vector(row, "v", 1), vector(row, "v", 1)) +
                0.5 * MASS_B * dot(vector(row, "v", 2), vector(row, "v", 2)) +
                0.5 * inertia_a * dot(vector(row, "w", 1), vector(row, "w", 1)) +
                0.5 * inertia_b * dot(vector(row, "w", 2), vector(row, "w", 2)) +
                0.5 * normal_force ** 2 / spring)

    energies = [energy(r) for r in rows]
    initial = 0.5 * reduced_mass * relative_speed ** 2  # J
    require_close(energies[0], initial, 1e-3, "energy of the first sample (J)")
    spread = (max(energies) - min(energies)) / initial
    # Secular drift: least-squares slope over the run, relative to the energy.
    mean_t = sum(times) / len(times)
    mean_e = sum(energies) / len(energies)
    slope = (sum((t - mean_t) * (e - mean_e) for t, e in zip(times, energies)) /
             sum((t - mean_t) ** 2 for t in times))
    drift = slope * (times[-1] - times[0]) / initial
    decktest.require(spread < 1e-6, "energy conserved over %d steps: max-min %.3g relative "
                     "(drift %.3g)" % (steps, spread, drift))


def check_no_reform():
    speed = 0.1  # m/s
    overlap = 1e-5  # m, final overlap of the pushed-back spheres
    print_every = 10
    rest_steps = 1000
    step_length = speed * PARAMETERS["dt"]  # m
    pull = 2 * PARAMETERS["skin"]  # m: the pair leaves the neighbour list and its history
    push = pull + DISTANCE_0 - RADIUS_A - RADIUS_B + overlap  # m
    rows, log = run("two_sphere_no_reform.in", speed=speed, printEvery=print_every,
                    pullSteps=int(round(pull / step_length)), pushSteps=int(round(push / step_length)),
                    restSteps=rest_steps)
    index, _ = break_index(rows, log, "tension")
    after = rows[index:]
    largest_gap = max(length(centre_line(r)) for r in after) - RADIUS_A - RADIUS_B
    decktest.require(largest_gap > 1.9 * PARAMETERS["skin"], "spheres separated by %.3g m" % largest_gap)
    overlaps = [RADIUS_A + RADIUS_B - length(centre_line(r)) for r in after]
    require_no_load([r for r, o in zip(after, overlaps) if o <= 0], "while apart after the break")
    decktest.require(all(o > 0 for o in overlaps[-rest_steps // print_every:]),
                     "in contact through the last run, which the bonding fix sets up again")
    require_close(overlaps[-1], overlap, 1e-3, "final overlap (m)")
    kn = PARAMETERS["contactKn"]  # N/m
    normal_error = tangential = torque = 0.0
    for row, o in zip(after, overlaps):
        if o > 0:
            normal = unit(centre_line(row))
            force = vector(row, "f", 2)
            normal_force = dot(force, normal)
            normal_error = max(normal_error, abs(normal_force / (kn * o) - 1))
            tangential = max(tangential, length(minus(force, scaled(normal, normal_force))))
            torque = max(torque, length(vector(row, "tq", 2)))
    decktest.require(normal_error < 1e-6 and tangential == 0 and torque == 0,
                     "in contact only the contact force kn*overlap acts on B (relative error %.3g, "
                     "tangential %g N, torque %g N m)" % (normal_error, tangential, torque))


def check_moments_off():
    for mode, setting in (("bending", "bending"), ("twist", "twisting")):
        steps = int(2 * BREAK_STEP)
        variables = rotation_variables(mode, steps)
        variables[setting] = "off"
        rows, log = run("two_sphere_rotate.in", **variables)
        decktest.require(not log and all(r["intact"] == 1 and r["broken"] == 0 for r in rows),
                         "%s off: no break at twice the %s break rotation" % (setting, mode))
        closed = MODES[mode][0]
        torque = max(length(vector(r, "tq", 2)) for r in rows)
        force = max(length(vector(r, "f", 2)) for r in rows)
        decktest.require(torque < 1e-9 * closed and force < 1e-9 * TAU * BOND_AREA,
                         "%s off: no moment (%g N m) and no force (%g N) on B" % (setting, torque, force))


SUBTESTS = {
    "tension": lambda: check_break("tension"),
    "shear": lambda: check_break("shear"),
    "bending": lambda: check_break("bending"),
    "twist": lambda: check_break("twist"),
    "oscillation": check_oscillation,
    "no_reform": check_no_reform,
    "moments_off": check_moments_off,
    "periodic_image": check_periodic_image,
}
SUBTESTS.update({"periodic_" + mode: (lambda mode=mode: check_periodic_break(mode)) for mode in MODES})

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_two_sphere.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
