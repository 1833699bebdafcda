#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""What accuracy costs once calibrated (examples/ACCURACY.md, "Calibrated presets"):
at each particle size the ball normal stiffness K_n is calibrated against the UEE by
the paper's method (calibration/draught_stage.py), then the calibrated soil runs a
validation set it was not calibrated on: the vertical force, the furrow width and the
rupture distance of the calibrated cut, and the draught at rake 30 and 90 deg and at
depth 0.075 m. Every size's values are compared with the finest size's, with seed
error bars; the largest difference is the size's validation error, set against what
the size costs.

    python3 examples/calibrated_presets.py --soil coarse|fine|both [--budget-minutes M]
        [--quick] [--seeds 2] [--jobs 2] [--ranks 1] [--output-dir DIR | --publish]

(also `examples/accuracy_cost.py --calibrated ...`). Runs are cached with the
calibration's (calibration/runs), so a study stopped by its budget resumes where it
stopped, and a second call with every run cached only rewrites the files. Writes accuracy/calibrated_presets.csv, accuracy/<soil>_calibrated_error_vs_cost.png
and the section "Calibrated presets" of ACCURACY.md into --output-dir (default
examples/output/accuracy_report); --publish writes them into examples/."""
import argparse
import csv
import json
import math
import os
import statistics
import sys
import tempfile
import time

EXAMPLES_DIR = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(EXAMPLES_DIR), "calibration"))
import accuracy_cost  # noqa: E402  (examples/accuracy_cost.py: sizes and their stiffness scaling)
import draught_stage  # noqa: E402  (calibration/draught_stage.py: the K_n stage and its runs)
import run_tillage  # noqa: E402
import soil_response  # noqa: E402
import soil_tools  # noqa: E402

# d over the decks' 18 mm: 18, 27, 12, 10.3 and 9 mm. The decks' size first (its calibration is
# the committed one; the others start from its K_n*), the dearest last; the finest is the reference.
SIZE_RATIOS = (1.0, 1.5, 2.0 / 3.0, 4.0 / 7.0, 0.5)
QUICK_RATIOS = (1.0, 0.8)  # of the reduced scene's 20 mm
# The validation cases besides the calibrated cut: (label, deck input, value).
CASES = (("rake 30 deg", "bladeRakeAngle", "30"), ("rake 90 deg", "bladeRakeAngle", "90"),
         ("depth 0.075 m", "bladeDepth", "0.075"))
# The furrow measured again on one grid for every size (furrow_on_grid): fields of the
# records in memory, not of the cached records.
GRID_FURROW = "furrow_width_grid_m"
# (quantity, unit, case or None for the calibrated cut, record field)
QUANTITIES = (("vertical force", "N", None, "vertical_mean_N"),
              ("furrow width", "m", None, GRID_FURROW),
              ("rupture distance", "m", None, "rupture_distance_m")) + tuple(
    ("draught, " + label, "N", label, "draught_mean_N") for label, _, _ in CASES)
# The settled bin's structure at each size (not part of the validation error): what could
# carry the size dependence. (quantity, record field)
STRUCTURE = (("core solid fraction", "core_packing"), ("bonds per particle", "bonds_per_particle"))
SECTION = accuracy_cost.CALIBRATED_SECTION
STRUCTURE_COLUMNS = [name for name, _ in STRUCTURE] + ["bonds per area x d^2"]
# The rest of the calibrated cut's furrow on the same grid (not part of the validation error):
# what the furrow width's trend is made of. (quantity, unit, soil_response field or a pair
# of fields averaged: the ridges on either side)
SURFACE = (("furrow depth", "m", ("furrow_depth_m",)), ("furrow area", "m^2", ("furrow_area_m2",)),
           ("ridge height", "m", ("ridge_left_m", "ridge_right_m")),
           ("disturbed area", "m^2", ("disturbed_area_m2",)))
DEFAULT_OUTPUT = accuracy_cost.DEFAULT_OUTPUT
CSV_FIELDS = ["soil", "diameter_m", "size_ratio", "quantity", "unit", "mean", "standard_error", "seeds",
              "uee", "difference_percent", "difference_se_percent"]


def furrow_cell(quick):
    """The furrow profile's y cell (m) at every size: the study's largest d, so that no
    cell is narrower than a particle (a cell without a particle reads as the floor)."""
    return max(QUICK_RATIOS if quick else SIZE_RATIOS) * accuracy_cost.base_diameter(quick)


def furrow_on_grid(runs, point, cell):
    """The furrow of a cached cut measured again from its snapshots on y cells of `cell` m,
    the furrow threshold SURFACE_DIAMETERS x cell (soil_response.FURROW_CELL_M): the
    record fields GRID_FURROW (m; None where the cut left no furrow) and each SURFACE
    quantity's. The cut's own figures are on cells of its own d."""
    run_dir = runs.run_dir(point)
    with open(os.path.join(run_dir, "result.json")) as handle:
        result = json.load(handle)
    result["broken_bonds_csv"] = os.path.join(run_dir, os.path.basename(result["broken_bonds_csv"]))
    given, classes = run_tillage.case_inputs(runs.soil, result["variables"], result["ranks"], result["reduced"])
    soil_response.FURROW_CELL_M = cell
    try:
        # Into a scratch folder: the cached cut keeps its own furrow files. The UEE's
        # failure surface is not needed for the width.
        with tempfile.TemporaryDirectory() as work:
            os.symlink(os.path.join(run_dir, "soil_positions.dump"), os.path.join(work, "soil_positions.dump"))
            run_tillage.soil_response(result, classes, given, {"narrow": "not used", "wide": "not used"}, work)
    finally:
        soil_response.FURROW_CELL_M = None
    measured = result["soil_response"]
    fields = {GRID_FURROW: measured.get("furrow_width_m")}
    for name, _, keys in SURFACE:
        values = [measured.get(key) for key in keys]
        fields[name] = None if None in values else statistics.mean(values)
    return fields


def size_variables(soil, ratio, quick):
    """Deck inputs at d = ratio x the decks' size with the bulk stiffness kept (the bond
    stiffnesses per area / ratio); none at the decks' own size, so that the default's
    calibration runs are the committed calibration's. K_n is the search's."""
    if ratio == 1.0:
        return {}
    base = accuracy_cost.base_diameter(quick)
    inputs = accuracy_cost.size_scaled(soil, ratio * base, base)
    del inputs["ballNormalStiffness"]
    return inputs


def start_stiffness(soil, ratio, known, options):
    """The first K_n candidate at a size: `known`, a K_n* found at another size and given at
    the decks' size, else the deck's K_n (as the calibration starts), times d / d_default
    (the contact spring scales with d)."""
    if known is None:
        given, classes = run_tillage.case_inputs(soil, {}, options.ranks, options.quick)
        known = float(run_tillage.effective_value(classes, given, "ballNormalStiffness"))
    return known * ratio


class SizeStudy:
    """One soil at one particle size: its K_n calibration and its validation runs."""

    def __init__(self, soil, ratio, options, cached_only=False):
        self.soil, self.ratio, self.options, self.cached_only = soil, ratio, options, cached_only
        self.variables = size_variables(soil, ratio, options.quick)
        self.diameter = ratio * accuracy_cost.base_diameter(options.quick)

    def uee(self, variables):
        given, classes = run_tillage.case_inputs(self.soil, variables, self.options.ranks, self.options.quick)
        value = run_tillage.uee_draughts(soil_tools.find_tool("uee", self.options.uee), classes, given)["narrow"]
        return value if isinstance(value, float) else None

    def calibrate(self, known):
        runs = draught_stage.DraughtRuns(self.soil, self.options, self.variables, self.cached_only)
        target = self.uee(self.variables)
        if target is None:
            raise soil_tools.SoilError("%s soil: no UEE draught for the calibrated cut" % self.soil)
        start = start_stiffness(self.soil, self.ratio, known, self.options)
        bracket = [1e3 * self.ratio, 1e5 * self.ratio]
        print("%s soil, d = %.4g m: K_n from %.5g N/m against the UEE's %.2f N" % (self.soil, self.diameter, start,
                                                                                 target), flush=True)
        result = {"target": target, "runs": runs}
        try:
            result["search"] = draught_stage.search_stiffness(runs.evaluate, target, start, bracket,
                                                              self.options.seeds, self.options.max_iterations)
        except draught_stage.CalibrationError as failure:
            result["failure"] = " / ".join(str(failure).splitlines())
        result["calibration_wall_s"] = sum(r["wall_time_s"] for r in runs.results.values())
        return result

    def validate(self, calibration):
        """{case or None: [records at K_n*]} and the UEE draught of each case."""
        found = calibration["search"]
        stiffness = found["stiffness"]
        seeds = draught_stage.seeds(len(found["points"][stiffness]))
        points = [(stiffness, seed) for seed in seeds]
        need = ["particles"] + [q[3] for q in QUANTITIES if q[3] != GRID_FURROW] + [field for _, field in STRUCTURE]
        cases = {None: (calibration["runs"], calibration["target"])}
        for label, name, value in CASES:
            variables = dict(self.variables, **{name: value})
            cases[label] = (draught_stage.DraughtRuns(self.soil, self.options, variables, self.cached_only),
                            self.uee(variables))
        records = {}
        for label, (runs, uee) in cases.items():
            print("%s soil, d = %.4g m: validation, %s" % (self.soil, self.diameter, label or "the calibrated cut"),
                  flush=True)
            runs.evaluate(points, need)
            records[label] = ([runs.results[p] for p in points], uee)
        cell = furrow_cell(self.options.quick)
        for point, record in zip(points, records[None][0]):
            record.update(furrow_on_grid(calibration["runs"], point, cell))
        return records


def mean_and_error(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    error = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return statistics.mean(values), error


def bonds_per_area(packing, bonds):
    """Bonds crossing a plane per unit area, times d^2: 3 phi Z_b / (2 pi) for isotropic
    bonds of length d (examples/README.md, "Calibrated presets")."""
    return 3.0 * packing * bonds / (2.0 * math.pi)


def summarise(soil, ratio, diameter, calibration, records):
    """The size's row: calibration, cost and every quantity's mean and standard error."""
    row = {"soil": soil, "ratio": ratio, "diameter": diameter, "target": calibration["target"],
           "calibration_wall_s": calibration["calibration_wall_s"], "failure": calibration.get("failure")}
    found = calibration.get("search")
    if found:
        row.update(stiffness=found["stiffness"], stiffness_at_default=found["stiffness"] / ratio,
                   draught=found["draught"], draught_se=found["standard_error"], outcome=found["outcome"],
                   candidates=found["rounds"])
    if records:
        calibrated = records[None][0]
        row["wall_s"] = statistics.mean(r["wall_time_s"] for r in calibrated)
        row["particles"] = calibrated[0]["particles"]
        row["structure"] = {name: mean_and_error([r.get(field) for r in calibrated]) for name, field in STRUCTURE}
        packing, bonds = (row["structure"][name][0] for name, _ in STRUCTURE)
        row["structure"]["bonds per area x d^2"] = (bonds_per_area(packing, bonds), None) \
            if packing is not None and bonds is not None else (None, None)
        row["surface"] = {name: mean_and_error([r.get(name) for r in calibrated]) for name, _, _ in SURFACE}
        row["quantities"] = {}
        for name, unit, case, field in QUANTITIES:
            values = [r.get(field) for r in records[case][0]]
            mean, error = mean_and_error(values)
            row["quantities"][name] = {"unit": unit, "mean": mean, "se": error, "seeds": len(values),
                                       "uee": records[case][1] if field == "draught_mean_N" else None}
    return row


def compare(rows):
    """The finest validated size is the reference; every quantity's difference from it (%)
    with its standard error, and each size's validation error, the largest |difference|."""
    validated = [r for r in rows if "quantities" in r]
    if not validated:
        return None
    reference = min(validated, key=lambda r: r["diameter"])
    for row in validated:
        worst = 0.0
        for name, q in row["quantities"].items():
            ref = reference["quantities"][name]
            if row is reference or q["mean"] is None or ref["mean"] is None or ref["mean"] == 0:
                q["difference"] = q["difference_se"] = None
                continue
            q["difference"] = 100.0 * (q["mean"] - ref["mean"]) / abs(ref["mean"])
            q["difference_se"] = 100.0 * math.hypot(nan_zero(q["se"]), nan_zero(ref["se"])) / abs(ref["mean"])
            worst = max(worst, abs(q["difference"]))
        row["validation_error"] = None if row is reference else worst
    return reference


def nan_zero(value):
    return 0.0 if value is None or not math.isfinite(value) else value


def choose_presets(rows):
    """(preset, target, row or None): the cheapest size other than the reference whose
    validation error is within the preset's target."""
    chosen = []
    for name, target in accuracy_cost.PRESET_TARGETS:
        meeting = [r for r in rows if r.get("validation_error") is not None and
                   r["validation_error"] <= 100.0 * target]
        chosen.append((name, target, min(meeting, key=lambda r: r["wall_s"]) if meeting else None))
    return chosen


def run_soil(soil, options, deadline):
    """Every size of a soil while the budget lasts, coarsest first; the rows."""
    rows, last, known = [], None, None
    for ratio in (QUICK_RATIOS if options.quick else SIZE_RATIOS):
        expected = None
        if last:
            # A run costs about d^-4 (d^-3 particles, d^-1 steps): the size's calibration and
            # validation from the last size's. Beyond the budget the size is still read from
            # the cache if every run it needs is there.
            expected = (last["calibration_wall_s"] + 4 * last["wall_s"]) * (last["ratio"] / ratio) ** 4
        beyond = expected is not None and time.time() + expected / options.jobs > deadline
        size = SizeStudy(soil, ratio, options, cached_only=beyond)
        calibration = None
        try:
            calibration = size.calibrate(known)
            records = size.validate(calibration) if "search" in calibration else None
        except draught_stage.NotCached:
            # A calibration read whole from the cache is named, its validation not yet run.
            done = "calibrated, not validated" if calibration else "not run"
            print("%s soil, d = %.4g m: skipped (%s), expected %.0f s of runs beyond the budget"
                  % (soil, size.diameter, done, expected), flush=True)
            rows.append({"soil": soil, "ratio": ratio, "diameter": size.diameter, "skipped": expected,
                         "done": done})
            continue
        rows.append(summarise(soil, ratio, size.diameter, calibration, records))
        if records:
            last = rows[-1]
            known = known or last["stiffness_at_default"]
    return rows


def write_csv(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for row in (r for r in rows if "quantities" in r):
            lines = [("K_n*", "N/m", row["stiffness"], None, None, None),
                     ("K_n* at the default size", "N/m", row["stiffness_at_default"], None, None, None),
                     ("calibrated draught", "N", row["draught"], row["draught_se"], None, row["target"]),
                     ("wall time of a run", "s", row["wall_s"], None, None, None),
                     ("calibration wall time", "s", row["calibration_wall_s"], None, None, None)]
            lines += [(name, "-", mean, error, None, None) for name, (mean, error) in row["structure"].items()]
            lines += [(name, unit, *row["surface"][name], None, None) for name, unit, _ in SURFACE]
            lines = [line + (None, None) for line in lines]
            lines += [(n, q["unit"], q["mean"], q["se"], q["seeds"], q["uee"], q.get("difference"),
                       q.get("difference_se")) for n, q in row["quantities"].items()]
            for name, unit, mean, error, seeds, uee, difference, difference_se in lines:
                writer.writerow({"soil": row["soil"], "diameter_m": "%.6g" % row["diameter"],
                                 "size_ratio": "%.6g" % row["ratio"], "quantity": name, "unit": unit,
                                 "mean": number(mean), "standard_error": number(error), "seeds": seeds or "",
                                 "uee": number(uee),
                                 "difference_percent": number(difference),
                                 "difference_se_percent": number(difference_se)})


def number(value, digits=6):
    return "" if value is None or not math.isfinite(value) else "%.*g" % (digits, value)


def plot(soil, rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # Cost and error both span decades: log axes, the sizes in order of cost.
    shown = sorted((r for r in rows if r.get("validation_error") is not None), key=lambda r: r["wall_s"])
    errors = [max(r["validation_error"], 0.1) for r in shown]  # % (0 has no place on a log axis)
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    axes.loglog([r["wall_s"] for r in shown], errors, "o-", color="tab:blue")
    for r, error in zip(shown, errors):
        axes.annotate("%.1f mm" % (1e3 * r["diameter"]), (r["wall_s"], error), textcoords="offset points",
                      xytext=(5, 5))
    targets = [100 * target for _, target in accuracy_cost.PRESET_TARGETS]
    axes.set_ylim(0.5 * min(targets + errors), 2.0 * max(targets + errors))
    for name, target in accuracy_cost.PRESET_TARGETS:
        axes.axhline(100 * target, color="grey", linestyle=":", linewidth=1)
        axes.annotate("%s %.0f %%" % (name, 100 * target), (0.0, 100 * target), xycoords=("axes fraction", "data"),
                      xytext=(4, 2), textcoords="offset points", ha="left", va="bottom", color="grey")
    axes.set_xlabel("wall time of one calibrated cut (s)")
    axes.set_ylabel("validation error against the finest size (%)")
    axes.set_title("%s soil: calibrated sizes, largest validation difference" % soil)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def section_lines(soil_rows, options):
    lines = [SECTION, "",
             "`%s` (%s; every size's K_n calibrated against the UEE by the paper's method, then the "
             "validation set at K_n*, %d seeds a point, %d job(s) of %d rank(s) side by side, so a wall time is "
             "that of one run beside another)." % (soil_tools.repository_command(__file__, options.argv),
                                                   time.strftime("%Y-%m-%d"), options.seeds, options.jobs,
                                                   options.ranks),
             "The furrow width is measured again from each calibrated cut's snapshots on one grid for every "
             "size: y cells of %.0f mm (the study's largest d) and the furrow threshold %.2g × that "
             "(`soil_response.py`, `FURROW_CELL_M`); each cut's own `furrow.csv` uses cells of its own d. "
             "The third table's furrow depth, furrow area and ridge height (the mean of the highest rise on "
             "either side) are the same grid's, the disturbed area the cross-section of the soil moved. "
             "Neither that table nor the bins' counts in the validation error."
             % (1e3 * furrow_cell(options.quick), soil_response.SURFACE_DIAMETERS), ""]
    for soil, (rows, reference, chosen) in soil_rows.items():
        lines += ["### %s soil" % soil.capitalize(), ""]
        names = [q[0] for q in QUANTITIES]
        lines += ["| d (mm) | K_n* (N/m; at the default size) | calibrated draught (N) | %s | validation error | run (s) | "
                  "calibration (s) |" % " | ".join(names),
                  "|" + "---|" * (len(names) + 6)]
        for row in rows:
            head = "| %.1f " % (1e3 * row["diameter"])
            if "skipped" in row:
                lines.append(head + "| %s: expected %.0f s of runs beyond the budget |" % (row["done"], row["skipped"]))
            elif "quantities" not in row:
                lines.append(head + "| not calibrated: %s |" % row.get("failure"))
            else:
                cells = [quantity_cell(row["quantities"][n], row is reference) for n in names]
                lines.append(head + "| %.4g (%.4g) | %.1f ± %.1f (UEE %.1f) | %s | %s | %.0f | %.0f |" % (
                    row["stiffness"], row["stiffness_at_default"], row["draught"], row["draught_se"], row["target"],
                    " | ".join(cells), "reference" if row is reference else "%.1f %%" % row["validation_error"],
                    row["wall_s"], row["calibration_wall_s"]))
        lines += ["", "| d (mm) | particles | %s |" % " | ".join(STRUCTURE_COLUMNS), "|" + "---|" * 5]
        for row in (r for r in rows if "structure" in r):
            lines.append("| %.1f | %d | %s |" % (1e3 * row["diameter"], row["particles"], " | ".join(
                "not measured" if row["structure"][n][0] is None else "%.4g" % row["structure"][n][0]
                for n in STRUCTURE_COLUMNS)))
        lines += ["", "| d (mm) | furrow width (m) | %s |" % " | ".join(
            "%s (%s)" % (name, unit.replace("^2", "²")) for name, unit, _ in SURFACE), "|" + "---|" * (len(SURFACE) + 2)]
        for row in (r for r in rows if "surface" in r):
            lines.append("| %.1f | %s |" % (1e3 * row["diameter"], " | ".join(
                quantity_cell(q, True) for q in [row["quantities"]["furrow width"]] + [
                    {"mean": m, "se": e, "uee": None} for m, e in (row["surface"][n] for n, _, _ in SURFACE)])))
        lines.append("")
        for name, target, row in chosen:
            lines.append("- %s (within %.0f %% of the finest): %s" % (
                name, 100 * target, preset_text(row, rows) if row else missed_text(rows, target)))
        lines.append("")
    return lines


def preset_text(row, rows):
    """The chosen size, its validation error and cost; beside it the decks' size's cost."""
    text = "d = %.1f mm, %.1f %%, %.0f s a run" % (1e3 * row["diameter"], row["validation_error"], row["wall_s"])
    decks = [r for r in rows if r["ratio"] == 1.0 and "wall_s" in r]
    if decks and row is not decks[0]:
        text += " (the decks' %.1f mm: %.0f s a run)" % (1e3 * decks[0]["diameter"], decks[0]["wall_s"])
    return text


def missed_text(rows, target):
    """No size meets the target: the nearest size and the quantities by which it misses."""
    text = "no size of the study but the reference meets it"
    judged = [r for r in rows if r.get("validation_error") is not None]
    if not judged:
        return text
    nearest = min(judged, key=lambda r: r["validation_error"])
    misses = ["the %s (%+.1f ± %.1f %%)" % (name, q["difference"], q["difference_se"])
              for name, q in nearest["quantities"].items()
              if q["difference"] is not None and abs(q["difference"]) > 100.0 * target]
    listed = ", ".join(misses[:-1]) + " and " + misses[-1] if len(misses) > 1 else misses[0]
    return text + "; the nearest, d = %.1f mm (%.1f %%), misses it by %s" % (
        1e3 * nearest["diameter"], nearest["validation_error"], listed)


def quantity_cell(q, is_reference):
    if q["mean"] is None:
        return "not measured"
    text = "%.4g ± %.2g" % (q["mean"], nan_zero(q["se"]))
    if q["uee"] is not None:
        text += " (UEE %.4g)" % q["uee"]
    if not is_reference and q.get("difference") is not None:
        text += ", %+.1f ± %.1f %%" % (q["difference"], q["difference_se"])
    return text


def add_study_options(parser):
    """The options of a study of cached calibration runs (this one and size_dependence.py)
    beside --soil, --quick and its own."""
    add = parser.add_argument
    add("--seeds", type=int, default=2, help="particle seeds per point (>= 2, default 2)")
    add("--jobs", type=int, default=2, help="DEM runs at once (default 2)")
    add("--ranks", type=int, default=1, help="MPI ranks per run (default 1)")
    add("--launcher", default=None, help="liggghts-soil (default $SOIL_LAUNCHER, PATH, build/)")
    add("--blade", default=None, help="soil-blade (default $SOIL_BLADE, PATH, build/)")
    add("--uee", default=None, help="soil-uee (default $SOIL_UEE, PATH, build/)")
    add("--cache-dir", default=os.path.join(os.path.dirname(EXAMPLES_DIR), "calibration", "runs"))
    add("--output-dir", default=None, help="where accuracy/ and ACCURACY.md go (default examples/output/accuracy_report)")
    add("--publish", action="store_true", help="write into examples/, replacing the committed section, CSV and plots")


def study_options(options, argv):
    """The checks of add_study_options' options, the tools found, the output folder and
    what draught_stage.DraughtRuns reads (runs at the decks' default preset, sizes set by
    inputs); the accuracy/ folder, made."""
    if options.seeds < 2 or options.jobs < 1 or options.ranks < 1:
        raise soil_tools.SoilError("--seeds must be >= 2 (a standard error), --jobs and --ranks >= 1")
    if options.publish and options.quick:
        raise soil_tools.SoilError("--publish with --quick would replace the shipped study with the pipeline check's")
    options.output_dir = soil_tools.publish_folder(options.output_dir, DEFAULT_OUTPUT,
                                                   EXAMPLES_DIR if options.publish else None)
    options.preset, options.reduced = "default", options.quick
    options.argv = sys.argv[1:] if argv is None else argv
    for tool, given in (("launcher", options.launcher), ("blade", options.blade), ("uee", options.uee)):
        soil_tools.find_tool(tool, given)
    folder = os.path.join(options.output_dir, "accuracy")
    os.makedirs(folder, exist_ok=True)
    return folder


def parse_arguments(argv):
    parser = soil_tools.ArgumentParser(description=__doc__.split("\n\n")[0],
                                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add = parser.add_argument
    add("--soil", required=True, choices=accuracy_cost.SOILS + ("both",))
    add("--budget-minutes", type=float, default=240.0, help="for each soil (default 240)")
    add("--quick", action="store_true", help="the reduced scene at two sizes (the test of the pipeline)")
    add("--max-iterations", type=int, default=6, help="most K_n candidates per size (default 6)")
    add_study_options(parser)
    options = parser.parse_args(argv)
    if options.budget_minutes <= 0 or options.max_iterations < 1:
        raise soil_tools.SoilError("--budget-minutes must be > 0 and --max-iterations >= 1")
    return options, study_options(options, argv)


def main(argv=None):
    options, folder = parse_arguments(argv)
    results, all_rows = {}, []
    for soil in (accuracy_cost.SOILS if options.soil == "both" else (options.soil,)):
        rows = run_soil(soil, options, time.time() + 60.0 * options.budget_minutes)
        reference = compare(rows)
        results[soil] = (rows, reference, choose_presets(rows))
        all_rows += rows
        if reference:
            plot(soil, rows, os.path.join(folder, "%s_calibrated_error_vs_cost.png" % soil))
    write_csv(os.path.join(folder, "calibrated_presets.csv"), all_rows)
    accuracy_cost.replace_section(os.path.join(options.output_dir, "ACCURACY.md"), SECTION,
                                  section_lines(results, options))
    print("wrote %s and %s" % (os.path.join(options.output_dir, "ACCURACY.md"), folder))
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("calibrated_presets.py", main))
