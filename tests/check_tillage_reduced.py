# SPDX-License-Identifier: GPL-2.0-or-later
"""The reduced tillage scene (examples/run_tillage.py --reduced, coarse soil,
2 MPI ranks, a fresh bin cache) runs end to end, and:
  - loses no particle;
  - the blade force is nil before the blade reaches the soil and rises after;
  - the steady draught is finite and positive;
  - every bond breaks within BREAK_REACH_DEPTHS working depths of the volume
    the blade swept;
  - its soil response: the furrow (mean over the stations) at least as wide
    as the blade and between half the working depth and D + 2 largest
    particles deep (the surface is read from particle tops); the disturbed cross-section positive,
    above half the blade's section w D (the soil in its path is lifted over
    it) and below the bin's W H; both rupture distances (surface rise, bond
    breaks) positive, finite and within BREAK_REACH_DEPTHS working depths; the CSVs and PNGs written, the
    summary lines printed;
  - a second case that changes only the blade speed reuses the cached bin.
Bad input (a negative working depth, an unknown variable, a non-number, an
unknown strength rule, a launcher that is not executable) fails with a message
naming the input and the driver's exit status (2 for the driver's own checks,
1 for the deck's), through the driver and through the deck itself; a cut
whose summary line is missing is a message, not a traceback. Tools as
examples/soil_tools.py finds them (CTest sets SOIL_LAUNCHER, SOIL_BLADE,
SOIL_UEE); the driver runs under this test's Python, which has matplotlib."""
import csv
import json
import math
import os
import sys
import tempfile

import decktest
from decktest import soil_tools

DRIVER = os.path.join(decktest.ROOT, "examples", "run_tillage.py")
import run_tillage  # noqa: E402  (its tables; the runs go through the command line)

# The failure zone of a blade reaches about one working depth ahead and aside
# (UEE crescent radius D(cot alpha + cot beta)); twice that is the stated limit.
BREAK_REACH_DEPTHS = 2.0
RANKS = 2
REDUCED = dict(run_tillage.REDUCED_VARIABLES)
DEPTH, WIDTH = float(REDUCED["bladeDepth"]), 0.1  # D of the reduced scene, the deck's default w (m)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def driver(output_dir, cache_dir, *extra, ranks=RANKS):
    """Runs run_tillage.py --soil coarse --reduced; returns (exit code, screen text)."""
    command = [sys.executable, DRIVER, "--soil", "coarse", "--reduced", "--ranks", str(ranks),
               "--blade", soil_tools.find_tool("blade"), "--uee", soil_tools.find_tool("uee"),
               "--output-dir", output_dir, "--cache-dir", cache_dir]
    if "--launcher" not in extra:
        command += ["--launcher", soil_tools.find_tool("launcher")]
    code, lines = soil_tools.run(command + list(extra), decktest.ROOT, timeout=600)
    return code, "\n".join(lines)


def run_case(output_dir, cache_dir, *extra):
    """The case's result.json and its screen text."""
    code, text = driver(output_dir, cache_dir, *extra)
    print(text[-1500:])
    if code != 0:
        raise decktest.DeckFailure("run_tillage.py %s failed (exit %d):\n%s" % (" ".join(extra), code, text[-3000:]))
    with open(os.path.join(output_dir, "result.json")) as handle:
        return json.load(handle), text


def swept_distance(point, box):
    """Distance of a point from an axis-aligned box ((lo, hi) per axis)."""
    return math.sqrt(sum(max(lo - p, 0.0, p - hi) ** 2 for p, (lo, hi) in zip(point, box)))


def starts_with(path, signature):
    with open(path, "rb") as handle:
        return handle.read(len(signature)) == signature


def check_soil_response(result, screen):
    depth, width = DEPTH, WIDTH
    largest = float(REDUCED["particleDiameter"]) * 1.2  # particleSizeSpread 0.2
    section = float(REDUCED["binWidth"]) * float(REDUCED["binSoilDepth"])
    tables = ("furrow_csv", "furrow_profile_csv", "disturbance_csv")
    pictures = ("furrow_section_png", "heave_map_png", "soil_layers_png")
    decktest.require(all(os.path.getsize(result[name]) > 0 for name in tables) and
                     all(starts_with(result[name], PNG_SIGNATURE) for name in pictures),
                     "soil response files written: %s"
                     % ", ".join(os.path.basename(result[name]) for name in tables + pictures))
    stations = [row for row in decktest.read_csv(result["furrow_csv"]) if row["station"] not in ("mean", "std")]
    widths = [float(row["furrow_width_m"]) for row in stations]
    depths = [float(row["furrow_depth_m"]) for row in stations]
    response = result["soil_response"]
    decktest.require(stations and response["furrow_width_m"] >= width and
                     0.5 * depth <= response["furrow_depth_m"] <= depth + 2 * largest,
                     "furrow %.3f m wide (blade %.2f m), %.3f m deep (D %.2f m), mean of %d stations: "
                     "widths %s m, depths %s m" % (response["furrow_width_m"], width, response["furrow_depth_m"],
                                                   depth, len(stations), widths, depths))
    area, rupture = response["disturbed_area_m2"], response["rupture_distance_m"]
    decktest.require(0.5 * width * depth <= area <= section,
                     "disturbed cross-section %.4f m^2, within [w D / 2 = %.4f, W H = %.4f] m^2"
                     % (area, 0.5 * width * depth, section))
    front = response["bond_failure_front_m"]
    decktest.require(all(math.isfinite(d) and 0 < d <= BREAK_REACH_DEPTHS * depth for d in (rupture, front)),
                     "rupture distance %.3f m (surface rise), %.3f m (bond breaks) ahead of the edge, in (0, %g D] "
                     "(UEE narrow %.3f m, wide %.3f m)" % (rupture, front, BREAK_REACH_DEPTHS,
                                                          response["uee_rupture_distance_narrow_m"],
                                                          response["uee_rupture_distance_wide_m"]))
    decktest.require(all(line in screen for line in ("furrow width", "disturbed area", "rupture distance    DEM")),
                     "the summary prints furrow width, disturbed area and rupture distance (DEM and UEE)")


BAD_INPUTS = (
    (["--var", "bladeDepth", "-0.1"], 2, "error: bladeDepth = -0.1 m is outside its valid range"),
    (["--var", "neighborSkinDiameters", "0"], 2, "neighborSkinDiameters = 0 is outside its valid range (> 0)"),
    (["--var", "bladeDepht", "0.1"], 2, "unknown deck variable 'bladeDepht'"),
    (["--var", "bladeRakeAngle", "steep"], 2, "--var bladeRakeAngle steep: a number is needed"),
    (["--var", "ballFrictionCoefficient", "rough"], 2, "--var ballFrictionCoefficient rough: a number is needed"),
    (["--var", "bondStrengthRule", "coulomb"], 2,
     "error: bondStrengthRule = coulomb is not a strength rule (valid: tension_cutoff, cohesion, mohr_coulomb)"),
    (["--launcher", run_tillage.soil_file("coarse")], 2,
     "error: --launcher %s is not an executable file" % run_tillage.soil_file("coarse")),
)


def check_bad_input(workdir):
    for extra, status, expected in BAD_INPUTS:
        code, text = driver(os.path.join(workdir, "bad"), os.path.join(workdir, "bad-bins"), *extra, ranks=1)
        decktest.require(code == status and expected in text and "Traceback" not in text,
                         "driver with %s fails with %r, exit %d (%d), no traceback"
                         % (" ".join(extra), expected, status, code))
    command = soil_tools.liggghts_command(
        soil_tools.find_tool("launcher"), os.path.join(decktest.ROOT, "examples", "coarse_soil", "soil.in"), 1,
        {"examplesDir": os.path.join(decktest.ROOT, "examples"), "bladeDepth": -0.1})
    _, lines = soil_tools.run(command, workdir, timeout=120)
    decktest.require(any(line.startswith("ERROR: bladeDepth = -0.1 m is outside its valid range") for line in lines),
                     "the deck run by hand with bladeDepth -0.1 stops with an ERROR naming bladeDepth")
    try:
        run_tillage.cut_summary(["bin: 10 particles"], "cut.log")
        missing = None
    except soil_tools.SoilError as failure:
        missing = failure
    decktest.require(missing is not None and str(missing) == "no 'steady draught:' line in cut.log"
                     and missing.exit_code == 1,
                     "a cut without its steady-draught line is the message %r, exit status 1" % str(missing))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-tillage-reduced-")
    check_bad_input(workdir)
    cache = os.path.join(workdir, "bins")
    result, screen = run_case(os.path.join(workdir, "case"), cache)
    series = run_tillage.read_series(result["series_csv"])

    decktest.require(result["particles_at_end"] == result["particles"] and
                     set(series["particles"]) == {float(result["particles"])},
                     "no particle lost: %d at the start, %d at the end" % (result["particles"],
                                                                        result["particles_at_end"]))
    mean, std = result["draught_mean_N"], result["draught_std_N"]
    decktest.require(math.isfinite(mean) and math.isfinite(std) and mean > 0 and mean > 2 * std,
                     "steady draught finite and positive: %.1f N (std %.1f N)" % (mean, std))
    x, draught = series["blade_x_m"], series["draught_N"]
    before = [f for xi, f in zip(x, draught) if xi < 0.0]
    entry = [f for xi, f in zip(x, draught) if 0.0 <= xi < 0.05]
    decktest.require(before and max(abs(f) for f in before) < 0.01 * mean,
                     "no force before the blade reaches the soil (max %.3g N)" % max(abs(f) for f in before))
    decktest.require(entry and sum(entry) / len(entry) < 0.5 * mean,
                     "the force rises after engagement: %.1f N over the first 0.05 m, %.1f N steady"
                     % (sum(entry) / len(entry), mean))

    v, depth, width = REDUCED, DEPTH, WIDTH
    surface, reach = float(v["binSoilDepth"]), BREAK_REACH_DEPTHS * depth
    # The blade's path: from behind the bin (its whole length leans back) to
    # the end of the cut, its width, from the tip depth to the face top.
    swept = ((-1.0, float(v["cutLength"])), (-0.5 * width, 0.5 * width), (surface - depth, surface + 0.05))
    with open(result["broken_bonds_csv"]) as handle:
        breaks = list(csv.DictReader(handle))
    distances = sorted(swept_distance((float(b["x_m"]), float(b["y_m"]), float(b["z_m"])), swept)
                       for b in breaks)
    decktest.require(len(breaks) > 100 and distances[-1] <= reach,
                     "%d bonds broke, all within %.2f m (%g D) of the swept blade volume: farthest %.3f m, "
                     "99th percentile %.3f m" % (len(breaks), reach, BREAK_REACH_DEPTHS, distances[-1],
                                                 distances[int(0.99 * (len(distances) - 1))]))

    check_soil_response(result, screen)

    faster, _ = run_case(os.path.join(workdir, "faster"), cache, "--var", "bladeSpeed", "1.5")
    bins = [name for name in os.listdir(cache) if os.path.isdir(os.path.join(cache, name))]
    decktest.require(faster["bin_dir"] == result["bin_dir"] and len(bins) == 1,
                     "a blade-only change (bladeSpeed 1.5 m/s) reuses the cached bin %s" % result["bin_dir"])
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
