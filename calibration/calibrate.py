#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibrates the tillage deck's ball normal stiffness K_n (N/m, PFC ball value)
against the Universal Earthmoving Equation, as Mak, Chen & Sadek (2012) did, then
checks the calibrated soil in the virtual direct shear: its c and phi with their
95% intervals beside the inputs (reported, not fitted).

The K_n stage (draught_stage.py) runs each candidate K_n at several particle seeds
side by side and stops when the UEE target lies within the standard error of the
candidate's mean draught; the next candidate is a Newton step on ln K_n with the
slope of the runs so far. --preset calibrates at that preset's particle size.
--stage shear and --stage both run the older shear stage (shear_stage.py) alone or
in rounds with the K_n stage. Every run is cached by its inputs, the decks, the
drivers, the build and the number of MPI ranks, so an interrupted calibration
resumes and a repeated one reproduces its result without running again. Outputs go
to --output-dir (default examples/output/calibration); --publish replaces the
committed calibration/RESULTS.md, its CSV files and plots, and writes K_n* where the
decks read it (examples/<soil>_soil/calibrated.in). calibration/README.md."""
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import run_tillage  # noqa: E402  (the tillage driver, examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

import draught_stage  # noqa: E402  (calibration/draught_stage.py)
import report  # noqa: E402  (calibration/report.py)
import shear_stage  # noqa: E402  (calibration/shear_stage.py)
from draught_stage import CalibrationError  # noqa: E402

PRESETS = ("quick", "default", "converged")
DEFAULT_OUTPUT = os.path.join(ROOT, "examples", "output", "calibration")


def uee_target(soil, options):
    """The UEE draught (N) for the soil and tool the DEM runs use, or soil-uee's
    message where the inputs are outside the UEE; bad --var input or a missing tool
    is a SoilError (exit status 2)."""
    given, classes = run_tillage.case_inputs(soil, dict(options.var), options.ranks, options.reduced)
    uee = soil_tools.find_tool("uee", options.uee)
    return run_tillage.uee_draughts(uee, classes, given)[options.model]


def start_stiffness(soil, options):
    """Where the K_n stage starts: --start, else the deck's K_n (the paper's)."""
    if options.start is not None:
        return options.start
    given, classes = run_tillage.case_inputs(soil, dict(options.var), options.ranks, options.reduced)
    return float(run_tillage.effective_value(classes, given, "ballNormalStiffness"))


def draught_round(soil, number, target, variables, start, summary, stage, options):
    """The K_n stage of round `number` from `start` (N/m); returns K_n*."""
    draught_variables = {k: v for k, v in variables.items() if k != "ballNormalStiffness"}
    runs = draught_stage.DraughtRuns(soil, options, draught_variables)
    stage["draught"] = runs
    print("%s soil%s: UEE %s-tool draught target %.2f N; K_n from %.5g N/m, %d seeds a candidate"
          % (soil, ", round %d" % number if options.stage == "both" else "", options.model, target, start,
             options.seeds), flush=True)
    found = draught_stage.search_stiffness(lambda points: runs.evaluate(points), target, start, options.bracket,
                                           options.seeds, options.max_iterations, options.tolerance)
    stage["search"] = found
    summary.update(stiffness=found["stiffness"], draught=found["draught"], search=found,
                   outcome="K_n*: %s" % found["outcome"] + (" (round %d)" % number if options.stage == "both" else ""))
    print("%s soil: K_n* = %.4g N/m, draught %.2f +- %.2f N against %.2f N (%s; paper: %.0f N/m)"
          % (soil, found["stiffness"], found["draught"], found["standard_error"], target, found["outcome"],
             report.PAPER_STIFFNESS[soil]), flush=True)
    return found["stiffness"]


def shear_check(soil, shear_runs, variables, summary, options):
    """The direct shear of the calibrated soil (the deck's values, K_n*): reported
    beside the inputs, not fitted."""
    record = shear_runs.measure(variables)
    summary["check"] = record
    print("%s soil: direct shear at K_n* %.4g N/m: %s (input phi %.1f deg, c %.2f kPa)%s"
          % (soil, float(variables["ballNormalStiffness"]), report.shear_line(record),
             record["friction_angle_deg"]["input"], record["cohesion_Pa"]["input"] / 1e3,
             " [cached]" if record["cached"] else ""), flush=True)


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


def calibrate_rounds(soil, target, summary, shear_runs, options):
    """--stage shear and --stage both: the shear stage, and for both rounds of it and the
    K_n stage until a shear stage keeps the values it started from. Returns the last
    whole round (number, K_n*, draught, its values) or None, and the values chosen."""
    variables = dict(options.var)
    stiffness, shear_gap, complete = None, None, None
    start = (0.0, 1.0)  # the shear stage's friction knob and strength scale: the deck's values
    for number in range(1, options.rounds + 1):
        stage = {}
        summary["rounds"].append(stage)
        found = shear_round(soil, number, shear_runs, variables, start, summary, stage, options)
        start = (found["knob"], found["scale"])
        shear_gap = None if found["converged"] else "shear stage: " + found["outcome"]
        variables = found["variables"]
        if number > 1 and not found["moved"]:
            summary["outcome"] = "converged: the shear stage of round %d kept its parameters" % number
            break
        if options.stage == "shear":
            summary["outcome"] = "shear stage only"
            break
        stiffness = draught_round(soil, number, target, variables, stiffness or start_stiffness(soil, options),
                                  summary, stage, options)
        variables = dict(variables, ballNormalStiffness=draught_stage.stiffness_text(stiffness))
        complete = (number, stiffness, summary["draught"], variables)
    else:
        if options.stage == "both":
            summary["outcome"] = ("not converged by the stopping rule in %d round(s) (no later shear stage kept "
                                  "its start): K_n* %s" % (options.rounds, summary["outcome"]))
    if shear_gap:
        summary["outcome"] = "not calibrated in full: %s; %s" % (shear_gap, summary["outcome"])
    return complete, variables


def calibrate_soil(soil, target, options):
    """One soil: the K_n stage and its direct-shear check (--stage draught), or the
    shear stage's rounds; the summary of RESULTS.md."""
    summary = {"soil": soil, "target": target, "rounds": [], "stiffness": None, "draught": None}
    shear_runs = shear_stage.ShearRuns(soil, options) if options.stage != "draught" or options.shear_check else None
    variables, complete = dict(options.var), None
    try:
        if isinstance(target, str):
            raise CalibrationError("no UEE target for the %s soil: %s" % (soil, target))
        if options.stage == "draught":
            summary["rounds"].append({})
            stiffness = draught_round(soil, 1, target, variables, start_stiffness(soil, options), summary,
                                      summary["rounds"][0], options)
            variables = dict(variables, ballNormalStiffness=draught_stage.stiffness_text(stiffness))
            complete = (1, stiffness, summary["draught"], variables)
            if options.shear_check:
                try:
                    shear_check(soil, shear_runs, variables, summary, options)
                except shear_stage.ShearStageError as failure:  # K_n* stands; the check is reported
                    summary["check_failure"] = " / ".join(str(failure).splitlines())
                    print("%s soil: the direct-shear check failed: %s" % (soil, summary["check_failure"]))
        else:
            complete, variables = calibrate_rounds(soil, target, summary, shear_runs, options)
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
    parser = soil_tools.ArgumentParser(description=__doc__.split("\n\n")[0])
    add = parser.add_argument
    add("--soil", choices=["coarse", "fine", "both"], default="both")
    add("--stage", choices=["draught", "shear", "both"], default="draught",
        help="draught (default): the K_n stage, then the direct-shear check; shear: the shear stage only; "
             "both: rounds of the shear stage and the K_n stage")
    add("--preset", default="default", help="resolution preset to calibrate at: quick, default (default), converged")
    add("--no-shear-check", dest="shear_check", action="store_false",
        help="skip the direct shear of the calibrated soil after the K_n stage")
    add("--model", choices=["narrow", "wide"], default="narrow",
        help="UEE model of the target draught (default narrow: McKyes-Ali crescents)")
    add("--jobs", type=int, default=2, help="DEM runs at once (default 2)")
    add("--ranks", type=int, default=1, help="MPI ranks per run (default 1)")
    add("--seeds", type=int, default=2, help="particle seeds per candidate K_n (>= 2, default 2)")
    add("--start", type=float, default=None, help="first candidate K_n, N/m (default the deck's)")
    add("--bracket", type=float, nargs=2, default=[1.0e3, 1.0e5], metavar=("LOW", "HIGH"),
        help="K_n range the search stays in, N/m (default 1e3 1e5)")
    add("--tolerance", type=float, default=0.0,
        help="also stop within this fraction of the target (default 0: the standard error alone)")
    add("--max-iterations", type=int, default=6, help="most candidates of the K_n stage (default 6)")
    add("--rounds", type=int, default=3, help="most shear + K_n rounds of --stage both (default 3)")
    add("--rolling-model", choices=shear_stage.ROLLING_MODELS, default="epsd2",
        help="rolling resistance the shear stage sets (default epsd2)")
    add("--rolling-max", type=float, default=0.5, help="largest mu_r of the shear stage, in (0, 1] (default 0.5)")
    add("--friction-min", type=float, default=0.1, help="smallest particle friction of the shear stage (default 0.1)")
    add("--phi-tolerance", type=float, default=2.0, help="shear stage: friction angle tolerance, deg (default 2)")
    add("--cohesion-tolerance", type=float, default=0.1, help="shear stage: relative cohesion tolerance (default 0.1)")
    add("--shear-evaluations", type=int, default=8, help="most direct shears per shear stage (default 8)")
    add("--shear-specimens", type=int, default=3, help="specimens per direct shear (>= 2, default 3)")
    add("--shear-ranks", type=int, default=2, help="MPI ranks of a direct shear (default 2)")
    add("--shear-scene", choices=["tillage", "small"], default="tillage",
        help="direct-shear sample (default tillage; small: the test suite's)")
    add("--reduced", action="store_true", help="the reduced scene of the test suite")
    add("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
        help="deck variable override (SI units), repeatable")
    add("--launcher", default=None, help="liggghts-soil (default: $SOIL_LAUNCHER, PATH, build/)")
    add("--blade", default=None, help="soil-blade (default: $SOIL_BLADE, PATH, build/)")
    add("--uee", default=None, help="soil-uee (default: $SOIL_UEE, PATH, build/)")
    add("--cache-dir", default=os.path.join(HERE, "runs"))
    add("--output-dir", default=None, help="CSV files and plots (default examples/output/calibration)")
    add("--results", default=None, help="the report (default RESULTS.md in --output-dir)")
    add("--publish", action="store_true",
        help="replace the committed calibration/RESULTS.md, CSV files and plots, and write K_n* into "
             "examples/<soil>_soil/calibrated.in, where the decks read it")
    options = parser.parse_args(argv)
    check_options(options)
    return options


def check_options(options):
    """Every range, before any run: one line and exit status 2."""
    def require(condition, message):
        if not condition:
            raise soil_tools.SoilError(message)
    low, high = options.bracket
    require(math.isfinite(low) and math.isfinite(high) and 0 < low < high,
            "--bracket %g %g cannot contain K_n*: it needs 0 < LOW < HIGH (N/m)" % (low, high))
    require(options.start is None or low <= options.start <= high,
            "--start %g N/m is outside --bracket %g %g" % (options.start or 0, low, high))
    require(0 <= options.tolerance < 1, "--tolerance %g must be in [0, 1)" % options.tolerance)
    require(options.jobs >= 1 and options.ranks >= 1, "--jobs and --ranks must be >= 1")
    require(options.seeds >= 2, "--seeds %d: the stopping rule needs at least 2 seeds a point" % options.seeds)
    require(options.max_iterations >= 1, "--max-iterations must be >= 1")
    require(0 < options.rolling_max <= 1 and options.friction_min >= 0,
            "--rolling-max must be in (0, 1] and --friction-min >= 0")
    require(options.phi_tolerance > 0 and 0 < options.cohesion_tolerance < 1,
            "--phi-tolerance must be > 0 deg and --cohesion-tolerance in (0, 1)")
    require(options.shear_evaluations >= 2 and options.shear_specimens >= 2 and options.shear_ranks >= 1 and
            options.rounds >= 1, "--shear-evaluations and --shear-specimens must be >= 2, --shear-ranks and "
                                 "--rounds >= 1")
    require(options.preset in PRESETS, "--preset %s is not a preset (valid: %s)" % (options.preset, ", ".join(PRESETS)))
    soils = ["coarse", "fine"] if options.soil == "both" else [options.soil]
    if options.preset != "default":
        require(not options.reduced, "--preset %s: the reduced scene sets its own particle size" % options.preset)
        for soil in soils:
            require(options.preset in shear_stage.preset_diameters(soil),
                    "--preset %s is not available for the %s soil (its presets.in gives %s)"
                    % (options.preset, soil, ", ".join(sorted(shear_stage.preset_diameters(soil))) or "none"))
    if options.publish:
        require(not options.reduced and options.shear_scene == "tillage",
                "--publish replaces the committed results: not with --reduced or --shear-scene small")
    # The default preset's report is calibration/'s; another preset's has a folder of its
    # own there, so that publishing one preset never replaces another's.
    committed = HERE if options.preset == "default" else os.path.join(HERE, "preset_" + options.preset)
    options.output_dir = soil_tools.publish_folder(options.output_dir, DEFAULT_OUTPUT,
                                                   committed if options.publish else None)
    options.results = soil_tools.publish_folder(options.results, os.path.join(options.output_dir, "RESULTS.md"),
                                                os.path.join(committed, "RESULTS.md") if options.publish else None,
                                                "--results")
    options.soils = soils


def main(argv):
    options = parse_arguments(argv)
    started = time.time()
    # Every soil's inputs and tools are checked before the first DEM run.
    for tool, given in (("launcher", options.launcher), ("blade", options.blade)):
        soil_tools.find_tool(tool, given)
    soil_tools.mpirun(options.ranks)
    targets = {soil: uee_target(soil, options) for soil in options.soils}
    if options.stage != "draught" or options.shear_check:
        for soil in options.soils:
            shear_stage.direct_shear_arguments(soil, dict(options.var), options)
    summaries = [calibrate_soil(soil, targets[soil], options) for soil in options.soils]
    paths = report.write_outputs(summaries, options)
    paths.update(report.write_calibrated(summaries, options))
    report.write_results(summaries, options, paths, time.time() - started,
                         soil_tools.repository_command(__file__, sys.argv[1:] if argv is None else argv))
    print("wrote %s" % ", ".join(sorted(paths.values()) + [options.results]))
    return 0 if all(s["calibrated"] for s in summaries) else 1


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("calibrate.py", main))
