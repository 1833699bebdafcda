# SPDX-License-Identifier: GPL-2.0-or-later
"""Tools and rigs in the reduced tillage scene (examples/run_tillage.py
--reduced, coarse soil, 2 MPI ranks, a fresh bin cache):
  - a tool this test writes itself, a binary STL in millimetres with its own
    origin far from the scene's (a leaning knife tine 40 mm wide and 250 mm
    tall, not from the library), --tool-units mm --depth 0.08: its placed mesh
    has its lowest point 0.08 m below the surface, its foremost point at
    -bladeStartGap and its middle on the centre line; pulled: no particle
    lost, no force before it reaches the soil, a positive steady draught; its
    columns in tillage.csv and its summary line; its own means equal the deck's
    total; its moment about its lowest point within the tool's lever arms
    (|M_y| <= D |F_x| + L_x |F_z|); the furrow measured;
  - a rig of two library chisel tines symmetric about the centre line
    (y = -0.1 and 0.1 m): each its columns and summary line, their sum the
    deck's total, and their two steady draughts within RIG_BOUND of their mean
    (the seed spread, below).
Tools from the environment: SOIL_LAUNCHER, SOIL_BLADE, SOIL_UEE, SOIL_TOOL."""
import math
import os
import tempfile

import decktest
import check_tillage_reduced as reduced
from check_tool_input import box_tine
import run_tillage  # noqa: F401  (examples/ on the path through decktest)
import tool_stl

# One chisel tine's steady draught on the reduced scene spreads over insertion seeds
# (particleSeed 15485863, 15485867, 15485917, 15485927; the rig below, 8 draughts) with a
# sample std of SEED_SPREAD of its mean (examples/README.md, "Tools and rigs"). The two tools
# of one rig are two such draughts: their difference has a std of sqrt(2) x SEED_SPREAD, half of
# it (each one from their mean) sqrt(2)/2 x: three of those.
SEED_SPREAD = 0.03
RIG_BOUND = 3 * math.sqrt(2) / 2 * SEED_SPREAD
DEPTH = 0.08
SURFACE = float(reduced.REDUCED["binSoilDepth"])
START_GAP = 0.01  # bladeStartGap, the deck's default (m)


def check_tool_columns(result, screen, count):
    series = run_tillage.read_series(result["series_csv"])
    columns = ["tool%d_%s" % (k, c) for k in range(1, count + 1) for c, _ in run_tillage.tool_scene.TOOL_COLUMNS]
    decktest.require(all(c in series for c in columns) and
                     all(("tool %d: draught" % k) in screen for k in range(1, count + 1)),
                     "tillage.csv has the %d tool columns, the summary a 'tool N: draught' line per tool" % len(columns))
    total = sum(t["draught_mean_N"] for t in result["tools"])
    decktest.require(abs(total - result["draught_mean_N"]) <= 1e-6 * abs(result["draught_mean_N"]) and
                     all(t["steady_samples"] == result["steady_samples"] for t in result["tools"]),
                     "the tools' steady draughts add up to the deck's total %.2f N over its %d samples"
                     % (result["draught_mean_N"], result["steady_samples"]))
    return series


def check_file_tool(workdir, cache):
    stl = os.path.join(workdir, "knife_tine_mm.stl")
    tool_stl.write_binary(stl, box_tine(1.0, (1000.0, 500.0, 300.0)), b"knife tine, mm, by check_tillage_tools.py")
    out = os.path.join(workdir, "file")
    result, screen = reduced.run_case(out, cache, "--tool", stl, "--tool-units", "mm", "--depth", str(DEPTH))
    placed = tool_stl.read_stl(os.path.join(out, "tool_1.stl"))
    lo, hi = tool_stl.extent(placed)
    decktest.require(abs(lo[2] - (SURFACE - DEPTH)) < 1e-9 and abs(hi[0] + START_GAP) < 1e-9 and
                     abs(lo[1] + hi[1]) < 1e-9 and abs(hi[1] - lo[1] - 0.04) < 1e-9 and abs(hi[2] - lo[2] - 0.25) < 1e-9,
                     "the mm tine placed: lowest point z %.6f m (surface %.2f - %.2f), front x %.6f m, "
                     "y %.4f to %.4f m, 0.25 m tall" % (lo[2], SURFACE, DEPTH, hi[0], lo[1], hi[1]))
    series = check_tool_columns(result, screen, 1)
    tool = result["tools"][0]
    decktest.require(result["particles_at_end"] == result["particles"],
                     "no particle lost: %d at the start and at the end" % result["particles"])
    x, draught = series["blade_x_m"], series["tool1_draught_N"]
    before = [abs(f) for xi, f in zip(x, draught) if xi < 0.0]
    mean, std = tool["draught_mean_N"], tool["draught_std_N"]
    decktest.require(before and max(before) < 0.01 * mean and mean > 2 * std,
                     "no force before the tine reaches the soil (max %.3g N); steady draught %.1f N (std %.1f N)"
                     % (max(before), mean, std))
    ref = tool["reference_point_m"]
    length = hi[0] - lo[0]
    lever = DEPTH * abs(tool["draught_mean_N"]) + length * abs(tool["vertical_mean_N"])
    decktest.require(abs(ref[2] - (SURFACE - DEPTH)) < 1e-9 and abs(ref[1]) < 1e-9 and
                     0 < -tool["moment_y_mean_Nm"] <= lever,
                     "moment about the lowest point (%.3f, %.3f, %.3f) m: M_y %.2f N m, against the draught's "
                     "turning sense and within D |F_x| + L_x |F_z| = %.2f N m" % (tuple(ref) + (tool["moment_y_mean_Nm"], lever)))
    response = result["soil_response"]
    decktest.require("furrow_width_m" in response and response["furrow_width_m"] >= 0.04 and
                     "furrow width" in screen and os.path.exists(result["furrow_section_png"]),
                     "the furrow behind the tine measured: %.3f m wide, %.3f m deep"
                     % (response.get("furrow_width_m", float("nan")), response.get("furrow_depth_m", float("nan"))))


def check_rig(workdir, cache):
    rig = os.path.join(workdir, "two_tines.toml")
    with open(rig, "w") as handle:
        handle.write('[[tool]]\nshape = "chisel"\ny = -0.1\n\n[[tool]]\nshape = "chisel"\ny = 0.1\n')
    result, screen = reduced.run_case(os.path.join(workdir, "rig"), cache, "--rig", rig)
    check_tool_columns(result, screen, 2)
    first, second = (t["draught_mean_N"] for t in result["tools"])
    middle = 0.5 * (first + second)
    decktest.require("rig: draught" in screen and abs(first - second) / 2 <= RIG_BOUND * middle,
                     "the symmetric rig's tines draw %.1f N and %.1f N: each %.1f%% from their mean, within %.1f%%"
                     % (first, second, 50 * abs(first - second) / middle, 100 * RIG_BOUND))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-tillage-tools-")
    cache = os.path.join(workdir, "bins")
    check_file_tool(workdir, cache)
    check_rig(workdir, cache)
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
