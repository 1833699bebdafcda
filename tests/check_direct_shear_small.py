# SPDX-License-Identifier: GPL-2.0-or-later
"""The virtual direct-shear example end to end on its small sample (2 MPI
ranks, 2 specimens of different seeds, 3 normal stresses each): peak shear
stresses finite, positive and increasing with the normal stress in each
specimen; each specimen's c and phi the least-squares line through its own
peaks; the reported c and phi the mean over the specimens with the 95%
Student-t interval mean +- t(0.975, 1) s / sqrt(2), t(0.975, 1) = tan(0.475 pi);
the box size printed as 6.0 particle diameters with the warning below 10;
the CSV, PNG and table written, the table naming its density scaling; the
default density scaling by the soil's cohesion (4 up to 2 kPa, 2 up to 10 kPa,
1 above), a given one kept. Bad input (one specimen, an unknown strength
rule) and a launcher that prints nothing end with a one-line message, exit
2 and 1, no traceback. This checks the pipeline, not the soil: the small sample is
too coarse for that."""
import importlib.util
import math
import os
import sys
import tempfile

import decktest
from decktest import soil_tools

SCRIPT = os.path.join(decktest.ROOT, "examples", "direct_shear", "run_direct_shear.py")
OUTPUTS = ("direct_shear_peaks.csv", "direct_shear_envelope.csv", "direct_shear_specimens.csv",
           "direct_shear_curves.csv", "direct_shear.png", "direct_shear_table.txt")
SEEDS = (20120117, 20120118)  # the driver's --seed and --seed + 1
T_975_ONE_DOF = math.tan(0.475 * math.pi)  # Student's t with 1 degree of freedom is Cauchy's


def run_driver(out, *extra):
    command = [sys.executable, SCRIPT, "--scene", "small", "--ranks", "2", "--output-dir", out] + list(extra)
    if "--launcher" not in extra:
        command += ["--launcher", soil_tools.find_tool("launcher")]
    return soil_tools.run(command, decktest.ROOT, timeout=900)


def check_failures(out):
    for extra, status, expected in (
            (["--specimens", "1"], 2, "run_direct_shear.py: error: --specimens 1: at least 2 are needed"),
            (["--strength-rule", "coulomb"], 2, "run_direct_shear.py: error: bondStrengthRule = coulomb is "
                                                "not a strength rule (valid: tension_cutoff, cohesion, mohr_coulomb)"),
            (["--launcher", "/bin/true"], 1, "run_direct_shear.py: error: no 'time step' line in the screen "
                                             "output of prepare.in")):
        code, lines = run_driver(out, *extra)
        decktest.require(code == status and lines[-1].startswith(expected) and
                         not any("Traceback" in line for line in lines),
                         "%s: exit %d (%d), no traceback, the message %r" % (" ".join(extra), status, code, lines[-1]))


def check_default_scaling():
    """Without --density-scaling, F follows the soil's cohesion (README.md, "The default F
    follows the checks"); a given F stays."""
    sys.path.insert(0, os.path.dirname(SCRIPT))  # its shear_box.py beside it, as when it runs
    spec = importlib.util.spec_from_file_location("run_direct_shear", SCRIPT)
    driver = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(driver)
    for extra, factor in ((["--soil-cohesion", "2000"], 4.0), (["--soil-cohesion", "2000.5"], 2.0),
                          (["--soil-cohesion", "10000"], 2.0), (["--soil-cohesion", "10000.5"], 1.0),
                          (["--soil-cohesion", "10000", "--density-scaling", "3"], 3.0)):
        args = driver.parse_arguments(extra)
        decktest.require(args.density_scaling == factor and
                         ("given" if "--density-scaling" in extra else "the default") in args.density_scaling_origin,
                         "%s: density scaling %g (%s)" % (" ".join(extra), args.density_scaling,
                                                          args.density_scaling_origin))


def check_specimen_fits(peaks, specimens):
    for row in specimens:
        seed = row["specimen_seed"]
        points = [(float(p["normal_stress_at_peak_Pa"]), float(p["peak_shear_stress_Pa"]))
                  for p in peaks if p["specimen_seed"] == seed]
        taus = [tau for _, tau in sorted(points)]
        decktest.require(len(points) == 3 and all(math.isfinite(t) and t > 0 for t in taus) and
                         all(a < b for a, b in zip(taus, taus[1:])),
                         "specimen %s: 3 peaks, finite, positive, rising with the normal stress: %s Pa"
                         % (seed, ", ".join("%.0f" % t for t in taus)))
        n = len(points)
        ms, mt = sum(p[0] for p in points) / n, sum(p[1] for p in points) / n
        slope = sum((s - ms) * (t - mt) for s, t in points) / sum((s - ms) ** 2 for s, _ in points)
        c, phi = mt - slope * ms, math.degrees(math.atan(slope))
        decktest.require(abs(float(row["cohesion_Pa"]) - c) <= 1e-9 * max(1.0, abs(c)) and
                         abs(float(row["friction_angle_deg"]) - phi) <= 1e-9 * phi,
                         "specimen %s: c = %.1f Pa, phi = %.2f deg, the least-squares line through its peaks"
                         % (seed, c, phi))


def check_interval(envelope, specimens):
    for quantity, column in (("cohesion", "cohesion_Pa"), ("friction_angle", "friction_angle_deg")):
        a, b = (float(row[column]) for row in specimens)
        mean, half = 0.5 * (a + b), T_975_ONE_DOF * abs(a - b) / 2  # s / sqrt(2) = |a - b| / 2
        row = envelope[quantity]
        got = [float(row[k]) for k in ("dem", "ci95_low", "ci95_high")]
        scale = max(abs(mean), half, 1e-12)
        decktest.require(all(abs(g - e) <= 1e-6 * scale for g, e in zip(got, (mean, mean - half, mean + half))),
                         "%s: DEM %.4g in [%.4g, %.4g] = mean of %.4g and %.4g +- tan(0.475 pi) |difference| / 2"
                         % (quantity, got[0], got[1], got[2], a, b))


def test():
    out = tempfile.mkdtemp(prefix="soil-direct-shear-small-")
    check_default_scaling()
    check_failures(out)
    code, lines = run_driver(out)
    print("\n".join(lines[-40:]))
    decktest.require(code == 0, "run_direct_shear.py --scene small finished (rc %d)" % code)
    for name in OUTPUTS:
        path = os.path.join(out, name)
        decktest.require(os.path.isfile(path) and os.path.getsize(path) > 0, "%s written" % name)
    with open(os.path.join(out, "direct_shear.png"), "rb") as handle:
        decktest.require(handle.read(8) == b"\x89PNG\r\n\x1a\n", "direct_shear.png is a PNG")
    decktest.require(any(line.startswith("shear box 36 mm = 6.0 particle diameters across") for line in lines) and
                     any(line.startswith("WARNING: the shear box is only 6.0 particles across (fewer than 10)")
                         for line in lines),
                     "the box size is printed (36 mm / 6 mm = 6.0 diameters) with the warning below 10")

    peaks = decktest.read_csv(os.path.join(out, "direct_shear_peaks.csv"))
    specimens = decktest.read_csv(os.path.join(out, "direct_shear_specimens.csv"))
    decktest.require(tuple(int(row["specimen_seed"]) for row in specimens) == SEEDS,
                     "two specimens, seeds %s" % (SEEDS,))
    decktest.require(all(int(row["bonds_created"]) > 0 for row in peaks),
                     "bonds created in every run: %s" % [int(row["bonds_created"]) for row in peaks])
    check_specimen_fits(peaks, specimens)
    envelope = {row["quantity"]: row for row in decktest.read_csv(os.path.join(out, "direct_shear_envelope.csv"))}
    check_interval(envelope, specimens)
    with open(os.path.join(out, "direct_shear_table.txt")) as handle:
        decktest.require("density scaling 4 (the default for c <= 2 kPa, checked at c = 2 kPa;" in handle.read(),
                         "the table names the density scaling and why (the default of the 2 kPa soil)")
    decktest.require(abs(float(envelope["box_length_over_particle_diameter"]["dem"]) - 6.0) < 1e-9 and
                     int(envelope["specimens"]["dem"]) == 2,
                     "envelope file: 2 specimens, box 6.0 particle diameters across")
    decktest.cleanup(out)


if __name__ == "__main__":
    decktest.main(test)
