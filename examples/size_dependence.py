#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""What carries the draught's growth as the particles shrink (examples/ACCURACY.md,
"What carries the size dependence"). The soil is the committed calibration's at the
decks' size (K_n* of the soil's calibrated.in), carried to other sizes as the accuracy
study carries it (K_n ∝ d, bond stiffness per area ∝ 1/d, strengths in Pa), so that
only the particle size changes along the size curve. Each experiment changes one
candidate at one size and holds the rest (examples/README.md, "What carries the size
dependence"):

  (a) the bond network: the bonding gap moved at the decks' size, and a gap rule that
      gives the finest size the decks' size's bonds per particle;
  (b) the blade contact: at the decks' size, the finest size's blade contact spring, and
      the blade plate as thick in particle diameters as it is at the finest size;
  (c) the cut measured in particles: the coarsest size in a scene twice as large in
      every length, gravity halved and every input time doubled, which is, particle for
      particle, the cut of particles half that size (its forces four times theirs).

    python3 examples/size_dependence.py --soil coarse|fine|both [--quick] [--seeds 2]
        [--jobs 2] [--ranks 1] [--output-dir DIR | --publish]

Runs are cached with the calibration's (calibration/runs), so a second call only
rewrites the files. Writes accuracy/size_dependence.csv, accuracy/<soil>_size_dependence.png
and the section of ACCURACY.md into --output-dir (default
examples/output/accuracy_report); --publish writes them into examples/."""
import argparse
import collections
import csv
import json
import math
import os
import re
import statistics
import sys
import time

EXAMPLES_DIR = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(EXAMPLES_DIR), "calibration"))
import accuracy_cost  # noqa: E402  (sizes and their stiffness scaling, the report's sections)
import calibrated_presets  # noqa: E402  (the inputs of a size, the UEE of a case)
import draught_stage  # noqa: E402  (calibration/draught_stage.py: the cached runs)
import run_tillage  # noqa: E402
import soil_tools  # noqa: E402
from calibrated_presets import nan_zero, number  # noqa: E402

SECTION = accuracy_cost.SIZE_DEPENDENCE_SECTION
# d over the base size (the decks' 18 mm; the reduced scene's 20 mm): the size curve, the
# sizes whose cut is doubled (each against the size half theirs) and the finest size the
# candidates are judged at.
PLANS = {False: {"sizes": (1.5, 4.0 / 3.0, 1.0, 0.75, 2.0 / 3.0), "deep": (1.5, 4.0 / 3.0), "finest": 2.0 / 3.0},
         True: {"sizes": (1.0, 0.8), "deep": (2.0,), "finest": 0.8}}
GAP_STEP = 0.02  # the bonding gap moved by this either side of the deck's (-)
# The doubled cut: every length of the scene x 2, times x 2 and accelerations / 2, so that
# with v unchanged every dimensionless group but D/d stays (examples/README.md).
LENGTHS = ("binLength", "binWidth", "binSoilDepth", "bladeWidth", "bladeDepth", "bladeThickness",
           "bladeClearance", "bladeStartGap", "cutLength", "steadyStartDistance")
TIMES = ("settleCheckTime", "settleMaxTime", "activeZoneRestTime", "outputInterval")
ACCELERATIONS = ("gravity", "activeZoneRestAcceleration")
SCALE = 2.0
NEED = ("vertical_mean_N", "particles")
# A row of the readings table; `label` names a share in the PNG (None: not a share).
Reading = collections.namedtuple("Reading", "candidate text value error unit label")
CALIBRATED_LINE = re.compile(r"^variable calibratedBallNormalStiffness_default index (\S+)$")
CSV_FIELDS = ["soil", "experiment", "case", "diameter_m", "ball_normal_stiffness_N_m", "inputs", "seeds", "draught_N", "draught_se_N", "uee_N",
              "vertical_N", "face_friction", "core_solid_fraction", "bonds_per_particle", "bonds_per_area_d2",
              "wall_s"]


def calibrated_stiffness(soil):
    """K_n* (N/m) of the default preset, at the decks' size, from the soil's calibrated.in."""
    path = run_tillage.soil_file(soil, "calibrated.in")
    with open(path) as handle:
        found = [CALIBRATED_LINE.match(line.strip()) for line in handle]
    values = [float(m.group(1)) for m in found if m]
    if not values:
        raise soil_tools.SoilError("%s has no calibratedBallNormalStiffness_default: calibrate the soil first "
                                   "(calibration/calibrate.py --soil %s --publish)" % (path, soil))
    return values[-1]


def inputs_of(soil, options, variables):
    """{name: value} the deck runs with for the names of the doubled cut."""
    given, classes = run_tillage.case_inputs(soil, variables, options.ranks, options.quick)
    return {name: float(run_tillage.effective_value(classes, given, name))
            for name in LENGTHS + TIMES + ACCELERATIONS + ("bondGap", "bladeRakeAngle")}


def plan(soil, options, stiffness):
    """[(experiment, case, ratio, variables, K_n)] in run order: the size curve, then the
    candidates, the gap rule last (it needs the gap runs' bonds)."""
    sizes, d0 = PLANS[options.quick], accuracy_cost.base_diameter(options.quick)
    base = {r: calibrated_presets.size_variables(soil, r, options.quick) for r in sizes["sizes"] + sizes["deep"]}
    points = [("size", "d = %.4g mm" % (1e3 * r * d0), r, base[r], stiffness * r) for r in sizes["sizes"]]
    deck = inputs_of(soil, options, base[1.0])
    finest = sizes["finest"]
    for gap in (deck["bondGap"] - GAP_STEP, deck["bondGap"] + GAP_STEP):
        points.append(("bond network", "bondGap %.3g" % gap, 1.0, dict(base[1.0], bondGap="%.3g" % gap), stiffness))
    # The blade spring in series with the ball's, K_n K_b / (K_n + K_b): the finest size's
    # contact, K_n* r_f / 2, at the decks' size needs K_b = K_n* r_f / (2 - r_f).
    points.append(("blade contact", "blade contact spring of d = %.4g mm" % (1e3 * finest * d0), 1.0,
                   dict(base[1.0], bladeNormalStiffness="%.6g" % (stiffness * finest / (2.0 - finest))), stiffness))
    points.append(("blade contact", "blade plate %.3g diameters thick, as at the finest size" % (
        deck["bladeThickness"] / (finest * d0)), 1.0,
        dict(base[1.0], bladeThickness="%.6g" % (deck["bladeThickness"] / finest)), stiffness))
    for deep in sizes["deep"]:
        scaled = inputs_of(soil, options, base[deep])
        doubled = dict(base[deep])
        for names, factor in ((LENGTHS, SCALE), (TIMES, SCALE), (ACCELERATIONS, 1.0 / SCALE)):
            doubled.update({name: "%.6g" % (scaled[name] * factor) for name in names})
        points.append(("cut in particles", "cut x %g, d = %.4g mm" % (SCALE, 1e3 * deep * d0), deep, doubled,
                       stiffness * deep))
    return points, deck


def size_rows(rows):
    """{d / d_0: row} of the size curve."""
    return {r["ratio"]: r for r in rows if r["experiment"] == "size"}


def gap_runs(rows):
    """The two gap runs at the decks' size, the narrower gap first."""
    low, high = sorted((r for r in rows if r["experiment"] == "bond network" and r["ratio"] == 1.0),
                       key=lambda r: float(r["variables"]["bondGap"]))
    return low, high


def gap_rule(soil, options, stiffness, deck, rows):
    """The finest size's point whose gap gives it the decks' size's bonds per particle,
    from the gap runs' slope dZ_b/dG (G in diameters, so the same at every size)."""
    finest = PLANS[options.quick]["finest"]
    low, high = gap_runs(rows)
    slope = (high["bonds_per_particle"] - low["bonds_per_particle"]) / (2 * GAP_STEP)
    size = size_rows(rows)
    deck_size, finest_size = size[1.0], size[finest]
    if not slope > 0:
        raise soil_tools.SoilError("%s soil: the bonding gap did not add bonds (%.4g to %.4g per particle)"
                                   % (soil, low["bonds_per_particle"], high["bonds_per_particle"]))
    gap = deck["bondGap"] + (deck_size["bonds_per_particle"] - finest_size["bonds_per_particle"]) / slope
    if not gap > 0:
        raise soil_tools.SoilError("%s soil: the gap rule asks for bondGap %.3g" % (soil, gap))
    variables = dict(calibrated_presets.size_variables(soil, finest, options.quick), bondGap="%.3g" % gap)
    return ("bond network", "bondGap %.3g at the finest size (the rule)" % gap, finest, variables, stiffness * finest)


def face_friction(draught, vertical, rake):
    """T/N on the blade face, from the draught H and the downward vertical force V: with the
    face's normal force N and the friction T up the face, H = N sin a + T cos a and
    V = N cos a - T sin a (the tip and the back neglected)."""
    a = math.radians(rake)
    normal = draught * math.sin(a) + vertical * math.cos(a)
    return (draught * math.cos(a) - vertical * math.sin(a)) / normal if normal > 0 else None


def measure(soil, options, point):
    """The point's means over its seeds: draught, its standard error, the UEE, the vertical
    force, the face friction, the bins' structure and the wall time of a run."""
    experiment, case, ratio, variables, stiffness = point
    runs = draught_stage.DraughtRuns(soil, options, variables)
    points = [(stiffness, seed) for seed in draught_stage.seeds(options.seeds)]
    print("%s soil, %s: %s" % (soil, experiment, case), flush=True)
    runs.evaluate(points, NEED)
    records = [runs.results[p] for p in points]
    structure = [record_structure(runs, p, r) for p, r in zip(points, records)]
    draught, se = calibrated_presets.mean_and_error([r["draught_mean_N"] for r in records])
    vertical = statistics.mean(r["vertical_mean_N"] for r in records)
    packing, bonds = (statistics.mean(s[k] for s in structure) for k in (0, 1))
    rake = inputs_of(soil, options, variables)["bladeRakeAngle"]
    study = calibrated_presets.SizeStudy(soil, ratio, options)  # its diameter and UEE
    if experiment == "cut in particles":
        # soil-uee has g = 9.81 m/s^2 built in; the UEE of lengths x 2 at g / 2 is, term by
        # term (gamma g D^2 w, c D w, gamma v^2 D w), SCALE^2 times that of the undoubled cut.
        uee = SCALE ** 2 * study.uee(calibrated_presets.size_variables(soil, ratio, options.quick))
    else:
        uee = study.uee(variables)
    return {"soil": soil, "experiment": experiment, "case": case, "ratio": ratio, "variables": variables,
            "diameter": study.diameter,
            "stiffness": stiffness, "seeds": len(records), "draught": draught, "se": se, "vertical": vertical,
            "uee": uee,
            "face_friction": face_friction(draught, vertical, rake), "core_packing": packing,
            "bonds_per_particle": bonds, "bonds_per_area": calibrated_presets.bonds_per_area(packing, bonds),
            "wall_s": statistics.mean(r["wall_time_s"] for r in records)}


def record_structure(runs, point, record):
    """(core solid fraction, bonds per particle) of a run's bin: the record's, else read
    from the bin its cut started from (records of studies that did not keep them)."""
    if record.get("core_packing") is not None and record.get("bonds_per_particle") is not None:
        return record["core_packing"], record["bonds_per_particle"]
    with open(os.path.join(runs.run_dir(point), "result.json")) as handle:
        bin_dir = json.load(handle)["bin_dir"]
    found = draught_stage.bin_structure(bin_dir)
    if None in found:
        raise soil_tools.SoilError("%s: the bin's solid fraction or bond count is not recorded" % bin_dir)
    return found


def ratio_error(top, top_se, bottom, bottom_se):
    """top / bottom and its first-order standard error; None where bottom is 0."""
    if bottom == 0:
        return None, None
    value = top / bottom
    return value, math.hypot(top_se, value * bottom_se) / abs(bottom)


def readings(rows, quick):
    """Each candidate's share of the size change from the decks' size to the finest (or,
    for the doubled cut, from its size to half of it), with its standard error."""
    sizes = PLANS[quick]
    size = size_rows(rows)
    deck, finest = size[1.0], size[sizes["finest"]]
    change, change_se = finest["draught"] - deck["draught"], math.hypot(finest["se"], deck["se"])
    out = [Reading("size change", "d from %.4g to %.4g mm" % (1e3 * deck["diameter"], 1e3 * finest["diameter"]),
                   100 * change / deck["draught"], 100 * change_se / deck["draught"], "% of the decks' size's draught",
                   None)]
    low, high = gap_runs(rows)
    slope = math.log(high["draught"] / low["draught"]) / math.log(high["bonds_per_area"] / low["bonds_per_area"])
    slope_se = math.hypot(high["se"] / high["draught"], low["se"] / low["draught"]) / \
        math.log(high["bonds_per_area"] / low["bonds_per_area"])
    drift = math.log(finest["bonds_per_area"] / deck["bonds_per_area"])
    share, share_se = ratio_error(slope * drift, slope_se * abs(drift), math.log(finest["draught"] / deck["draught"]),
                                  change_se / finest["draught"])
    out.append(Reading("bond network", "d ln F / d ln (bonds per area) = %.3f ± %.3f over the gap runs; the bonds per area "
                "x d^2 drift by %+.1f %% from the decks' size to the finest" % (slope, slope_se, 100 * drift),
                share, share_se, "share of the size change it predicts", "bond network: gap slope x drift (predicts)"))
    rule = next(r for r in rows if r["experiment"] == "bond network" and r["ratio"] == sizes["finest"])
    share, share_se = ratio_error(finest["draught"] - rule["draught"], math.hypot(finest["se"], rule["se"]),
                                  change, change_se)
    out.append(Reading("bond network", "the gap rule at the finest size: %.4g bonds per particle (the decks' size %.4g), "
                "draught %.1f ± %.1f N" % (rule["bonds_per_particle"], deck["bonds_per_particle"], rule["draught"],
                                           rule["se"]),
                share, share_se, "share of the size change it removes",
                "bond network: gap rule at %.4g mm (removes)" % (1e3 * rule["diameter"])))
    for r in (r for r in rows if r["experiment"] == "blade contact"):
        share, share_se = ratio_error(r["draught"] - deck["draught"], math.hypot(r["se"], deck["se"]), change,
                                      change_se)
        # The thicker plate is also a blunter blade in metres: what it adds bounds the share.
        plate = "bladeThickness" in r["variables"]
        out.append(Reading("blade contact", "%s: draught %.1f ± %.1f N" % (r["case"], r["draught"], r["se"]), share,
                    share_se, "share of the size change it reproduces" + (
                        ", at most (the plate is thicker in metres too)" if plate else ""),
                    "blade plate in diameters (at most)" if plate else "blade contact spring (reproduces)"))
    for deep in (r for r in rows if r["experiment"] == "cut in particles"):
        out += doubled_cut_readings(deep, size.get(deep["ratio"] / SCALE), size.get(deep["ratio"]))
    return out


def doubled_cut_readings(deep, half, own):
    """The doubled cut per SCALE^2 against the cut of particles half its size (the
    similarity), and the share of the size change from its own size to that one which it
    reproduces with its own particles."""
    out = []
    per_area = deep["draught"] / SCALE ** 2, deep["se"] / SCALE ** 2
    if half is None:
        return out
    out.append(Reading("cut in particles", "the doubled cut at d = %.4g mm / %g against the cut at d = %.4g mm: "
                "%.1f ± %.1f N and %.1f ± %.1f N" % (1e3 * deep["diameter"], SCALE ** 2, 1e3 * half["diameter"],
                                                      per_area[0], per_area[1], half["draught"], half["se"]),
                100 * (per_area[0] - half["draught"]) / half["draught"],
                100 * math.hypot(per_area[1], half["se"]) / half["draught"], "% difference", None))
    if own is not None:
        share, share_se = ratio_error(per_area[0] - own["draught"], math.hypot(per_area[1], own["se"]),
                                      half["draught"] - own["draught"], math.hypot(half["se"], own["se"]))
        out.append(Reading("cut in particles", "the same %.4g mm particles, the cut doubled: the size change from %.4g to "
                    "%.4g mm" % (1e3 * deep["diameter"], 1e3 * own["diameter"], 1e3 * half["diameter"]),
                    share, share_se, "share of the size change it reproduces",
                    "cut in particles: %.4g mm cut doubled (reproduces)" % (1e3 * deep["diameter"])))
    return out


def run_soil(soil, options):
    stiffness = calibrated_stiffness(soil)
    points, deck = plan(soil, options, stiffness)
    measured = {}
    for point in points:
        measured[point[:2]] = measure(soil, options, point)
    rule = gap_rule(soil, options, stiffness, deck, list(measured.values()))
    measured[rule[:2]] = measure(soil, options, rule)
    rows = list(measured.values())
    return {"stiffness": stiffness, "rows": rows, "readings": readings(rows, options.quick)}


def write_csv(path, results):
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for study in results.values():
            for r in study["rows"]:
                writer.writerow({
                    "soil": r["soil"], "experiment": r["experiment"], "case": r["case"],
                    "diameter_m": number(r["diameter"]), "seeds": r["seeds"],
                    "ball_normal_stiffness_N_m": number(r["stiffness"]),
                    "inputs": " ".join("%s=%s" % item for item in sorted(r["variables"].items())),
                    "draught_N": number(r["draught"]), "draught_se_N": number(r["se"]), "uee_N": number(r["uee"]),
                    "vertical_N": number(r["vertical"]), "face_friction": number(r["face_friction"]),
                    "core_solid_fraction": number(r["core_packing"]), "bonds_per_particle": number(r["bonds_per_particle"]),
                    "bonds_per_area_d2": number(r["bonds_per_area"]), "wall_s": number(r["wall_s"], 4)})


def plot(soil, study, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shares = [r for r in study["readings"] if r.label]
    figure, axes = plt.subplots(figsize=(9.0, 0.55 * len(shares) + 1.8))
    labels = [r.label for r in shares]
    axes.errorbar([r.value for r in shares], range(len(shares)), xerr=[2 * (r.error or 0) for r in shares], fmt="o",
                  color="tab:blue", capsize=3)
    axes.axvline(0, color="grey", linewidth=1)
    axes.axvline(1, color="grey", linestyle=":", linewidth=1)
    axes.set_yticks(range(len(shares)))
    axes.set_yticklabels(labels, fontsize=8)
    axes.invert_yaxis()
    axes.set_xlabel("share of the draught's size change (1: all of it; bars: 2 standard errors)", fontsize=9)
    axes.set_title("%s soil: what carries the size dependence" % soil, fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def section_lines(results, options):
    lines = [SECTION, "",
             "`%s` (%s; %d seeds a point, %d job(s) of %d rank(s) side by side). The soil is the committed "
             "calibration's at the decks' size (K_n* of `calibrated.in`), carried to the other sizes as the "
             "fixed-parameter study carries it (K_n ∝ d, bond stiffness per area ∝ 1/d, strengths in Pa), so that "
             "only the particle size changes along the size curve; each experiment changes one candidate and "
             "holds the rest (examples/README.md, \"What carries the size dependence\"). ± is the standard "
             "error over the seeds." % (soil_tools.repository_command(__file__, options.argv),
                                        time.strftime("%Y-%m-%d"), options.seeds, options.jobs, options.ranks), ""]
    for soil, study in results.items():
        lines += ["### %s soil" % soil.capitalize(), "",
                  "K_n* = %.7g N/m at the decks' size." % study["stiffness"], "",
                  "| experiment | case | d (mm) | draught (N) | UEE (N) | vertical (N) | face friction T/N | "
                  "solid fraction | bonds per particle | bonds per area x d^2 | run (s) |",
                  "|" + "---|" * 11]
        for r in study["rows"]:
            lines.append("| %s | %s | %.1f | %.1f ± %.1f | %s | %.1f | %s | %.4f | %.3f | %.3f | %.0f |" % (
                r["experiment"], r["case"], 1e3 * r["diameter"], r["draught"], nan_zero(r["se"]),
                number(r["uee"], 4) or "–", r["vertical"], number(r["face_friction"], 3) or "–", r["core_packing"],
                r["bonds_per_particle"], r["bonds_per_area"], r["wall_s"]))
        lines += ["", "| candidate | reading | value | ± | of |", "|---|---|---|---|---|"]
        for r in study["readings"]:
            lines.append("| %s | %s | %s | %s | %s |" % (r.candidate, r.text, number(r.value, 3) or "–",
                                                       number(r.error, 2) or "–", r.unit))
        lines += ["", "![shares](accuracy/%s_size_dependence.png)" % soil, ""]
    return lines


def main(argv=None):
    parser = soil_tools.ArgumentParser(description=__doc__.split("\n\n")[0],
                                       formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--soil", required=True, choices=accuracy_cost.SOILS + ("both",))
    parser.add_argument("--quick", action="store_true",
                        help="the reduced scene at 20 and 16 mm (the test of the pipeline)")
    calibrated_presets.add_study_options(parser)
    options = parser.parse_args(argv)
    folder = calibrated_presets.study_options(options, argv)
    results = {}
    for soil in (accuracy_cost.SOILS if options.soil == "both" else (options.soil,)):
        results[soil] = run_soil(soil, options)
        plot(soil, results[soil], os.path.join(folder, "%s_size_dependence.png" % soil))
    write_csv(os.path.join(folder, "size_dependence.csv"), results)
    accuracy_cost.replace_section(os.path.join(options.output_dir, "ACCURACY.md"), SECTION,
                                  section_lines(results, options))
    print("wrote %s and %s" % (os.path.join(options.output_dir, "ACCURACY.md"), folder))
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("size_dependence.py", main))
