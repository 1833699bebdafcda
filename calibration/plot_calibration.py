#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Draught vs ball normal stiffness with the UEE target, one panel per soil and a
line per round of the calibration; and (envelopes) the direct-shear envelopes of
the shear stage (needs python3-matplotlib).
Usage: plot_calibration.py calibration_runs.csv out.png"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))
import soil_tools  # noqa: E402  (examples/soil_tools.py)

PAPER_STIFFNESS = {"coarse": 6.0e3, "fine": 2.0e4}  # N/m, Mak et al. (2012)


def pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise soil_tools.SoilError("the calibration plot needs matplotlib: install python3-matplotlib")
    return plt


def seed_means(rows):
    """(K_n, mean draught over the seeds, their standard deviation; with one seed the
    steady window's) per K_n, in order of K_n."""
    groups = {}
    for r in rows:
        groups.setdefault(float(r["ballNormalStiffness_N_m"]), []).append(r)
    points = []
    for stiffness, members in sorted(groups.items()):
        draughts = [float(r["draught_mean_N"]) for r in members]
        mean = sum(draughts) / len(draughts)
        spread = (math.sqrt(sum((d - mean) ** 2 for d in draughts) / (len(draughts) - 1)) if len(draughts) > 1
                  else float(members[0]["draught_std_N"]))
        points.append((stiffness, mean, spread))
    return points


def main(runs_csv, output):
    plt = pyplot()
    rows = soil_tools.read_csv(runs_csv)
    soils = sorted(set(r["soil"] for r in rows))
    if not soils:
        raise soil_tools.SoilError("%s holds no run to plot" % runs_csv, soil_tools.RUN_FAILURE)
    figure, axes = plt.subplots(1, len(soils), figsize=(5.5 * len(soils), 4.2), squeeze=False)
    for axis, soil in zip(axes[0], soils):
        target = float(next(r["uee_target_N"] for r in rows if r["soil"] == soil))
        for number in sorted(set(int(r["round"]) for r in rows if r["soil"] == soil)):
            mine = [r for r in rows if r["soil"] == soil and int(r["round"]) == number]
            points = seed_means(mine)
            shear = "".join(", %s %s" % (name, mine[0][column]) for name, column in (
                ("mu", "ballFrictionCoefficient"), ("mu_r", "rollingFrictionCoefficient"),
                ("scale", "bondStrengthScale")) if mine[0][column])
            axis.errorbar([m[0] for m in points], [m[1] for m in points], yerr=[m[2] for m in points],
                          marker="o", capsize=3, label="DEM draught (mean ± seed std), round %d%s" % (number, shear))
        axis.axhline(target, color="C3", linestyle="--", label="UEE target %.0f N" % target)
        axis.axvline(PAPER_STIFFNESS[soil], color="0.5", linestyle=":",
                     label="paper K_n %.0f N/m" % PAPER_STIFFNESS[soil])
        axis.set_xscale("log")
        axis.set_xlabel("ball normal stiffness K_n (N/m)")
        axis.set_ylabel("draught (N)")
        axis.set_title("%s soil" % soil)
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(output, dpi=120)
    plt.close(figure)


def envelope_points(record):
    return [(p["normal_Pa"] / 1e3, p["shear_Pa"] / 1e3) for p in record["peaks"]]


def envelopes(soils, output):
    """soils: (name, record before, record after) of ShearRuns; input line, DEM peaks
    and fitted line before and after the shear stage, a panel per soil."""
    plt = pyplot()
    figure, axes = plt.subplots(1, len(soils), figsize=(5.5 * len(soils), 4.2), squeeze=False)
    for axis, (soil, before, after) in zip(axes[0], soils):
        top = 1.15 * max(p[0] for record in (before, after) for p in envelope_points(record))
        c, phi = after["cohesion_Pa"]["input"] / 1e3, after["friction_angle_deg"]["input"]
        axis.plot([0, top], [c, c + top * math.tan(math.radians(phi))], "r--",
                  label="input: c %.2f kPa, phi %.1f deg" % (c, phi))
        for record, name, marker in ((before, "before", "o"), (after, "after", "s")):
            points = envelope_points(record)
            c, phi = record["cohesion_Pa"]["dem"] / 1e3, record["friction_angle_deg"]["dem"]
            dots, = axis.plot([p[0] for p in points], [p[1] for p in points], marker, linestyle="none")
            axis.plot([0, top], [c, c + top * math.tan(math.radians(phi))], color=dots.get_color(),
                      label="DEM %s: c %.2f kPa, phi %.1f deg" % (name, c, phi))
        axis.set_xlim(0, top)
        axis.set_ylim(bottom=0)
        axis.set_xlabel("normal stress at peak (kPa)")
        axis.set_ylabel("peak shear stress (kPa)")
        axis.set_title("%s soil: direct shear, before and after the shear stage" % soil)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(output, dpi=120)
    plt.close(figure)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(soil_tools.run_main("plot_calibration.py", lambda _: main(*sys.argv[1:]) or 0))
