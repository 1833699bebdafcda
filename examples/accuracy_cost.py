#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""What accuracy costs in time: the tillage scene's draught and wall time against
particle size, time step, bin size, settling criterion, bonding gap, steady
window and number of seeds; the reference extrapolated to d -> 0; the error-cost
map with its Pareto front and the presets chosen from it.

    python3 examples/accuracy_cost.py --soil coarse|fine|both [--budget-minutes M]
        [--quick] [--ranks 2] [--launcher PATH]

Every run goes through examples/run_tillage.py and is cached (key: soil, inputs,
ranks, a digest of the decks and drivers and of the build); a second call reuses
what is there and runs only what is missing, so a study can be stopped and
resumed. Writes accuracy/<soil>_runs.csv, PNG plots, the decks' presets
<soil>_soil/presets.in and ACCURACY.md into --output-dir (default
examples/output/accuracy_report); --publish writes them into examples/, replacing
the committed study and the presets the decks read (examples/README.md, "Accuracy
and cost")."""
import argparse
import csv
import datetime
import hashlib
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time

import soil_tools

EXAMPLES_DIR = os.path.dirname(os.path.abspath(__file__))
SOILS = ("coarse", "fine")
DEFAULT_DIAMETER = 0.018        # m, the decks' particleDiameter
DEFAULT_BOND_STIFFNESS = 1e7    # Pa/m, the decks' bondNormalStiffness and bondShearStiffness
BALL_STIFFNESS = {"coarse": 6000.0, "fine": 20000.0}  # N/m, the decks' ballNormalStiffness
DEFAULT_SEED = 15485863         # the decks' particleSeed
# The reduced scene of run_tillage.py --reduced has d = 20 mm.
REDUCED_DIAMETER = 0.02
RECORD_VERSION = 2  # of the cached run records: a new field is a new version
ORDER_RANGE = (50, 400)  # orders p of the extrapolation searched, in hundredths
PRESET_TARGETS = (("quick", 0.15), ("default", 0.05), ("converged", 0.02))
CALIBRATED_SECTION = "## Calibrated presets"  # of ACCURACY.md, written by calibrated_presets.py
SIZE_DEPENDENCE_SECTION = "## What carries the size dependence"  # of ACCURACY.md, written by size_dependence.py
# Sections of ACCURACY.md that other studies write: kept when this study rewrites the file.
KEPT_SECTIONS = (CALIBRATED_SECTION, SIZE_DEPENDENCE_SECTION)
# The knobs' runs get this share of the budget, the presets' check through the deck the rest.
STUDY_SHARE = 0.85
CALIBRATION_RUNS = os.path.join(os.path.dirname(EXAMPLES_DIR), "calibration", "calibration_runs.csv")
DEFAULT_OUTPUT = os.path.join(EXAMPLES_DIR, "output", "accuracy_report")


# ----------------------------------------------------------------------------- the plan

def size_scaled_stiffness(contact, bond, diameter, reference_diameter):
    """Contact spring (N/m) and bond stiffness per area (Pa/m) at `diameter` that keep the
    bulk stiffness they give at `reference_diameter` (examples/README.md, "Accuracy and
    cost"): the contact spring ∝ d, the bond's per area ∝ 1/d."""
    ratio = diameter / reference_diameter
    return contact * ratio, bond / ratio


def size_scaled(soil, diameter, reference_diameter):
    """Deck inputs at another particle size with the default's bulk properties; bond
    strengths (Pa) and the bulk density stay as they are."""
    ball, bond = size_scaled_stiffness(BALL_STIFFNESS[soil], DEFAULT_BOND_STIFFNESS, diameter,
                                       reference_diameter)
    return {"particleDiameter": "%.6g" % diameter, "ballNormalStiffness": "%.6g" % ball,
            "bondNormalStiffness": "%.6g" % bond, "bondShearStiffness": "%.6g" % bond}


def base_diameter(quick):
    """d_0 (m): the decks' particle size, or the reduced scene's."""
    return REDUCED_DIAMETER if quick else DEFAULT_DIAMETER


def study_plan(soil, quick):
    """(knob, knob value, inputs) for every point of the study in the order they
    run: what the map needs most first, so that a budget cuts the least needed."""
    d0 = base_diameter(quick)
    base = size_scaled(soil, d0, d0)

    def size(scale):
        inputs = size_scaled(soil, scale * d0, d0)
        return ("particleDiameter", float(inputs["particleDiameter"]), inputs)

    def knob(name, value):
        return (name, value, dict(base, **{name: "%g" % value}))

    if quick:
        return [size(1.0), knob("timeStepFraction", 0.3), size(0.8)]
    # The sizes the reference is extrapolated from come first, the two dearest points last.
    return ([size(1.0), size(1.5), size(1.25), size(0.8), size(2.0 / 3.0), size(4.0 / 7.0),
             knob("timeStepFraction", 0.8), knob("timeStepFraction", 0.3), knob("timeStepFraction", 0.2),
             knob("binWidth", 0.45), knob("binWidth", 0.8), knob("binLength", 0.7), knob("binLength", 1.0),
             knob("settleKineticEnergyRatio", 1e-3), knob("settleKineticEnergyRatio", 1e-5),
             knob("bondGap", 0.02), knob("bondGap", 0.1), size(0.5), knob("timeStepFraction", 0.1)])


# ----------------------------------------------------------------------------- running

def presets_path(soil, examples_dir=EXAMPLES_DIR):
    return os.path.join(examples_dir, "%s_soil" % soil, "presets.in")


def deck_digest(soil):
    common = os.path.join(EXAMPLES_DIR, "common")
    files = sorted(os.path.join(common, name) for name in os.listdir(common) if name.endswith(".in"))
    files += [os.path.join(EXAMPLES_DIR, "%s_soil" % soil, "soil.in"),
              os.path.join(EXAMPLES_DIR, "run_tillage.py")]
    return soil_tools.file_digest(files)


class Runner:
    """Runs and caches single tillage cases."""

    def __init__(self, soil, options):
        self.soil, self.options = soil, options
        self.launcher = soil_tools.find_tool("launcher", options.launcher)
        self.identity = {"record": RECORD_VERSION, "soil": soil, "quick": options.quick, "ranks": options.ranks,
                         "decks": deck_digest(soil), "build": soil_tools.build_digest(self.launcher)}
        self.cache_dir = os.path.join(options.cache_dir, soil)
        os.makedirs(self.cache_dir, exist_ok=True)
        self.ran = 0

    def key(self, inputs):
        identity = dict(self.identity, inputs=inputs)
        if "preset" in inputs:  # its size, stiffnesses and K_n* come from the soil's presets.in and calibrated.in
            identity["presets"] = soil_tools.file_digest([presets_path(self.soil),
                                                          presets_path(self.soil).replace("presets.in", "calibrated.in")])
        text = json.dumps(identity, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:20]

    def cached(self, inputs):
        path = os.path.join(self.cache_dir, self.key(inputs) + ".json")
        if os.path.exists(path):
            with open(path) as handle:
                return json.load(handle)
        return None

    def run(self, inputs):
        key = self.key(inputs)
        output = os.path.join(self.cache_dir, key)
        command = [sys.executable, os.path.join(EXAMPLES_DIR, "run_tillage.py"), "--soil", self.soil,
                   "--ranks", str(self.options.ranks), "--launcher", self.launcher, "--output-dir", output]
        if self.options.quick:
            command.append("--reduced")
        for name, value in sorted(inputs.items()):
            command += ["--var", name, value]
        # A bin of its own, built in this run and removed after it: a bin left by an interrupted
        # run would make this run's wall time the cut's alone.
        with tempfile.TemporaryDirectory(prefix=key + ".bins.", dir=self.cache_dir) as bins:
            started = time.time()
            proc = subprocess.run(command + ["--cache-dir", bins], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  encoding="utf-8", errors="replace")
            wall = time.time() - started
        if proc.returncode != 0:
            raise soil_tools.SoilError("run %s failed (rc %d): %s" % (key, proc.returncode, proc.stdout.strip()[-800:]),
                                       soil_tools.RUN_FAILURE)
        with open(os.path.join(output, "result.json")) as handle:
            result = json.load(handle)
        record = {"inputs": inputs, "wall_s": wall, "draught_mean_N": result["draught_mean_N"],
                  "draught_std_N": result["draught_std_N"], "samples": result["steady_samples"],
                  "particles": result["particles"], "uee_narrow_N": result["uee_draught_N"]["narrow"],
                  "uee_wide_N": result["uee_draught_N"]["wide"],
                  "particle_steps": result["bin_loops"]["particle_steps"] + result["cut_loops"]["particle_steps"],
                  "bin_wall_s": result["bin_wall_s"], "cut_wall_s": result["cut_wall_s"],
                  "series_csv": result["series_csv"], "finished": time.strftime("%Y-%m-%d %H:%M:%S")}
        with open(os.path.join(self.cache_dir, key + ".json"), "w") as handle:
            json.dump(record, handle, indent=1)
        self.ran += 1
        return record


def predicted_wall(done, d, inputs, default_wall):
    """Wall time (s) of a run at particle size d from the measured cost law of the runs so
    far: ∝ d^-b, b fitted (4 when fewer than two sizes ran: d^-3 particles times d^-1
    steps), and ∝ 1/dt fraction."""
    sizes = {}
    for record in done:
        if record["knob"] == "particleDiameter":
            sizes.setdefault(float(record["inputs"]["particleDiameter"]), []).append(record["wall_s"])
    points = [(math.log(s), math.log(statistics.mean(w))) for s, w in sizes.items()]
    if len(points) >= 2:
        slope, intercept = line_fit(points)
        wall = math.exp(intercept + slope * math.log(d))
    else:
        wall = default_wall * (d / DEFAULT_DIAMETER) ** -4
    return wall * 0.5 / float(inputs.get("timeStepFraction", 0.5))


def run_points(runner, points, deadline, options, report):
    """Runs (knob, value, inputs, seeds) points, cached ones from the cache, the others
    while the budget lasts; returns the records done and the runs skipped."""
    done, skipped = [], []
    for knob, value, inputs, point_seeds in points:
        for seed in point_seeds:
            run_inputs = dict(inputs, particleSeed=str(seed))
            record = runner.cached(run_inputs)
            if record is None:
                diameter = float(run_inputs.get("particleDiameter", value))  # a preset's: its value
                expected = predicted_wall(done, diameter, run_inputs, options.default_wall)
                if options.report_only or time.time() + expected > deadline:
                    skipped.append((knob, value, seed, expected))
                    report("skipped %s = %g seed %d: expected %.0f s, budget left %.0f s"
                           % (knob, value, seed, expected, deadline - time.time()))
                    continue
                report("running %s = %g seed %d (expected %.0f s)" % (knob, value, seed, expected))
                record = runner.run(run_inputs)
            done.append(dict(record, knob=knob, value=value, seed=seed))
    return done, skipped


def study_seeds(options):
    """The particle seeds of every point: the decks' and the primes after it."""
    return [DEFAULT_SEED] + soil_tools.primes_after(DEFAULT_SEED, options.seeds - 1)


def run_study(soil, options, report, deadline):
    runner = Runner(soil, options)
    seeds = study_seeds(options)
    extra_default_seeds = soil_tools.primes_after(seeds[-1], max(0, options.default_seeds - options.seeds))
    points = [(knob, value, inputs, seeds) for knob, value, inputs in study_plan(soil, options.quick)]
    # The default's extra seeds (standard error against n) after the time steps.
    points.insert(min(len(points), 9), points[0][:3] + (extra_default_seeds,))
    done, skipped = run_points(runner, points, deadline, options, report)
    report("%s: %d runs, %d new, %d skipped over the budget" % (soil, len(done), runner.ran, len(skipped)))
    return done, skipped, runner


def run_preset_checks(runner, study, deadline, options, report):
    """The presets other than the default run through the deck (`preset NAME`, the size and
    stiffnesses from presets.in), at the study's seeds: the combined check that the deck
    gives what the size runs promise. Records and skipped runs."""
    seeds = study_seeds(options)
    points = [("preset " + name, row["value"], {"preset": name}, seeds)
              for name, _, row in presets(study) if row is not None and name != "default"]
    return run_points(runner, points, deadline, options, report)


# ----------------------------------------------------------------------------- analysis

def line_fit(points):
    """Least-squares slope and intercept of y = a + b x."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    slope = sum((x - mx) * (y - my) for x, y in points) / sxx
    return slope, my - slope * mx


def mean_and_error(values, within_errors):
    """Mean over seeds and its standard error; with one seed the within-run error of the
    time series (an underestimate: the samples are correlated)."""
    n = len(values)
    mean = sum(values) / n
    if n >= 2:
        spread = statistics.stdev(values)
        return mean, spread / math.sqrt(n), spread
    return mean, within_errors[0], float("nan")


def grouped(records):
    """Per (knob, value): mean draught, its error, seed spread, mean wall time, particles."""
    groups = {}
    for record in records:
        groups.setdefault((record["knob"], record["value"]), []).append(record)
    rows = []
    for (knob, value), members in sorted(groups.items()):
        within = [r["draught_std_N"] / math.sqrt(max(1, r["samples"])) for r in members]
        mean, error, spread = mean_and_error([r["draught_mean_N"] for r in members], within)
        rows.append({"knob": knob, "value": value, "seeds": len(members), "draught_N": mean,
                     "error_N": error, "seed_spread_N": spread,
                     "wall_s": statistics.mean(r["wall_s"] for r in members),
                     "particle_steps": statistics.mean(r["particle_steps"] for r in members),
                     "particles": members[0]["particles"], "members": members})
    return rows


def richardson(sizes):
    """Extrapolation F(d) = F0 + C d^p to d -> 0 over (d, mean, error) with the order p
    chosen by weighted least squares on a grid, its uncertainty from resampling the means
    within their errors. None with fewer than three sizes."""
    if len(sizes) < 3:
        return None

    def fit(points):
        best = None
        for step in range(ORDER_RANGE[0], ORDER_RANGE[1] + 1, 5):
            p = step / 100.0
            w = [1.0 / max(e, 1e-9) ** 2 for _, _, e in points]
            x = [d ** p for d, _, _ in points]
            y = [m for _, m, _ in points]
            sw = sum(w)
            mx = sum(wi * xi for wi, xi in zip(w, x)) / sw
            my = sum(wi * yi for wi, yi in zip(w, y)) / sw
            sxx = sum(wi * (xi - mx) ** 2 for wi, xi in zip(w, x))
            c = sum(wi * (xi - mx) * (yi - my) for wi, xi, yi in zip(w, x, y)) / sxx
            f0 = my - c * mx
            chi2 = sum(wi * (yi - f0 - c * xi) ** 2 for wi, xi, yi in zip(w, x, y))
            if best is None or chi2 < best[0]:
                best = (chi2, p, f0, c)
        return best

    chi2, order, f0, coefficient = fit(sizes)
    generator = random.Random(12345)
    draws = []
    for _ in range(200):
        draws.append(fit([(d, generator.gauss(m, e), e) for d, m, e in sizes])[2])
    spread = statistics.stdev(draws)
    return {"F0_N": f0, "F0_error_N": spread, "order": order, "coefficient": coefficient,
            "chi2": chi2, "dof": len(sizes) - 3,
            "at_edge": order in (ORDER_RANGE[0] / 100.0, ORDER_RANGE[1] / 100.0)}


def reference(rows):
    sizes = sorted((r["value"], r["draught_N"], r["error_N"]) for r in rows
                   if r["knob"] == "particleDiameter")
    extrapolated = richardson(sizes)
    if extrapolated and not extrapolated["at_edge"]:
        return extrapolated["F0_N"], extrapolated["F0_error_N"], extrapolated, sizes
    finest = sizes[0]
    return finest[1], finest[2], extrapolated, sizes


def pareto(rows):
    """Rows not beaten in both error and wall time by another row."""
    front = [r for r in rows if not any(o["rel_error"] <= r["rel_error"] and o["wall_s"] < r["wall_s"]
                                        or o["rel_error"] < r["rel_error"] and o["wall_s"] <= r["wall_s"]
                                        for o in rows)]
    return sorted(front, key=lambda r: r["wall_s"])


def window_study(records, lengths):
    """Steady-window length (m of travel) against the draught's spread over seeds, from the
    force series of the default runs re-averaged over windows ending where the deck's ends."""
    rows = []
    for length in lengths:
        means = []
        for record in records:
            with open(record["series_csv"]) as handle:
                series = [(float(r["blade_x_m"]), float(r["draught_N"])) for r in csv.DictReader(handle)]
            end = max(x for x, _ in series)
            window = [f for x, f in series if end - length <= x <= end]
            if window:
                means.append(statistics.mean(window))
        if len(means) >= 2:
            rows.append((length, statistics.mean(means), statistics.stdev(means), len(means)))
    return rows


def cost_law(rows, knob, measure="wall_s"):
    points = [(math.log(r["value"]), math.log(r[measure])) for r in rows if r["knob"] == knob]
    if len(points) < 2:
        return None
    return line_fit(points)[0]


def analyse(soil, records, skipped, identity):
    rows = grouped(records)
    ref, ref_error, extrapolation, sizes = reference(rows)
    for row in rows:
        row["rel_error"] = abs(row["draught_N"] - ref) / ref
        row["rel_error_bar"] = math.hypot(row["error_N"], ref_error) / ref
    default_value = base_diameter(identity["quick"])
    defaults = [r for r in records if r["knob"] == "particleDiameter" and abs(r["value"] - default_value) < 1e-12]
    return {"soil": soil, "rows": rows, "reference_N": ref, "reference_error_N": ref_error,
            "reference_is_finest": not (extrapolation and not extrapolation["at_edge"]), "preset_checks": [],
            "default_diameter": default_value,
            "extrapolation": extrapolation, "sizes": sizes, "front": pareto(rows),
            "size_exponent": cost_law(rows, "particleDiameter"),
            "step_exponent": cost_law(rows, "timeStepFraction"),
            "size_work_exponent": cost_law(rows, "particleDiameter", "particle_steps"),
            "windows": window_study(defaults, (0.05, 0.1, 0.15, 0.2)),
            "default_seeds": defaults, "skipped": skipped, "identity": identity,
            "uee": (records[0]["uee_narrow_N"], records[0]["uee_wide_N"]) if records else (None, None)}


def presets(study):
    """(name, target, row) of the decks' presets, which set the particle size (the knob the
    error rests on; the others move the draught by about their seed error): default is
    the decks' own size, quick and converged the cheapest size on the size runs' Pareto
    front within their error. When the finest run is the reference it is left out: its
    error is zero by definition."""
    sizes = [r for r in study["rows"] if r["knob"] == "particleDiameter"]
    if study["reference_is_finest"] and sizes:
        sizes = [r for r in sizes if r["value"] != min(s["value"] for s in sizes)]
    front = pareto(sizes)
    chosen = []
    for name, target in PRESET_TARGETS:
        if name == "default":
            row = next((r for r in sizes if abs(r["value"] - study["default_diameter"]) < 1e-12), None)
        else:
            row = next((r for r in front if r["rel_error"] <= target), None)
        chosen.append((name, target, row))
    return chosen


# ----------------------------------------------------------------------------- output

def write_runs_csv(path, records, reference_value):
    columns = ["knob", "value", "seed", "particleDiameter_m", "timeStepFraction", "particles",
               "draught_mean_N", "draught_std_N", "samples", "relative_error", "wall_s", "bin_wall_s",
               "cut_wall_s", "particle_steps",
               "uee_narrow_N", "finished", "inputs"]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        for r in records:
            diameter = r["inputs"].get("particleDiameter", "%g" % r["value"])  # a preset's: its value
            writer.writerow([r["knob"], "%g" % r["value"], r["seed"], diameter,
                             r["inputs"].get("timeStepFraction", "0.5"), r["particles"],
                             "%.2f" % r["draught_mean_N"], "%.2f" % r["draught_std_N"], r["samples"],
                             "%.4f" % (abs(r["draught_mean_N"] - reference_value) / reference_value),
                             "%.1f" % r["wall_s"], "%.1f" % r["bin_wall_s"], "%.1f" % r["cut_wall_s"],
                             "%.4g" % r["particle_steps"], "%.1f" % r["uee_narrow_N"],
                             r["finished"], " ".join("%s=%s" % kv for kv in sorted(r["inputs"].items()))])


def plot(study, folder):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    soil, rows = study["soil"], study["rows"]
    files = {}
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    for knob, marker in (("particleDiameter", "o"), ("timeStepFraction", "s"), ("binLength", "^"),
                         ("binWidth", "v"), ("settleKineticEnergyRatio", "D"), ("bondGap", "P")):
        chosen = [r for r in rows if r["knob"] == knob]
        if chosen:
            axes.errorbar([r["wall_s"] for r in chosen], [max(r["rel_error"], 1e-4) for r in chosen],
                          yerr=[r["rel_error_bar"] for r in chosen], fmt=marker, label=knob, capsize=2)
    front = study["front"]
    axes.plot([r["wall_s"] for r in front], [max(r["rel_error"], 1e-4) for r in front], "k--", lw=1,
              label="Pareto front")
    axes.set_xscale("log")
    axes.set_yscale("log")
    files["map"] = finish(figure, axes, "wall time per run on %d ranks (s)" % study["identity"]["ranks"],
                          "|draught - reference| / reference (-)", "%s soil: error against cost" % soil,
                          os.path.join(folder, "%s_error_vs_cost.png" % soil))

    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    sizes = study["sizes"]
    axes.errorbar([d * 1e3 for d, _, _ in sizes], [m for _, m, _ in sizes], yerr=[e for _, _, e in sizes],
                  fmt="o", capsize=3, label="DEM (mean over seeds, standard error)")
    extrapolation = study["extrapolation"]
    if extrapolation:
        grid = [sizes[-1][0] * k / 50.0 for k in range(0, 51)]
        axes.plot([d * 1e3 for d in grid],
                  [extrapolation["F0_N"] + extrapolation["coefficient"] * d ** extrapolation["order"] for d in grid],
                  "-", label="F0 + C d^%.2f, F0 = %.0f ± %.0f N%s" % (
                      extrapolation["order"], extrapolation["F0_N"], extrapolation["F0_error_N"],
                      " (order at the edge: not used)" if extrapolation["at_edge"] else ""))
    narrow, wide = study["uee"]
    axes.axhline(narrow, color="C3", ls="--", label="UEE narrow %.0f N" % narrow)
    axes.axhline(wide, color="C2", ls=":", label="UEE wide %.0f N" % wide)
    axes.set_xlim(left=0)
    files["size"] = finish(figure, axes, "median particle diameter d (mm)", "steady draught (N)",
                           "%s soil: draught against particle size" % soil,
                           os.path.join(folder, "%s_draught_vs_diameter.png" % soil))
    return files


def finish(figure, axes, xlabel, ylabel, title, path):
    """Labels, legend and the PNG of one plot; returns its path."""
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    axes.set_title(title)
    axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    figure.clf()
    return path


def effects_section():
    """The measured cost of each effect, as the effects benchmark left it in examples/README.md."""
    with open(os.path.join(EXAMPLES_DIR, "README.md")) as handle:
        text = handle.read()
    start = text.find("| effect | input (default) |")
    if start < 0:
        return "The effects table is missing from examples/README.md.\n"
    end = text.find("\n\n", start)
    return text[start:end] + "\n"


def reference_lines(study):
    """What the errors are measured against, and why."""
    ref = study["reference_N"]
    extrapolation = study["extrapolation"]
    lines = []
    fit_text = ""
    if extrapolation:
        fit_text = ("F0 + C·d^p fitted to the size runs by weighted least squares over the orders %g–%g: "
                    "p = %.2f, F0 = %.1f ± %.1f N (its error from 200 refits of the means drawn within their "
                    "standard errors), χ² = %.2f on %d degrees of freedom"
                    % (ORDER_RANGE[0] / 100.0, ORDER_RANGE[1] / 100.0, extrapolation["order"],
                       extrapolation["F0_N"], extrapolation["F0_error_N"], extrapolation["chi2"], extrapolation["dof"]))
    if extrapolation and not extrapolation["at_edge"]:
        lines.append("Reference: the extrapolation to d → 0, %s." % fit_text)
    elif extrapolation:
        lines.append("Reference: the finest size, %.1f ± %.1f N, because the extrapolation is not to be trusted: "
                     "%s, an order at the edge of the range (the draught has not entered its asymptotic range "
                     "at these sizes). Every error below is therefore relative to the finest run, a lower bound "
                     "of the error against the converged draught." % (ref, study["reference_error_N"], fit_text))
    else:
        lines.append("Reference: the finest size, %.1f ± %.1f N (fewer than three sizes ran: no extrapolation); "
                     "the errors below are lower bounds." % (ref, study["reference_error_N"]))
    return lines


def knob_lines(study):
    """The runs, knob by knob, with their error."""
    lines = ["", "| knob | value | seeds | particles | draught (N) | ± (N) | seed spread (N) | error | wall (s) |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in study["rows"]:
        lines.append("| %s | %g | %d | %d | %.1f | %.1f | %s | %.1f %% | %.0f |"
                     % (r["knob"], r["value"], r["seeds"], r["particles"], r["draught_N"], r["error_N"],
                        "–" if math.isnan(r["seed_spread_N"]) else "%.1f" % r["seed_spread_N"],
                        100 * r["rel_error"], r["wall_s"]))
    lines += ["", "Rows of the knobs other than `particleDiameter` are at the default size; their error is "
              "mostly that of the size. ± is the standard error of the mean over seeds (with one seed: "
              "the time series' own, which understates it)."]
    return lines


def cost_lines(study):
    """The cost laws, the steady window and the seeds."""
    lines = []
    cost = []
    if study["size_exponent"] is not None:
        cost.append("wall time ∝ d^%.2f" % study["size_exponent"])
    if study["size_work_exponent"] is not None:
        cost.append("particle-steps ∝ d^%.2f" % study["size_work_exponent"])
    if study["step_exponent"] is not None:
        cost.append("wall time ∝ (dt fraction)^%.2f" % study["step_exponent"])
    if cost:
        lines += ["", "Cost law (least squares in log–log over the runs): %s." % "; ".join(cost)]
    if study["windows"]:
        lines += ["", "Steady window (re-averaged from the default runs' force series, windows ending "
                  "where the deck's ends):", "",
                  "| window (m) | draught (N) | seed spread (N) | seeds |", "|---|---|---|---|"]
        lines += ["| %.2f | %.1f | %.1f | %d |" % w for w in study["windows"]]
    seeds = study["default_seeds"]
    if len(seeds) >= 2:
        values = [r["draught_mean_N"] for r in seeds]
        mean, spread = statistics.mean(values), statistics.stdev(values)
        lines += ["", "Seeds: at the default point %d seeds give %.1f N with a spread of %.1f N; the "
                  "standard error of a mean over n seeds is %.1f N/√n (n = 2: %.1f N, 4: %.1f N)."
                  % (len(values), mean, spread, spread, spread / math.sqrt(2), spread / 2)]
    return lines


def preset_lines(study):
    """The presets of the decks, as presets.in gives them."""
    lines = ["", "Presets (`-var preset quick|default|converged` of the %s deck, written to `%s_soil/presets.in`): "
             "each sets the particle size, with the ball and wall springs ∝ d and the bond stiffnesses per area "
             "∝ 1/d of the values given for the default size (examples/common/preset.in)%s:" % (
                 study["soil"], study["soil"], "; the errors are against the finest run, so lower bounds"
                 if study["reference_is_finest"] else ""), "",
             "| preset | target | particle diameter (m) | error | ± | wall (s) | particles |",
             "|---|---|---|---|---|---|---|"]
    for name, target, row in presets(study):
        if row is None:
            lines.append("| %s | %.0f %% | no size within it in this study: the deck refuses the preset "
                         "| – | – | – | – |" % (name, 100 * target))
        else:
            lines.append("| %s | %.0f %% | %g | %.1f %% | %.1f %% | %.0f | %d |" % (
                name, 100 * target, row["value"], 100 * row["rel_error"], 100 * row["rel_error_bar"],
                row["wall_s"], row["particles"]))
    return lines


def preset_check_lines(study):
    """The presets run through the deck against the size runs they were chosen from."""
    checks = study["preset_checks"]
    if not checks:
        return []
    sizes = {r["value"]: r for r in study["rows"] if r["knob"] == "particleDiameter"}
    lines = ["", "The presets through the deck (`--var preset NAME` of `run_tillage.py`, the same seeds), against "
             "the size run they were chosen from (which set the stiffnesses itself, to 6 digits):", "",
             "| preset | d (m) | seeds | draught (N) | ± (N) | size run (N) | difference over its error | error "
             "| wall (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in checks:
        size = sizes[r["value"]]
        lines.append("| %s | %g | %d | %.1f | %.1f | %.1f | %.1f σ | %.1f %% | %.0f |" % (
            r["knob"].split()[1], r["value"], r["seeds"], r["draught_N"], r["error_N"], size["draught_N"],
            abs(r["draught_N"] - size["draught_N"]) / max(math.hypot(r["error_N"], size["error_N"]), 1e-9),
            100 * abs(r["draught_N"] - study["reference_N"]) / study["reference_N"], r["wall_s"]))
    return lines


def write_presets(path, study):
    """The soil's presets.in, read by examples/common/preset.in."""
    lines = ["# SPDX-License-Identifier: GPL-2.0-or-later",
             "# Generated by examples/accuracy_cost.py: edit that, not this (examples/ACCURACY.md).",
             "# The %s soil's resolution presets: presetDiameter_<name> (m) and" % study["soil"],
             "# presetSizeRatio_<name>, d over the decks' default size (examples/common/preset.in)."]
    for name, target, row in presets(study):
        if name == "default":
            continue
        if row is None:
            lines.append("# %s: no size within %.0f %% in the study" % (name, 100 * target))
            continue
        lines.append("# %s: %.1f %% from the reference, %.0f s on %d ranks, %d particles" % (
            name, 100 * row["rel_error"], row["wall_s"], study["identity"]["ranks"], row["particles"]))
        lines.append("variable presetDiameter_%s index %g" % (name, row["value"]))
        lines.append("variable presetSizeRatio_%s index %.10g" % (name, row["value"] / study["default_diameter"]))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return path


def study_section(study, files, budget, report_only):
    identity = study["identity"]
    members = [m for r in study["rows"] + study["preset_checks"] for m in r["members"]]
    lines = ["## %s soil" % study["soil"].capitalize(), "",
             "%d runs, their wall times adding up to %.0f min, keyed on the decks' digest %s and the build's %s "
             "(sha256, first 12 digits: examples/README.md, \"Accuracy and cost\", Cache)." % (
                 len(members), sum(m["wall_s"] for m in members) / 60.0, identity["decks"][:12],
                 identity["build"][:12]), ""]
    lines += reference_lines(study) + knob_lines(study) + cost_lines(study) + preset_lines(study)
    lines += preset_check_lines(study)
    lines += calibration_lines(study, CALIBRATION_RUNS)
    if study["skipped"]:
        why = ("not in the cache (`--report-only` runs nothing)" if report_only else
               "left out over the budget of %g min (predicted wall time from the cost law)" % budget)
        lines += ["", "Points %s: %s." % (why, ", ".join("%s = %g seed %d (%.0f s)" % s for s in study["skipped"]))]
    lines += ["", "![error against cost](accuracy/%s)" % os.path.basename(files["map"]),
              "![draught against particle size](accuracy/%s)" % os.path.basename(files["size"]), ""]
    return lines


def calibration_slope(soil, path):
    """(K_n*, dF/d ln K_n, UEE target) of the soil's last calibration round in
    calibration_runs.csv: K_n* the run nearest the target (as calibrate.py reports it), the
    slope fitted over the round's runs within a factor 2 of it (neighbouring runs alone
    are too close for the draught's noise), over all the round's runs where those are at one
    stiffness; None without runs on both sides of the target or at two stiffnesses."""
    if not os.path.exists(path):
        return None
    with open(path) as handle:
        rows = [r for r in csv.DictReader(handle) if r["soil"] == soil]
    if not rows:
        return None
    last = max(int(r["round"]) for r in rows)
    runs = sorted((float(r["ballNormalStiffness_N_m"]), float(r["draught_mean_N"]), float(r["uee_target_N"]))
                  for r in rows if int(r["round"]) == last)
    target = runs[0][2]
    if not (min(f for _, f, _ in runs) <= target <= max(f for _, f, _ in runs)):
        return None
    stiffness = min(runs, key=lambda run: abs(run[1] - target))[0]
    near = [(math.log(k), f) for k, f, _ in runs if 0.5 <= k / stiffness <= 2.0]
    if len({x for x, _ in near}) < 2:  # a statistical stop may leave one stiffness there
        near = [(math.log(k), f) for k, f, _ in runs]
    if len({x for x, _ in near}) < 2:
        return None
    return stiffness, line_fit(near)[0], target


def calibration_lines(study, calibration_csv):
    """How the calibrated K_n would move with each preset, estimated from the draught's
    slope against ln K_n at the calibration and the preset's draught against the default's."""
    found = calibration_slope(study["soil"], calibration_csv)
    chosen = [(name, row) for name, _, row in presets(study) if row is not None]
    default = next((row for name, row in chosen if name == "default"), None)
    if found is None or default is None:
        return ["", "How the calibrated K_n moves with the preset: no calibration of the %s soil that brackets "
                "its UEE target in `calibration/calibration_runs.csv`." % study["soil"]]
    stiffness, slope, target = found
    lines = ["", "How the calibrated K_n moves with the preset (an estimate, not a calibration per preset): "
             "K_n* = %.0f N/m at the default size, where the draught rises by %.0f N per e-fold of K_n "
             "(`calibration/calibration_runs.csv`, last round: K_n* its run nearest the UEE's %.0f N, the slope "
             "fitted over its runs within a factor 2 of K_n*). A preset "
             "whose draught is a fraction e above the default's at the decks' K_n, if it is so at K_n* too, "
             "needs K_n* · exp(−e·%.0f N / %.0f N) given for the default size (the preset scales it):"
             % (stiffness, slope, target, target, slope), "",
             "| preset | draught over the default's | K_n* to give (N/m, at 18 mm) |", "|---|---|---|"]
    for name, row in chosen:
        excess = row["draught_N"] / default["draught_N"] - 1
        lines.append("| %s | %+.1f %% | %.0f |" % (name, 100 * excess, stiffness * math.exp(-excess * target / slope)))
    return lines


def write_report(path, studies, options):
    cpu = soil_tools.cpu_model()
    lines = ["<!-- SPDX-License-Identifier: GPL-2.0-or-later -->",
             "<!-- Generated by examples/accuracy_cost.py: edit that, not this. -->",
             "# Accuracy and cost of the tillage scene", "",
             "Generated %s UTC on %s (%d cores, load average %.1f at the end) by" % (
                 datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), cpu, os.cpu_count() or 0,
                 os.getloadavg()[0]),
             "", "    python3 examples/accuracy_cost.py --soil %s --budget-minutes %g%s" % (
                 options.soil, options.budget_minutes,
                 "".join(" --" + name.replace("_", "-") for name in ("quick", "report_only", "publish")
                         if getattr(options, name))),
             "", "Particle size is varied with size-independent bulk properties (examples/README.md, "
             "\"Accuracy and cost\"): K_n ∝ d, bond stiffness per area ∝ 1/d, bond strengths in Pa and "
             "the bulk density unchanged. Wall times are whole runs (settling, bonding and cut) of "
             "`examples/run_tillage.py` on %d MPI ranks of a shared machine: compare them as ratios." % options.ranks,
             ""]
    finished = sorted(m["finished"] for study, _ in studies for r in study["rows"] for m in r["members"])
    if finished:
        lines += ["The runs finished between %s and %s (local time of the machine)." % (finished[0], finished[-1]), ""]
    for study, files in studies:
        lines += study_section(study, files, options.budget_minutes, options.report_only)
    lines += ["## Effects: what each costs", "",
              "From the effects benchmark (`tests/benchmarks/effects.sh`, examples/README.md \"Cost of each "
              "effect\"): an effect's cost beside what it changes in the coarse draught, to set against the "
              "errors above (an effect that changes the draught by less than the preset's error only costs "
              "time at that preset).", "", effects_section(),
              "## Where the paper's setting would lie", "",
              "Mak, Chen & Sadek (2012) do not give their particle size in what could be read of the paper. "
              "Were it known, d_p, their discretisation error would be the size curve's error at d_p, and "
              "their ball stiffness compares with the decks' as K_n·(18 mm/d_p) at 18 mm (the scaling of the "
              "presets). Until then the paper's calibrated K_n values (6e3 and 2e4 N/m) are read here as values "
              "at the decks' default size, which is an assumption, not a finding.", ""]
    kept = kept_sections(path)
    with open(path, "w") as handle:
        handle.write("\n".join(lines + ([""] + kept if kept else [])))


def file_lines(path):
    if not os.path.exists(path):
        return []
    with open(path) as handle:
        return handle.read().splitlines()


def section(lines, heading):
    """The section `heading` of a report's lines, up to the next second-level heading; []
    where none."""
    if heading not in lines:
        return []
    start = lines.index(heading)
    end = next((k for k in range(start + 1, len(lines)) if lines[k].startswith("## ")), len(lines))
    return lines[start:end]


def kept_sections(path):
    """The sections of an existing ACCURACY.md that other studies write (KEPT_SECTIONS), to
    be kept when this study rewrites the file; [] where none."""
    old = file_lines(path)
    return [line for heading in KEPT_SECTIONS for line in section(old, heading)]


def replace_section(path, heading, lines):
    """The section `heading` of the report at `path` replaced by `lines`, or added at its
    end; the rest of the file kept (for the studies that write one section each)."""
    old = file_lines(path)
    kept = section(old, heading)
    if kept:
        start = old.index(heading)
        new = old[:start] + lines + old[start + len(kept):]
    else:
        new = old + ([""] if old else []) + lines
    with open(path, "w") as handle:
        handle.write("\n".join(new).rstrip("\n") + "\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if "--calibrated" in argv:  # the calibrated presets' study, its own options
        import calibrated_presets
        return calibrated_presets.main([word for word in argv if word != "--calibrated"])
    parser = soil_tools.ArgumentParser(description=__doc__.split("\n\n")[0],
                                       formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--calibrated", action="store_true",
                        help="the study of calibrated presets instead (examples/calibrated_presets.py; its options)")
    parser.add_argument("--soil", required=True, choices=SOILS + ("both",))
    parser.add_argument("--budget-minutes", type=float, default=90.0, help="for each soil (default 90)")
    parser.add_argument("--quick", action="store_true",
                        help="the reduced scene, two sizes and two time steps (the test of the pipeline)")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=None, help="seeds per point (default 2, quick 1)")
    parser.add_argument("--default-seeds", type=int, default=5, help="seeds at the default point (default 5)")
    parser.add_argument("--launcher", help="liggghts-soil (default $SOIL_LAUNCHER, PATH, build/)")
    parser.add_argument("--output-dir", default=None,
                        help="where accuracy/, ACCURACY.md and <soil>_soil/presets.in go "
                             "(default examples/output/accuracy_report)")
    parser.add_argument("--publish", action="store_true",
                        help="write into examples/, replacing the committed ACCURACY.md, accuracy/ and the "
                             "presets.in the decks read (then the presets are also run through the decks)")
    parser.add_argument("--cache-dir", default=os.path.join(EXAMPLES_DIR, "output", "accuracy"))
    parser.add_argument("--report-only", action="store_true",
                        help="write the files from the cached runs only, running nothing")
    options = parser.parse_args(argv)
    if options.seeds is None:
        options.seeds = 1 if options.quick else 2
    if options.quick:
        options.default_seeds = min(options.default_seeds, options.seeds)
    if options.budget_minutes <= 0:
        raise soil_tools.SoilError("--budget-minutes must be > 0 (got %g)" % options.budget_minutes)
    if options.ranks < 1 or options.seeds < 1:
        raise soil_tools.SoilError("--ranks and --seeds must be >= 1")
    if options.publish and options.quick:
        raise soil_tools.SoilError("--publish with --quick would replace the shipped study and presets with the "
                                   "pipeline check's")
    options.output_dir = soil_tools.publish_folder(options.output_dir, DEFAULT_OUTPUT,
                                                   EXAMPLES_DIR if options.publish else None)
    options.default_wall = 10.0 if options.quick else 40.0
    folder = os.path.join(options.output_dir, "accuracy")
    os.makedirs(folder, exist_ok=True)
    studies = []
    for soil in (SOILS if options.soil == "both" else (options.soil,)):
        started = time.time()
        records, skipped, runner = run_study(soil, options, print,
                                             started + STUDY_SHARE * 60.0 * options.budget_minutes)
        if not records:
            raise soil_tools.SoilError("%s: no run fitted in the budget" % soil)
        study = analyse(soil, records, skipped, runner.identity)
        write_presets(presets_path(soil, options.output_dir), study)
        # The decks read examples/: the presets are checked through them only when published there.
        if options.publish:
            checks, skipped_checks = run_preset_checks(runner, study, started + 60.0 * options.budget_minutes,
                                                       options, print)
            study["preset_checks"] = grouped(checks)
            study["skipped"] += skipped_checks
        write_runs_csv(os.path.join(folder, "%s_runs.csv" % soil),
                       records + [m for r in study["preset_checks"] for m in r["members"]], study["reference_N"])
        studies.append((study, plot(study, folder)))
    write_report(os.path.join(options.output_dir, "ACCURACY.md"), studies, options)
    print("wrote %s and %s" % (os.path.join(options.output_dir, "ACCURACY.md"), folder))
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("accuracy_cost.py", main))
