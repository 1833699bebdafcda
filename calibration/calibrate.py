#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibrates the ball normal stiffness K_n (N/m, PFC ball value) of the tillage
deck until its steady-state DEM draught matches the Universal Earthmoving
Equation, as Mak, Chen & Sadek (2012) did.

Method: evaluate the draught on a log-spaced bracket of K_n (runs in parallel),
check that the response is monotonic, then find the root of
log(draught / target) in log K_n with a safeguarded secant (Illinois) step until
the draught is within the tolerance of the target. Every finished run is cached
by its inputs, the decks, the drivers, the build and the number of MPI ranks
(calibration/README.md, "Cache"), so an interrupted calibration resumes and a
repeated one reproduces its result without running again."""
import argparse
import concurrent.futures
import csv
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

    def __init__(self, soil, options):
        self.soil = soil
        self.options = options
        # A changed deck, driver or build, or another rank count, is a new run.
        decks = sorted(glob.glob(os.path.join(run_tillage.COMMON_DIR, "*.in"))) + \
            [run_tillage.soil_file(soil), run_tillage.__file__, soil_tools.__file__]
        launcher = soil_tools.find_tool("launcher", options.launcher)
        self.settings = {"variables": dict(options.var), "reduced": options.reduced,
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
        variables = dict(self.options.var)
        variables["ballNormalStiffness"] = "%.6e" % stiffness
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


def find_stiffness(runs, target, options):
    """Bracket, check monotonicity, then Illinois steps in log K_n."""
    low, high = math.log(options.bracket[0]), math.log(options.bracket[1])
    points = [math.exp(low + (high - low) * k / (options.bracket_points - 1))
              for k in range(options.bracket_points)]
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
    os.makedirs(options.output_dir, exist_ok=True)
    runs_csv = os.path.join(options.output_dir, "calibration_runs.csv")
    with open(runs_csv, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["soil", "ballNormalStiffness_N_m", "draught_mean_N", "draught_std_N",
                         "uee_target_N", "wall_time_s", "cached"])
        for summary in summaries:
            for stiffness in sorted(summary["runs"].results):
                r = summary["runs"].results[stiffness]
                writer.writerow([summary["soil"], "%.6g" % stiffness, "%.4f" % r["draught_mean_N"],
                                 "%.4f" % r["draught_std_N"], "%.4f" % summary["target"],
                                 "%.1f" % r["wall_time_s"], int(r["cached"])])
    plot = os.path.join(options.output_dir, "draught_vs_stiffness.png")
    if any(summary["runs"].results for summary in summaries):
        plot_calibration.main(runs_csv, plot)
    return runs_csv, plot


def machine_description():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores, %s" % (model, os.cpu_count(), platform.platform())


def write_results(summaries, options, runs_csv, plot, wall_time):
    lines = ["# Calibration results", "",
             "Generated by `calibration/calibrate.py` on %s; do not edit by hand."
             % datetime.date.today().isoformat(), "",
             "Command: `%s`" % " ".join(sys.argv), "",
             "Machine: %s. Wall time: %.0f s (%.1f min) with %d jobs of %d MPI rank(s)."
             % (machine_description(), wall_time, wall_time / 60, options.jobs, options.ranks), "",
             "| soil | UEE target draught (N, %s model) | K_n* (N/m) | DEM draught at K_n* (N) | paper K_n (N/m) | outcome |"
             % options.model, "|---|---|---|---|---|---|"]
    for s in summaries:
        if s["stiffness"] is None:
            lines.append("| %s | %.1f | – | – | %.0f | %s |" % (s["soil"], s["target"], PAPER_STIFFNESS[s["soil"]], s["outcome"]))
        else:
            draught = s["runs"].results[s["stiffness"]]["draught_mean_N"]
            lines.append("| %s | %.1f | %.4g | %.1f | %.0f | %s |"
                         % (s["soil"], s["target"], s["stiffness"], draught, PAPER_STIFFNESS[s["soil"]], s["outcome"]))
    lines += ["", "Inputs: the decks' defaults (`examples/README.md`) with these overrides: %s%s."
              % (json.dumps(dict(options.var)) if options.var else "none",
                 "; reduced scene" if options.reduced else ""),
              "Tolerance %.0f%% of the target; bracket %g..%g N/m (%d points)."
              % (100 * options.tolerance, options.bracket[0], options.bracket[1], options.bracket_points),
              "", "Every run: `%s`; plot: `%s`." % (os.path.relpath(runs_csv, os.path.dirname(os.path.abspath(options.results))),
                                                  os.path.relpath(plot, os.path.dirname(os.path.abspath(options.results)))), ""]
    with open(options.results, "w") as handle:
        handle.write("\n".join(lines))


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--soil", choices=["coarse", "fine", "both"], default="both")
    parser.add_argument("--model", choices=["narrow", "wide"], default="narrow",
                        help="UEE model of the target draught (default narrow: McKyes-Ali crescents)")
    parser.add_argument("--jobs", type=int, default=2, help="DEM runs at once (default 2)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks per run (default 1)")
    parser.add_argument("--bracket", type=float, nargs=2, default=[1.0e3, 1.0e5], metavar=("LOW", "HIGH"),
                        help="K_n bracket in N/m (default 1e3 1e5)")
    parser.add_argument("--bracket-points", type=int, default=4, help="log-spaced K_n values first run (>= 2)")
    parser.add_argument("--tolerance", type=float, default=0.02, help="relative draught tolerance (default 0.02)")
    parser.add_argument("--max-iterations", type=int, default=8)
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
    return options


def main(argv):
    options = parse_arguments(argv)
    started = time.time()
    soils = ["coarse", "fine"] if options.soil == "both" else [options.soil]
    # Every soil's inputs and tools are checked before the first DEM run.
    targets = {soil: uee_target(soil, options) for soil in soils}
    summaries = []
    for soil in soils:
        runs = DraughtRuns(soil, options)
        target = float("nan")
        try:
            if isinstance(targets[soil], str):
                raise CalibrationError("no UEE target for the %s soil: %s" % (soil, targets[soil]))
            target = targets[soil]
            print("%s soil: UEE %s-tool draught target %.2f N" % (soil, options.model, target), flush=True)
            stiffness, outcome = find_stiffness(runs, target, options)
            print("%s soil: K_n* = %.4g N/m (%s; paper: %.0f N/m)" % (soil, stiffness, outcome, PAPER_STIFFNESS[soil]))
        except CalibrationError as failure:
            stiffness, outcome = None, "not calibrated: %s" % failure
            print("%s soil: %s" % (soil, outcome))
        summaries.append({"soil": soil, "target": target, "runs": runs, "stiffness": stiffness, "outcome": outcome})
    runs_csv, plot = write_outputs(summaries, options)
    write_results(summaries, options, runs_csv, plot, time.time() - started)
    print("wrote %s, %s, %s" % (runs_csv, plot, options.results))
    return 0 if all(s["stiffness"] is not None for s in summaries) else 1


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("calibrate.py", main))
