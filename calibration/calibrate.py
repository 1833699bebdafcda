#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibrates the tillage deck in two stages. The shear stage (shear_stage.py)
chooses the rolling resistance and bond strength scale so that the virtual
direct shear of the bin's material recovers the soil's input friction angle and
cohesion. The draught stage calibrates the ball normal stiffness K_n (N/m, PFC
ball value) until the steady-state DEM draught matches the Universal Earthmoving
Equation, as Mak, Chen & Sadek (2012) did. With --stage both the two repeat
until a shear stage keeps the parameters it started from (calibration/README.md).

Draught stage: evaluate the draught on a log-spaced bracket of K_n (runs in parallel),
check that the response is monotonic, then find the root of
log(draught / target) in log K_n with a safeguarded secant (Illinois) step until
the draught is within the tolerance of the target. Every finished run is cached
by its inputs, the decks, the drivers, the build and the number of MPI ranks
(calibration/README.md, "Cache"), so an interrupted calibration resumes and a
repeated one reproduces its result without running again."""
import argparse
import concurrent.futures
import datetime
import glob
import hashlib
import json
import math
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import run_tillage  # noqa: E402  (the tillage driver, examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

import plot_calibration  # noqa: E402
import shear_stage  # noqa: E402  (calibration/shear_stage.py)

PAPER_STIFFNESS = plot_calibration.PAPER_STIFFNESS


class CalibrationError(soil_tools.SoilError):
    """A soil that could not be calibrated: reported in RESULTS.md, exit status 1."""

    def __init__(self, message):
        super().__init__(message, soil_tools.RUN_FAILURE)


def cache_key(soil, stiffness, settings):
    text = json.dumps({"soil": soil, "ballNormalStiffness": "%.6e" % stiffness,
                       "settings": settings}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class DraughtRuns:
    """DEM draught as a function of K_n for one soil, cached on disk."""

    def __init__(self, soil, options, variables):
        self.soil = soil
        self.options = options
        self.variables = dict(variables)
        # A changed deck, driver or build, or another rank count, is a new run.
        decks = sorted(glob.glob(os.path.join(run_tillage.COMMON_DIR, "*.in"))) + \
            [run_tillage.soil_file(soil), run_tillage.soil_file(soil, "presets.in"), run_tillage.__file__,
             soil_tools.__file__]
        launcher = soil_tools.find_tool("launcher", options.launcher)
        self.settings = {"variables": self.variables, "reduced": options.reduced,
                         "ranks": options.ranks, "decks": soil_tools.file_digest(decks),
                         "build": soil_tools.build_digest(launcher)}
        self.cache_dir = os.path.join(options.cache_dir, soil)
        os.makedirs(self.cache_dir, exist_ok=True)
        self.results = {}

    def cached(self, stiffness):
        path = os.path.join(self.cache_dir, cache_key(self.soil, stiffness, self.settings) + ".json")
        if os.path.exists(path):
            with open(path) as handle:
                return json.load(handle)
        return None

    def run_one(self, stiffness):
        record = self.cached(stiffness)
        if record is not None:
            record["cached"] = True
            return record
        key = cache_key(self.soil, stiffness, self.settings)
        variables = dict(self.variables, ballNormalStiffness="%.6e" % stiffness)
        started = time.time()
        try:
            case = run_tillage.run_case(self.soil, variables, ranks=self.options.ranks,
                                        reduced=self.options.reduced,
                                        output_dir=os.path.join(self.cache_dir, key),
                                        cache_dir=os.path.join(self.options.cache_dir, "bins"),
                                        launcher=self.options.launcher, blade=self.options.blade,
                                        uee=self.options.uee, report=lambda *_: None)
        except soil_tools.SoilError as failure:
            raise CalibrationError("run at K_n = %g N/m failed: %s" % (stiffness, failure))
        record = {"soil": self.soil, "ballNormalStiffness_N_m": stiffness,
                  "draught_mean_N": case["draught_mean_N"], "draught_std_N": case["draught_std_N"],
                  "wall_time_s": time.time() - started, "cached": False}
        if not (record["draught_mean_N"] > 0 and math.isfinite(record["draught_mean_N"])):
            raise CalibrationError("run at K_n = %g N/m gave draught %r" % (stiffness, record["draught_mean_N"]))
        with open(os.path.join(self.cache_dir, key + ".json"), "w") as handle:
            json.dump(record, handle, indent=1)
        return record

    def evaluate(self, stiffnesses):
        """Runs the K_n values not yet known, options.jobs at a time."""
        todo = [k for k in stiffnesses if k not in self.results]
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.options.jobs) as pool:
            for stiffness, record in zip(todo, pool.map(self.run_one, todo)):
                self.results[stiffness] = record
                print("  %s: K_n = %9.4g N/m -> draught %8.2f N (std %.2f)%s"
                      % (self.soil, stiffness, record["draught_mean_N"], record["draught_std_N"],
                         " [cached]" if record["cached"] else ""), flush=True)
        return [self.results[k]["draught_mean_N"] for k in stiffnesses]


def find_stiffness(runs, target, options, bracket, bracket_points):
    """Bracket, check monotonicity, then Illinois steps in log K_n."""
    low, high = math.log(bracket[0]), math.log(bracket[1])
    points = [math.exp(low + (high - low) * k / (bracket_points - 1)) for k in range(bracket_points)]
    draughts = runs.evaluate(points)
    increasing = all(b > a for a, b in zip(draughts, draughts[1:]))
    decreasing = all(b < a for a, b in zip(draughts, draughts[1:]))
    if not (increasing or decreasing):
        raise CalibrationError("draught is not monotonic in K_n over the bracket: %s"
                               % ", ".join("%.4g N/m: %.2f N" % p for p in zip(points, draughts)))
    residual = [math.log(d / target) for d in draughts]
    for k, r in enumerate(residual):
        if abs(r) <= math.log1p(options.tolerance):
            return points[k], "bracket point"
    crossing = [k for k in range(len(points) - 1) if residual[k] * residual[k + 1] < 0]
    if not crossing:
        raise CalibrationError("no bracket: draught %.2f..%.2f N over K_n %.4g..%.4g N/m does not "
                               "reach the UEE target %.2f N" % (min(draughts), max(draughts),
                                                                points[0], points[-1], target))
    k = crossing[0]
    a, b = math.log(points[k]), math.log(points[k + 1])
    fa, fb = residual[k], residual[k + 1]
    for _ in range(options.max_iterations):
        c = b - fb * (b - a) / (fb - fa)
        fc = math.log(runs.evaluate([math.exp(c)])[0] / target)
        if abs(fc) <= math.log1p(options.tolerance):
            return math.exp(c), "converged"
        if fc * fb < 0:
            a, fa = b, fb
        else:
            fa *= 0.5  # Illinois: halve the retained end so it cannot stall
        b, fb = c, fc
    raise CalibrationError("no convergence to %.0f%% in %d iterations"
                           % (100 * options.tolerance, options.max_iterations))


def uee_target(soil, options):
    """The UEE draught (N) for the soil and tool the DEM runs use, or soil-uee's
    message where the inputs are outside the UEE; bad --var input or a missing tool
    is a SoilError (exit status 2)."""
    given, classes = run_tillage.case_inputs(soil, dict(options.var), options.ranks, options.reduced)
    uee = soil_tools.find_tool("uee", options.uee)
    return run_tillage.uee_draughts(uee, classes, given)[options.model]


def write_outputs(summaries, options):
    """calibration_runs.csv and its plot; with a shear stage, calibration_shear_runs.csv
    and the envelope plot. Returns the paths written."""
    os.makedirs(options.output_dir, exist_ok=True)
    paths = {"runs_csv": os.path.join(options.output_dir, "calibration_runs.csv"),
             "plot": os.path.join(options.output_dir, "draught_vs_stiffness.png")}
    rows = []
    for summary in summaries:
        for number, stage in enumerate(summary["rounds"], 1):
            runs = stage.get("draught")
            for stiffness in sorted(runs.results) if runs else ():
                r = runs.results[stiffness]
                rows.append([summary["soil"], number, runs.variables.get("ballFrictionCoefficient", ""),
                             runs.variables.get("rollingFrictionCoefficient", ""),
                             runs.variables.get("bondStrengthScale", ""), "%.6g" % stiffness,
                             "%.4f" % r["draught_mean_N"], "%.4f" % r["draught_std_N"], "%.4f" % summary["target"],
                             "%.1f" % r["wall_time_s"], int(r["cached"])])
    soil_tools.write_csv(paths["runs_csv"], ["soil", "round", "ballFrictionCoefficient", "rollingFrictionCoefficient",
                                  "bondStrengthScale",
                                  "ballNormalStiffness_N_m", "draught_mean_N", "draught_std_N", "uee_target_N",
                                  "wall_time_s", "cached"], rows)
    if rows:
        plot_calibration.main(paths["runs_csv"], paths["plot"])
    else:
        del paths["plot"]
    shear_rows = []
    for summary in summaries:
        for number, stage in enumerate(summary["rounds"], 1):
            for evaluation, record in enumerate(stage.get("shear_records", ()), 1):
                v = record["variables"]
                phi, c = record["friction_angle_deg"], record["cohesion_Pa"]
                shear_rows.append([summary["soil"], number, evaluation, v.get("ballNormalStiffness", ""),
                                   v.get("ballFrictionCoefficient", ""), v.get("rollingFriction", ""), v.get("rollingFrictionCoefficient", ""),
                                   v.get("bondStrengthScale", ""), "%.3f" % phi["dem"], "%.3f" % phi["ci95_low"],
                                   "%.3f" % phi["ci95_high"], "%.1f" % c["dem"], "%.1f" % c["ci95_low"],
                                   "%.1f" % c["ci95_high"], "%.4f" % record["fit_r_squared_lowest"],
                                   "%.1f" % record["wall_time_s"], int(record["cached"])])
    if shear_rows:
        paths["shear_csv"] = os.path.join(options.output_dir, "calibration_shear_runs.csv")
        paths["envelopes"] = os.path.join(options.output_dir, "shear_envelopes.png")
        soil_tools.write_csv(paths["shear_csv"], ["soil", "round", "evaluation", "ballNormalStiffness_N_m",
                                       "ballFrictionCoefficient", "rollingFriction",
                                       "rollingFrictionCoefficient", "bondStrengthScale", "friction_angle_deg",
                                       "friction_angle_ci95_low", "friction_angle_ci95_high", "cohesion_Pa",
                                       "cohesion_ci95_low", "cohesion_ci95_high", "fit_r_squared_lowest",
                                       "wall_time_s", "cached"], shear_rows)
        plot_calibration.envelopes([(s["soil"], s["shear_before"], s["shear_after"]) for s in summaries
                                    if s.get("shear_before")], paths["envelopes"])
    return paths


def machine_description():
    return "%s, %d cores, %s" % (soil_tools.cpu_model(), os.cpu_count(), platform.platform())


def micro_parameters(summary, options):
    """The final deck values of one soil, for RESULTS.md."""
    given, classes = run_tillage.case_inputs(summary["soil"], summary["variables"], options.ranks, options.reduced)

    def value(name):
        return run_tillage.effective_value(classes, given, name)
    phi = float(value("soilFrictionAngle"))
    friction = shear_stage.particle_friction(classes, given)
    cohesion = float(value("soilCohesion")) * float(value("bondStrengthScale"))
    rolling = value("rollingFriction")
    stiffness = summary["stiffness"]
    return [("K_n, ball normal stiffness (N/m)", "%.4g" % stiffness if stiffness else "– (%s)" % value("ballNormalStiffness")),
            ("K_s/K_n (-)", value("ballStiffnessRatio")), ("particle friction coefficient (-)", "%.4g" % friction),
            ("rolling resistance", "%s, mu_r = %s" % (rolling, value("rollingFrictionCoefficient"))
             if rolling != "none" else "none"),
            ("bond normal / shear stiffness (Pa/m)", "%s / %s" % (value("bondNormalStiffness"), value("bondShearStiffness"))),
            ("bond radius multiplier (-)", value("bondRadiusMultiplier")),
            # The strengths themselves are the model's: the rule makes them from c x scale and phi.
            ("bond strength rule (src_extension/README.md)", value("bondStrengthRule")),
            ("bond strength scale (-)", value("bondStrengthScale")),
            ("bond cohesion c x scale (Pa)", "%.0f" % cohesion), ("bond friction angle phi (deg)", "%g" % phi),
            ("local damping (-)", value("localDamping"))]


def shear_line(record):
    phi, c = record["friction_angle_deg"], record["cohesion_Pa"]
    return ("phi %.1f deg [%.1f, %.1f], c %.2f kPa [%.2f, %.2f], lowest R^2 %.3f"
            % (phi["dem"], phi["ci95_low"], phi["ci95_high"], c["dem"] / 1e3, c["ci95_low"] / 1e3,
               c["ci95_high"] / 1e3, record["fit_r_squared_lowest"]))


def write_results(summaries, options, paths, wall_time):
    here = os.path.dirname(os.path.abspath(options.results))
    lines = ["# Calibration results", "",
             "Generated by `calibration/calibrate.py` on %s; do not edit by hand."
             % datetime.date.today().isoformat(), "",
             "Command: `%s`" % " ".join(sys.argv), "",
             "Machine: %s. Wall time: %.0f s (%.1f min) with %d jobs of %d MPI rank(s), direct shears on %d."
             % (machine_description(), wall_time, wall_time / 60, options.jobs, options.ranks, options.shear_ranks), "",
             "| soil | UEE target draught (N, %s model) | K_n* (N/m) | DEM draught at K_n* (N) | paper K_n (N/m) | outcome |"
             % options.model, "|---|---|---|---|---|---|"]
    for s in summaries:
        if s["stiffness"] is None:
            lines.append("| %s | %.1f | – | – | %.0f | %s |" % (s["soil"], s["target"], PAPER_STIFFNESS[s["soil"]], s["outcome"]))
        else:
            lines.append("| %s | %.1f | %.4g | %.1f | %.0f | %s |" % (s["soil"], s["target"], s["stiffness"], s["draught"],
                                                                    PAPER_STIFFNESS[s["soil"]], s["outcome"]))
    if any(s.get("shear_before") for s in summaries):
        lines += ["", "## Direct shear of the bin's material", "",
                  "Input c and phi beside the DEM's (mean over %d specimens, 95%% interval), before the shear "
                  "stage (the decks' values) and after it; tolerance %.1f deg and %.0f%%."
                  % (options.shear_specimens, options.phi_tolerance, 100 * options.cohesion_tolerance), "",
                  "| soil | input | before | after | shear stage |", "|---|---|---|---|---|"]
        for s in summaries:
            if s.get("shear_before"):
                targets = s["shear_targets"]
                lines.append("| %s | phi %.1f deg, c %.2f kPa | %s | %s | %s |"
                             % (s["soil"], targets["phi"], targets["c"] / 1e3, shear_line(s["shear_before"]),
                                shear_line(s["shear_after"]), s["shear_outcome"]))
    lines += ["", "## Micro-parameters", "", "| parameter | " + " | ".join(s["soil"] for s in summaries) + " |",
              "|---|" + "---|" * len(summaries)]
    tables = [micro_parameters(s, options) for s in summaries]
    for row in range(len(tables[0])):
        lines.append("| %s | %s |" % (tables[0][row][0], " | ".join(t[row][1] for t in tables)))
    lines += ["", "Inputs: the decks' defaults (`examples/README.md`) with these overrides: %s%s."
              % (json.dumps(dict(options.var)) if options.var else "none", "; reduced scene" if options.reduced else ""),
              "Draught tolerance %.0f%% of the target; first bracket %g..%g N/m (%d points)."
              % (100 * options.tolerance, options.bracket[0], options.bracket[1], options.bracket_points), ""]
    files = ["`%s`" % os.path.relpath(paths[k], here) for k in ("runs_csv", "plot", "shear_csv", "envelopes") if k in paths]
    lines += ["Files: %s." % ", ".join(files), ""]
    with open(options.results, "w") as handle:
        handle.write("\n".join(lines))


def shear_round(soil, number, shear_runs, variables, start, summary, stage, options):
    """The shear stage of round `number`, recorded in stage and summary."""
    first = len(shear_runs.history)
    found = shear_stage.shear_stage(shear_runs, variables, options, start)
    stage["shear_records"] = shear_runs.history[first:]
    summary.setdefault("shear_before", stage["shear_records"][0])
    summary.update(shear_after=stage["shear_records"][-1], shear_targets=found["targets"],
                   shear_outcome="%s (round %d)" % (found["outcome"], number))
    print("%s soil, round %d: shear stage %s: %s, strength scale %.4g"
          % (soil, number, found["outcome"], found["settings"], found["scale"]), flush=True)
    if not found["usable"]:
        raise CalibrationError("shear stage: %s" % found["outcome"])
    return found


def draught_round(soil, number, target, variables, stiffness, summary, stage, options):
    """The K_n stage of round `number` from the last K_n* (None: the first round);
    returns the new K_n*."""
    draught_variables = {k: v for k, v in variables.items() if k != "ballNormalStiffness"}
    runs = DraughtRuns(soil, options, draught_variables)
    stage["draught"] = runs
    print("%s soil, round %d: UEE %s-tool draught target %.2f N" % (soil, number, options.model, target), flush=True)
    if stiffness is None:
        bracket, points = options.bracket, options.bracket_points
    else:  # later rounds: around the last K_n*
        bracket, points = (stiffness / options.round_bracket, stiffness * options.round_bracket), 2
    stiffness, how = find_stiffness(runs, target, options, bracket, points)
    summary.update(stiffness=stiffness, draught=runs.results[stiffness]["draught_mean_N"])
    summary["outcome"] = "%s (round %d)" % (how, number)
    print("%s soil: K_n* = %.4g N/m (%s; paper: %.0f N/m)" % (soil, stiffness, how, PAPER_STIFFNESS[soil]))
    return stiffness


def calibrate_soil(soil, target, options):
    """The stages of one soil (options.stage) and their rounds; the summary of RESULTS.md."""
    summary = {"soil": soil, "target": target, "rounds": [], "stiffness": None, "draught": None}
    shear_runs = shear_stage.ShearRuns(soil, options) if options.stage != "draught" else None
    variables = dict(options.var)
    stiffness = shear_gap = None
    complete = None  # the last round whose draught stage ended: (round, K_n*, draught, its values)
    start = (0.0, 1.0)  # the shear stage's friction knob and strength scale: the deck's values
    try:
        if isinstance(target, str):
            raise CalibrationError("no UEE target for the %s soil: %s" % (soil, target))
        for number in range(1, options.rounds + 1):
            stage = {}
            summary["rounds"].append(stage)
            if shear_runs:
                found = shear_round(soil, number, shear_runs, variables, start, summary, stage, options)
                start = (found["knob"], found["scale"])
                # phi out of reach: the draught stage goes on with the best phi and the c found.
                shear_gap = None if found["converged"] else "shear stage: " + found["outcome"]
                variables = found["variables"]
                if number > 1 and not found["moved"]:
                    summary["outcome"] = "converged: the shear stage of round %d kept its parameters" % number
                    break
            if options.stage == "shear":
                summary["outcome"] = "shear stage only"
                break
            stiffness = draught_round(soil, number, target, variables, stiffness, summary, stage, options)
            variables = dict(variables, ballNormalStiffness="%.6e" % stiffness)
            complete = (number, stiffness, summary["draught"], variables)
            if options.stage == "draught":
                break
        else:
            if options.stage == "both":
                summary["outcome"] = ("not converged by the stopping rule in %d round(s) (no later shear stage "
                                      "kept its start): K_n* %s" % (options.rounds, summary["outcome"]))
        if shear_gap:
            summary["outcome"] = "not calibrated in full: %s; %s" % (shear_gap, summary["outcome"])
    except (CalibrationError, shear_stage.ShearStageError) as failure:
        # One line for the table: a failed run's message carries LIGGGHTS' screen lines.
        summary["outcome"] = "not calibrated: %s" % " / ".join(str(failure).splitlines())
        summary["stiffness"] = summary["draught"] = None
        if complete:  # what the last whole round found, with the values it was found with
            number, summary["stiffness"], summary["draught"], variables = complete
            summary["outcome"] += "; K_n* and the values shown are round %d's" % number
        print("%s soil: %s" % (soil, summary["outcome"]))
    summary["variables"] = variables  # the last values either stage chose
    summary["calibrated"] = not summary["outcome"].startswith("not") and (options.stage == "shear" or
                                                                          summary["stiffness"] is not None)
    return summary


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--soil", choices=["coarse", "fine", "both"], default="both")
    parser.add_argument("--stage", choices=["shear", "draught", "both"], default="both",
                        help="shear: direct-shear stage only; draught: K_n stage only; both (default): both, repeated")
    parser.add_argument("--model", choices=["narrow", "wide"], default="narrow",
                        help="UEE model of the target draught (default narrow: McKyes-Ali crescents)")
    parser.add_argument("--jobs", type=int, default=2, help="DEM runs at once (default 2)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks per run (default 1)")
    parser.add_argument("--bracket", type=float, nargs=2, default=[1.0e3, 1.0e5], metavar=("LOW", "HIGH"),
                        help="K_n bracket in N/m (default 1e3 1e5)")
    parser.add_argument("--bracket-points", type=int, default=4, help="log-spaced K_n values first run (>= 2)")
    parser.add_argument("--round-bracket", type=float, default=1.5,
                        help="later rounds bracket K_n* / F .. K_n* x F, 2 points (default 1.5)")
    parser.add_argument("--tolerance", type=float, default=0.02, help="relative draught tolerance (default 0.02)")
    parser.add_argument("--max-iterations", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=3, help="most shear + draught rounds of --stage both (default 3)")
    parser.add_argument("--rolling-model", choices=shear_stage.ROLLING_MODELS, default="epsd2",
                        help="rolling resistance the shear stage sets (default epsd2)")
    parser.add_argument("--rolling-max", type=float, default=0.5,
                        help="largest rolling resistance mu_r of the shear stage, in (0, 1] (default 0.5)")
    parser.add_argument("--friction-min", type=float, default=0.1,
                        help="smallest particle friction of the shear stage, >= 0 (default 0.1)")
    parser.add_argument("--phi-tolerance", type=float, default=2.0, help="friction angle tolerance, deg (default 2)")
    parser.add_argument("--cohesion-tolerance", type=float, default=0.1, help="relative cohesion tolerance (default 0.1)")
    parser.add_argument("--shear-evaluations", type=int, default=8, help="most direct shears per shear stage (default 8)")
    parser.add_argument("--shear-specimens", type=int, default=2, help="specimens per direct shear (>= 2, default 2)")
    parser.add_argument("--shear-ranks", type=int, default=2, help="MPI ranks of a direct shear (default 2)")
    parser.add_argument("--shear-scene", choices=["tillage", "small"], default="tillage",
                        help="direct-shear sample (default tillage; small: the test suite's)")
    parser.add_argument("--reduced", action="store_true", help="the reduced scene of the test suite")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                        help="deck variable override (SI units), repeatable")
    parser.add_argument("--launcher", default=None, help="liggghts-soil (default: build/ or PATH)")
    parser.add_argument("--blade", default=None, help="soil-blade (default: build/ or PATH)")
    parser.add_argument("--uee", default=None, help="soil-uee (default: build/ or PATH)")
    parser.add_argument("--cache-dir", default=os.path.join(HERE, "runs"))
    parser.add_argument("--output-dir", default=HERE)
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    options = parser.parse_args(argv)
    if options.bracket_points < 2 or not (0 < options.bracket[0] < options.bracket[1]):
        parser.error("--bracket needs 0 < LOW < HIGH and --bracket-points >= 2")
    if not (0 < options.tolerance < 1) or options.jobs < 1 or options.ranks < 1:
        parser.error("--tolerance must be in (0, 1); --jobs and --ranks >= 1")
    if not (0 < options.rolling_max <= 1 and options.friction_min >= 0):
        parser.error("--rolling-max must be in (0, 1] and --friction-min >= 0")
    if not (options.phi_tolerance > 0 and 0 < options.cohesion_tolerance < 1):
        parser.error("--phi-tolerance must be > 0 deg and --cohesion-tolerance in (0, 1)")
    if options.shear_evaluations < 2 or options.shear_specimens < 2 or options.shear_ranks < 1 or options.rounds < 1:
        parser.error("--shear-evaluations and --shear-specimens must be >= 2, --shear-ranks and --rounds >= 1")
    if not options.round_bracket > 1:
        parser.error("--round-bracket must be > 1")
    return options


def main(argv):
    options = parse_arguments(argv)
    started = time.time()
    soils = ["coarse", "fine"] if options.soil == "both" else [options.soil]
    # Every soil's inputs and tools are checked before the first DEM run.
    targets = {soil: uee_target(soil, options) for soil in soils}
    if options.stage != "draught":
        for soil in soils:
            shear_stage.direct_shear_arguments(soil, dict(options.var), options)
    summaries = [calibrate_soil(soil, targets[soil], options) for soil in soils]
    paths = write_outputs(summaries, options)
    write_results(summaries, options, paths, time.time() - started)
    print("wrote %s" % ", ".join(sorted(paths.values()) + [options.results]))
    return 0 if all(s["calibrated"] for s in summaries) else 1


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("calibrate.py", main))
