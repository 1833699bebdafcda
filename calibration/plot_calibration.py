#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Draught vs ball normal stiffness with the UEE target, one panel per soil
(needs python3-matplotlib).
Usage: plot_calibration.py calibration_runs.csv out.png"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))
import soil_tools  # noqa: E402  (examples/soil_tools.py)

PAPER_STIFFNESS = {"coarse": 6.0e3, "fine": 2.0e4}  # N/m, Mak et al. (2012)


def main(runs_csv, output):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise soil_tools.SoilError("the calibration plot needs matplotlib: install python3-matplotlib")
    rows = soil_tools.read_csv(runs_csv)
    soils = sorted(set(r["soil"] for r in rows))
    if not soils:
        raise soil_tools.SoilError("%s holds no run to plot" % runs_csv, soil_tools.RUN_FAILURE)
    figure, axes = plt.subplots(1, len(soils), figsize=(5.5 * len(soils), 4.2), squeeze=False)
    for axis, soil in zip(axes[0], soils):
        mine = sorted((float(r["ballNormalStiffness_N_m"]), float(r["draught_mean_N"]),
                       float(r["draught_std_N"])) for r in rows if r["soil"] == soil)
        target = float(next(r["uee_target_N"] for r in rows if r["soil"] == soil))
        axis.errorbar([m[0] for m in mine], [m[1] for m in mine], yerr=[m[2] for m in mine],
                      marker="o", capsize=3, label="DEM steady draught (± std)")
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


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(soil_tools.run_main("plot_calibration.py", lambda _: main(*sys.argv[1:]) or 0))
