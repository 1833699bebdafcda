#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Sensitivity of the draught, the direct-shear phi and c to each micro-parameter at
the calibrated point of a soil: every parameter is run below and above its value
(the draught at --seeds particle seeds, the direct shear with its specimens), and
the change per e-fold (multiplicative parameters) or per unit (additive ones) is
the difference of the two sides over their distance, with its standard error from
the seeds and the specimens. Writes sensitivity.csv into --output-dir (default
examples/output/calibration/sensitivity; --publish: calibration/sensitivity.csv).
Runs are cached with the calibration's (calibration/README.md, "Sensitivity")."""
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import run_tillage  # noqa: E402  (examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

import calibrate  # noqa: E402  (its options and checks)
import draught_stage  # noqa: E402
import report  # noqa: E402
import sensitivity_solve  # noqa: E402
import shear_stage  # noqa: E402

# name: (kind, step, bound): "log" parameters go to value / step and value x step (per
# e-fold), "unit" ones to value -+ step (per unit); a side past the bound is the value
# itself, so that the difference is one-sided there.
PARAMETERS = {
    "ballNormalStiffness": ("log", 1.25, None), "ballStiffnessRatio": ("log", 1.25, None),
    "bondNormalStiffness": ("log", 1.25, None), "bondShearStiffness": ("log", 1.25, None),
    "bondRadiusMultiplier": ("log", 1.25, (0.0, 1.0)), "ballFrictionCoefficient": ("unit", 0.1, (0.0, None)),
    "rollingFrictionCoefficient": ("unit", 0.1, (0.0, 1.0)), "bondStrengthScale": ("log", 1.25, None),
    "bondGap": ("unit", 0.02, (0.0, 0.99)),
}
COLUMNS = ["soil", "parameter", "per", "value_low", "value", "value_high", "draught_low_N", "draught_high_N",
           "friction_angle_low_deg", "friction_angle_high_deg", "cohesion_low_Pa", "cohesion_high_Pa",
           "draught_change_N", "draught_change_se_N", "friction_angle_change_deg", "friction_angle_change_se_deg",
           "cohesion_change_Pa", "cohesion_change_se_Pa", "seeds", "specimens"]


def sides(name, value):
    """(low, high) values of a parameter around `value`, inside its bounds."""
    kind, step, bound = PARAMETERS[name]
    low, high = (value / step, value * step) if kind == "log" else (value - step, value + step)
    if bound:
        low = value if bound[0] is not None and low <= bound[0] else low
        high = value if bound[1] is not None and high > bound[1] else high
    return low, high


def room(name, value):
    """How far the parameter may move down and up from `value` before its bounds, in
    the solver's units (e-folds for "log" parameters, units for the others)."""
    kind, _, bound = PARAMETERS[name]
    limits = [(bound[k] if bound and bound[k] is not None else sign * math.inf) for k, sign in ((0, -1), (1, 1))]
    if kind == "log":
        return [math.log(r / value) if 0 < r < math.inf and value > 0 else sign * math.inf
                for r, sign in zip(limits, (-1, 1))]
    return [r - value for r in limits]


def distance(name, low, high):
    return math.log(high / low) if PARAMETERS[name][0] == "log" else high - low


def change(low, high, span):
    """(change per span, its standard error) of two (mean, standard error) sides."""
    return (high[0] - low[0]) / span, math.hypot(high[1], low[1]) / span


def mean_and_error(values):
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, float("nan")
    spread = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
    return mean, spread / math.sqrt(len(values))


def shear_error(quantity, specimens):
    """The standard error of the specimens' mean from its 95% interval."""
    t = shear_stage.run_direct_shear.student_t_quantile(0.975, specimens - 1)
    return (quantity["dem"], 0.5 * (quantity["ci95_high"] - quantity["ci95_low"]) / t)


def centre_values(soil, options, stiffness):
    """The calibrated point: the deck's values with --var, K_n = stiffness (N/m)."""
    given, classes = run_tillage.case_inputs(soil, dict(options.var), options.ranks, options.reduced)
    values = {}
    for name in options.parameters:
        if name == "ballNormalStiffness":
            values[name] = stiffness
        elif name == "ballFrictionCoefficient":
            values[name] = shear_stage.particle_friction(classes, given)
        elif name == "rollingFrictionCoefficient" and run_tillage.effective_value(classes, given,
                                                                                   "rollingFriction") == "none":
            values[name] = 0.0  # no rolling model: its high side sets one (options.rolling_model)
        else:
            values[name] = float(run_tillage.effective_value(classes, given, name))
    return values


def overrides(values, stiffness, options):
    """The deck overrides that set `values` (name -> value) at K_n = stiffness."""
    variables = dict(options.var, ballNormalStiffness=draught_stage.stiffness_text(stiffness))
    for name, value in values.items():
        variables[name] = "%.6g" % value if name != "ballNormalStiffness" else draught_stage.stiffness_text(value)
        if name == "rollingFrictionCoefficient" and value > 0 and "rollingFriction" not in variables:
            variables["rollingFriction"] = options.rolling_model
    return variables


def measure(soil, variables, options, shear_runs):
    """(draught mean, se), (phi, se), (c, se) of one set of overrides; see measure_with_record."""
    return measure_with_record(soil, variables, options, shear_runs)[0]


def measure_with_record(soil, variables, options, shear_runs):
    """measure()'s triple and the direct shear's record (None without shear runs)."""
    runs = draught_stage.DraughtRuns(soil, options, {k: v for k, v in variables.items() if k != "ballNormalStiffness"})
    stiffness = float(variables["ballNormalStiffness"])
    draughts = runs.evaluate([(stiffness, seed) for seed in draught_stage.seeds(options.seeds)])
    record = shear_runs.measure(variables) if shear_runs else None
    shear = ((shear_error(record["friction_angle_deg"], options.shear_specimens),
              shear_error(record["cohesion_Pa"], options.shear_specimens)) if record else
             ((float("nan"), float("nan")),) * 2)
    return (mean_and_error(draughts),) + shear, record


def sensitivity_rows(soil, options, stiffness, shear_runs):
    """The table's rows of a soil and, for the solver, each parameter's step, changes
    (draught, phi, c per e-fold or unit) and the room its bounds leave, the centre's
    values and every side's measurement."""
    rows, parameters, measured = [], {}, []
    centre = centre_values(soil, options, stiffness)
    for name in options.parameters:
        value = centre[name]
        low, high = sides(name, value)
        print("%s soil: %s %g .. %g .. %g" % (soil, name, low, value, high), flush=True)
        low_side = measure(soil, overrides({name: low}, stiffness, options), options, shear_runs)
        high_side = measure(soil, overrides({name: high}, stiffness, options), options, shear_runs)
        span = distance(name, low, high)
        changes = [change(a, b, span) for a, b in zip(low_side, high_side)]
        rows.append([soil, name, "e-fold" if PARAMETERS[name][0] == "log" else "unit", "%.6g" % low, "%.6g" % value,
                     "%.6g" % high] + ["%.4f" % side[k][0] for k in range(3) for side in (low_side, high_side)] +
                    ["%.4g" % x for pair in changes for x in pair] + [options.seeds, options.shear_specimens])
        kind, step, _ = PARAMETERS[name]
        parameters[name] = {"step": math.log(step) if kind == "log" else step, "change": [c[0] for c in changes],
                            "room": room(name, value), "value": value, "kind": kind}
        measured += [low_side, high_side]
    return rows, parameters, centre, measured


COMBINATION_COLUMNS = ["soil", "name", "kind", "calibrated", "combination", "steps", "measured", "measured_se", "target",
                       "tolerance", "met", "build"]


def tolerances(points, options):
    """What counts as met: the draught within one standard error (the K_n stage's rule),
    phi and c within the half-widths of their 95 % intervals, each error pooled over
    every side of the table and the calibrated point (one pair of seeds or one set of
    specimens alone estimates its own error poorly)."""
    t = shear_stage.run_direct_shear.student_t_quantile(0.975, options.shear_specimens - 1)
    pooled = [math.sqrt(sum(p[q][1] ** 2 for p in points) / len(points)) for q in range(3)]
    return [pooled[0], pooled[1] * t, pooled[2] * t]


def combination_rows(soil, options, stiffness, shear_runs, parameters, centre, side_points):
    """Measures the calibrated point, solves for the smallest change that meets the UEE
    draught and the input phi and c together (sensitivity_solve.py) and, where that change
    stays within the table's range, runs it. Rows of sensitivity_combination.csv."""
    base, record = measure_with_record(soil, overrides({}, stiffness, options), options, shear_runs)
    targets = [calibrate.uee_target(soil, options), record["friction_angle_deg"]["input"],
               record["cohesion_Pa"]["input"]]
    at_base = tolerances(side_points + [base], options)
    result = sensitivity_solve.combination(parameters, [t - b[0] for t, b in zip(targets, base)], at_base)
    forecast = sensitivity_solve.predicted(parameters, result, [b[0] for b in base]) if result["solvable"] else [
        float("nan")] * 3
    values = {name: (centre[name] * math.exp(result["changes"][name]) if parameters[name]["kind"] == "log" else
                     centre[name] + result["changes"][name]) for name in result["changes"]}
    measured = None
    if result["solvable"] and (result["within_range"] or options.beyond_range) and not result["met_at_start"]:
        print("%s soil: the combination, %.2f table steps away at most: %s" % (
            soil, result["largest_steps"], ", ".join("%s %.4g" % item for item in sorted(values.items()))), flush=True)
        measured = measure(soil, overrides(values, values.get("ballNormalStiffness", stiffness), options), options,
                           shear_runs)
    rows = [[soil, name, "parameter", "%.6g" % centre[name], "%.6g" % values[name], "%.3f" % result["steps"][name],
             "", "", "", "", ""] for name in sorted(values)]
    for i, quantity in enumerate(sensitivity_solve.QUANTITIES):
        got = measured[i] if measured else base[i]
        met = abs(got[0] - targets[i]) <= at_base[i]
        rows.append([soil, quantity, "quantity", "%.5g" % base[i][0], "%.5g" % forecast[i], "",
                     "%.5g" % got[0] if measured else "", "%.3g" % got[1] if measured else "",
                     "%.5g" % targets[i], "%.3g" % at_base[i],
                     "yes" if met else "no"])
    verdict = ("met at the calibrated point" if result["met_at_start"] else
               "no first-order solution" if not result["solvable"] else
               "outside the table's range (%.1f steps)" % result["largest_steps"] if not measured else
               "met by the combination" if all(r[-1] == "yes" for r in rows[-3:]) else
               "not met by the combination (%s missed)" % ", ".join(r[1] for r in rows[-3:] if r[-1] == "no"))
    if measured and not result["within_range"]:
        verdict += ", which lies beyond the table's range (%.1f steps)" % result["largest_steps"]
    print("%s soil: draught, phi and c together: %s" % (soil, verdict), flush=True)
    return [row + [options.build] for row in rows]


def main(argv=None):
    parser = soil_tools.ArgumentParser(description=__doc__.split("\n\n")[0])
    add = parser.add_argument
    add("--soil", choices=["coarse", "fine", "both"], default="both")
    add("--preset", default="default", help="resolution preset: quick, default (default), converged")
    add("--stiffness", nargs=2, action="append", default=[], metavar=("SOIL", "K_N"),
        help="the calibrated K_n (N/m) of a soil; default the soil's calibrated.in for the preset, else the deck's")
    add("--parameters", nargs="+", default=sorted(PARAMETERS), help="the parameters (default all: %s)"
        % ", ".join(sorted(PARAMETERS)))
    add("--seeds", type=int, default=2, help="draught runs of each side, particle seeds (>= 2, default 2)")
    add("--no-shear", dest="shear", action="store_false", help="the draught only, no direct shears")
    add("--no-combination", dest="combination", action="store_false",
        help="no search for a combination that meets the draught, phi and c together")
    add("--beyond-range", action="store_true",
        help="run the combination even beyond two table steps (a test of the linearisation, not a calibration)")
    for name, default in (("--shear-specimens", 3), ("--shear-ranks", 2), ("--jobs", 2), ("--ranks", 1)):
        add(name, type=int, default=default)
    add("--shear-scene", choices=["tillage", "small"], default="tillage")
    add("--model", choices=["narrow", "wide"], default="narrow", help="UEE model of the target draught (default narrow)")
    add("--rolling-model", choices=shear_stage.ROLLING_MODELS, default="epsd2",
        help="the rolling model of the rolling resistance's high side where the deck has none (default epsd2)")
    add("--reduced", action="store_true", help="the reduced scene of the test suite")
    add("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    for name in ("--launcher", "--blade", "--uee", "--output-dir"):
        add(name, default=None)
    add("--cache-dir", default=os.path.join(HERE, "runs"))
    add("--publish", action="store_true", help="write calibration/sensitivity.csv, replacing the committed one")
    options = parser.parse_args(argv)
    unknown = [p for p in options.parameters if p not in PARAMETERS]
    if unknown:
        raise soil_tools.SoilError("unknown parameter %s (valid: %s)" % (", ".join(unknown), ", ".join(sorted(PARAMETERS))))
    if options.seeds < 2 or options.shear_specimens < 2:
        raise soil_tools.SoilError("--seeds and --shear-specimens must be >= 2 (a standard error needs two)")
    if options.preset not in calibrate.PRESETS:
        raise soil_tools.SoilError("--preset %s is not a preset (valid: %s)" % (options.preset, ", ".join(calibrate.PRESETS)))
    if options.publish and options.reduced:
        raise soil_tools.SoilError("--publish replaces the committed table: not with --reduced")
    output = soil_tools.publish_folder(options.output_dir, os.path.join(calibrate.DEFAULT_OUTPUT, "sensitivity"),
                                       HERE if options.publish else None)
    soils = ["coarse", "fine"] if options.soil == "both" else [options.soil]
    given = dict(options.stiffness)
    for tool, path in (("launcher", options.launcher), ("blade", options.blade), ("uee", options.uee)):
        soil_tools.find_tool(tool, path)
    # The build the combination's runs are of, for its rows (report.py compares it with the calibration's).
    options.build = soil_tools.build_digest(soil_tools.find_tool("launcher", options.launcher))[:12]
    started, rows, combined = time.time(), [], []
    options.start = None  # calibrate.start_stiffness: the deck's K_n
    for soil in soils:
        stiffness = float(given[soil]) if soil in given else calibrated_stiffness(soil, options)
        shear_runs = shear_stage.ShearRuns(soil, options) if options.shear else None
        soil_rows, parameters, centre, side_points = sensitivity_rows(soil, options, stiffness, shear_runs)
        rows += soil_rows
        if shear_runs and options.combination:
            combined += combination_rows(soil, options, stiffness, shear_runs, parameters, centre, side_points)
    os.makedirs(output, exist_ok=True)
    paths = [os.path.join(output, "sensitivity.csv")]
    soil_tools.write_csv(paths[0], COLUMNS, rows)
    if combined:
        paths.append(os.path.join(output, "sensitivity_combination.csv"))
        soil_tools.write_csv(paths[1], COMBINATION_COLUMNS, combined)
    print("wrote %s (%.0f s)" % (", ".join(paths), time.time() - started))
    return 0


def calibrated_stiffness(soil, options):
    """K_n* of the preset from the soil's calibrated.in, else the deck's K_n."""
    found = report.read_calibrated(run_tillage.soil_file(soil, "calibrated.in")).get(options.preset)
    return float(found[0]) if found else calibrate.start_stiffness(soil, options)


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("sensitivity.py", main))
