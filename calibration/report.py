# SPDX-License-Identifier: GPL-2.0-or-later
"""What calibrate.py writes: calibration_runs.csv (every draught run), its plot, the
shear stage's CSV and envelope plot, the soils' calibrated.in (K_n* per preset, where
the decks read it) and RESULTS.md (calibration/README.md, "Outputs")."""
import csv
import datetime
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "examples"))
import run_tillage  # noqa: E402  (examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

import draught_stage  # noqa: E402
import plot_calibration  # noqa: E402
import shear_stage  # noqa: E402

PAPER_STIFFNESS = plot_calibration.PAPER_STIFFNESS
CALIBRATED_LINE = re.compile(r"^variable calibratedBallNormalStiffness_(\w+) index (\S+)$")


def draught_records(summary):
    """(round, record) of every draught run of a soil, in the order of K_n and seed."""
    for number, stage in enumerate(summary["rounds"], 1):
        runs = stage.get("draught")
        for point in sorted(runs.results) if runs else ():
            yield number, runs, runs.results[point]


def shear_records(summary):
    """Every direct shear of a soil: the shear stage's and the check."""
    records = [r for stage in summary["rounds"] for r in stage.get("shear_records", ())]
    return records + ([summary["check"]] if summary.get("check") else [])


def write_outputs(summaries, options):
    """calibration_runs.csv and its plot; with direct shears, calibration_shear_runs.csv
    and (shear stage) the envelope plot. Returns the paths written."""
    os.makedirs(options.output_dir, exist_ok=True)
    paths = {"runs_csv": os.path.join(options.output_dir, "calibration_runs.csv"),
             "plot": os.path.join(options.output_dir, "draught_vs_stiffness.png")}
    rows = []
    for summary in summaries:
        for number, runs, r in draught_records(summary):
            rows.append([summary["soil"], number, options.preset, runs.variables.get("ballFrictionCoefficient", ""),
                         runs.variables.get("rollingFrictionCoefficient", ""),
                         runs.variables.get("bondStrengthScale", ""),
                         draught_stage.stiffness_text(r["ballNormalStiffness_N_m"]),
                         r.get("particleSeed", ""), "%.4f" % r["draught_mean_N"], "%.4f" % r["draught_std_N"],
                         "%.4f" % summary["target"], "%.1f" % r["wall_time_s"], int(r["cached"])])
    soil_tools.write_csv(paths["runs_csv"], ["soil", "round", "preset", "ballFrictionCoefficient",
                                             "rollingFrictionCoefficient", "bondStrengthScale",
                                             "ballNormalStiffness_N_m", "particleSeed", "draught_mean_N",
                                             "draught_std_N", "uee_target_N", "wall_time_s", "cached"], rows)
    if rows:
        plot_calibration.main(paths["runs_csv"], paths["plot"])
    else:
        del paths["plot"]
    shear_rows = []
    for summary in summaries:
        for evaluation, record in enumerate(shear_records(summary), 1):
            v = record["variables"]
            phi, c = record["friction_angle_deg"], record["cohesion_Pa"]
            kind = "check" if record is summary.get("check") else "shear stage"
            shear_rows.append([summary["soil"], kind, evaluation, v.get("ballNormalStiffness", ""),
                               v.get("ballFrictionCoefficient", ""), v.get("rollingFriction", ""),
                               v.get("rollingFrictionCoefficient", ""), v.get("bondStrengthScale", ""),
                               "%.3f" % phi["dem"], "%.3f" % phi["ci95_low"], "%.3f" % phi["ci95_high"],
                               "%.1f" % c["dem"], "%.1f" % c["ci95_low"], "%.1f" % c["ci95_high"],
                               "%.4f" % record["fit_r_squared_lowest"], "%.1f" % record["wall_time_s"],
                               int(record["cached"])])
    if shear_rows:
        paths["shear_csv"] = os.path.join(options.output_dir, "calibration_shear_runs.csv")
        soil_tools.write_csv(paths["shear_csv"], [
            "soil", "kind", "evaluation", "ballNormalStiffness_N_m", "ballFrictionCoefficient", "rollingFriction",
            "rollingFrictionCoefficient", "bondStrengthScale", "friction_angle_deg", "friction_angle_ci95_low",
            "friction_angle_ci95_high", "cohesion_Pa", "cohesion_ci95_low", "cohesion_ci95_high",
            "fit_r_squared_lowest", "wall_time_s", "cached"], shear_rows)
    envelopes = [(s["soil"], s["shear_before"], s["shear_after"]) for s in summaries if s.get("shear_before")]
    if envelopes:
        paths["envelopes"] = os.path.join(options.output_dir, "shear_envelopes.png")
        plot_calibration.envelopes(envelopes, paths["envelopes"])
    return paths


def read_calibrated(path):
    """{preset: (K_n text, its comment line)} of a calibrated.in."""
    found, comment = {}, ""
    if os.path.exists(path):
        with open(path) as handle:
            for line in (l.rstrip("\n") for l in handle):
                match = CALIBRATED_LINE.match(line)
                if match:
                    found[match.group(1)] = (match.group(2), comment)
                comment = line if line.startswith("# ") else ""
    return found


def write_calibrated(summaries, options):
    """Each calibrated soil's calibrated.in with K_n* at options.preset beside the presets
    calibrated before (kept from the committed file): in the output folder, and with
    --publish in examples/<soil>_soil/, where the decks read it. Returns the paths."""
    paths = {}
    for s in summaries:
        if s["stiffness"] is None or not s["calibrated"] or options.stage != "draught":
            continue
        committed = run_tillage.soil_file(s["soil"], "calibrated.in")
        path = committed if options.publish else os.path.join(options.output_dir, "%s_soil" % s["soil"],
                                                                "calibrated.in")
        entries = read_calibrated(committed)
        found = s["search"]
        records = [r for _, _, r in draught_records(s)]
        entries[options.preset] = (draught_stage.stiffness_text(s["stiffness"]),
                                   "# %s: draught %.1f +- %.1f N (%d seeds) against the UEE's "
                                   "%.1f N; runs of %s, build %s" % (
                                       options.preset, found["draught"], found["standard_error"],
                                       len(found["points"][found["stiffness"]]), s["target"],
                                       run_dates(records), builds(records)))
        lines = ["# SPDX-License-Identifier: GPL-2.0-or-later",
                 "# Generated by calibration/calibrate.py --publish: edit that, not this (calibration/RESULTS.md).",
                 "# The %s soil's calibrated K_n per resolution preset: calibratedBallNormalStiffness_<preset>" % s["soil"],
                 "# (N/m, given at the default size as ballNormalStiffness is), read by",
                 "# examples/common/calibrated_stiffness.in."]
        for preset in sorted(entries):
            value, comment = entries[preset]
            lines += ([comment] if comment else []) + ["variable calibratedBallNormalStiffness_%s index %s" % (preset, value)]
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        paths["calibrated_" + s["soil"]] = path
    return paths


def run_dates(records):
    dates = sorted(r["finished"] for r in records if r.get("finished"))
    if not dates:
        return "unknown dates (cached before the records kept them)"
    return dates[0] if dates[0] == dates[-1] else "%s to %s" % (dates[0], dates[-1])


def builds(records):
    found = sorted(set(r.get("build", "unknown") for r in records))
    return ", ".join(found) if found else "unknown"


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


def inside(quantity):
    return "inside" if quantity["ci95_low"] <= quantity["input"] <= quantity["ci95_high"] else "outside"


def stiffness_lines(summaries, options):
    lines = ["| soil | UEE target draught (N, %s model) | K_n* (N/m) | DEM draught at K_n* (N) | seeds | "
             "K_n* to (×/÷, the standard error over the slope) | paper K_n (N/m) | outcome |" % options.model,
             "|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        found = s.get("search")
        if s["stiffness"] is None:
            lines.append("| %s | %.1f | – | – | – | – | %.0f | %s |" % (s["soil"], s["target"], PAPER_STIFFNESS[s["soil"]],
                                                                     s["outcome"]))
        elif found:
            factor = 2.718281828459045 ** (found["standard_error"] / found["slope"])
            lines.append("| %s | %.1f | %.4g | %.1f ± %.1f | %d | ×/÷ %.3f | %.0f | %s |" % (
                s["soil"], s["target"], s["stiffness"], s["draught"], found["standard_error"],
                len(found["points"][found["stiffness"]]), factor, PAPER_STIFFNESS[s["soil"]], s["outcome"]))
        else:
            lines.append("| %s | %.1f | %.4g | %.1f | – | – | %.0f | %s |" % (
                s["soil"], s["target"], s["stiffness"], s["draught"], PAPER_STIFFNESS[s["soil"]], s["outcome"]))
    return lines


def check_lines(summaries):
    checked = [s for s in summaries if s.get("check")]
    failed = []
    for s in summaries:
        if s.get("check_failure"):
            failed += ["", "The direct-shear check of the %s soil failed (K_n* stands): %s" % (s["soil"],
                                                                                          s["check_failure"])]
    if not checked:
        return failed
    lines = ["", "## Direct shear of the calibrated soil", "",
             "The deck's material at K_n* in the virtual direct shear (`examples/direct_shear`, the tillage box; "
             "mean over the specimens with its 95% interval): reported beside the inputs the UEE was given, not "
             "fitted.", "",
             "| soil | K_n* (N/m) | input φ (°) | DEM φ (°) [95 %] | input c (kPa) | DEM c (kPa) [95 %] | lowest R² | "
             "specimens |", "|---|---|---|---|---|---|---|---|"]
    for s in checked:
        r = s["check"]
        phi, c = r["friction_angle_deg"], r["cohesion_Pa"]
        lines.append("| %s | %.4g | %.1f | %.1f [%.1f, %.1f] (input %s) | %.2f | %.2f [%.2f, %.2f] (input %s) | %.3f | %d |"
                     % (s["soil"], s["stiffness"], phi["input"], phi["dem"], phi["ci95_low"], phi["ci95_high"],
                        inside(phi), c["input"] / 1e3, c["dem"] / 1e3, c["ci95_low"] / 1e3, c["ci95_high"] / 1e3,
                        inside(c), r["fit_r_squared_lowest"], len({p["seed"] for p in r["peaks"]})))
    return lines + failed


def shear_stage_lines(summaries, options):
    if not any(s.get("shear_before") for s in summaries):
        return []
    lines = ["", "## Direct shear of the bin's material (shear stage)", "",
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
    return lines


def run_lines(summaries, options, wall_time):
    records = [r for s in summaries for _, _, r in draught_records(s)]
    shears = [r for s in summaries for r in shear_records(s)]
    new = sum(1 for r in records + shears if not r["cached"])
    total = sum(r["wall_time_s"] for r in records) + sum(r["wall_time_s"] for r in shears)
    return ["Runs: %d draught runs (%d jobs of %d MPI rank(s)) and %d direct shears (%d ranks each), their wall "
            "times adding up to %.0f s (%.1f min, from the runs' records); they ran %s with the build %s (sha256 of "
            "the launcher and the LIGGGHTS libraries it loads, first 12 digits). This invocation ran %d of them "
            "anew and took %.0f s." % (len(records), options.jobs, options.ranks, len(shears), options.shear_ranks,
                                       total, total / 60, run_dates(records + shears), builds(records + shears),
                                       new, wall_time)]


def together_lines(here, calibration_builds):
    """The sensitivity study's answer (sensitivity.py's sensitivity_combination.csv beside
    RESULTS.md or in its sensitivity/ folder): can the draught, phi and c be met together?
    Says when its runs were of another build than the calibration's (calibration_builds)."""
    found = [p for p in (os.path.join(here, "sensitivity_combination.csv"),
                         os.path.join(here, "sensitivity", "sensitivity_combination.csv")) if os.path.exists(p)]
    if not found:
        return ["", "## Draught, φ and c together", "",
                "Not studied here: `calibration/sensitivity.py` writes the table this section is made from."]
    with open(found[0]) as handle:
        rows = list(csv.DictReader(handle))
    lines = ["", "## Draught, φ and c together", "",
             "From `%s` (`calibration/README.md`, \"Meeting the three targets together\"): the calibrated point "
             "against the three targets, and the smallest change of the micro-parameters that meets all three to "
             "first order, in the sensitivity table's steps (trusted within 2). %s" % (
                 os.path.relpath(found[0], here), sensitivity_build_line(rows, calibration_builds)), "",
             "| soil | quantity | calibrated | target | tolerance | first-order combination | measured there | met |",
             "|---|---|---|---|---|---|---|---|"]
    for r in (r for r in rows if r["kind"] == "quantity"):
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["soil"], {"draught": "draught (N)", "phi": "φ (°)", "c": "c (Pa)"}[r["name"]], r["calibrated"],
            r["target"], r["tolerance"], r["combination"], r["measured"] or "not run", r["met"]))
    for soil in sorted({r["soil"] for r in rows}):
        changes = [r for r in rows if r["soil"] == soil and r["kind"] == "parameter"]
        largest = max((abs(float(r["steps"])) for r in changes), default=float("nan"))
        lines += ["", "%s: %s" % (soil, "; ".join("%s %s → %s (%+.1f steps)" % (
            r["name"], r["calibrated"], r["combination"], float(r["steps"])) for r in changes) or
            "no combination of the table's parameters closes the three gaps to first order") +
            (" — %.1f steps at most: %s." % (largest, "within the table's range" if largest <= 2 else
                                            "beyond the range where the table can be trusted" +
                                            ("" if any(r["measured"] for r in rows if r["soil"] == soil)
                                             else ", so not run"))
             if changes else ".")]
    return lines


def sensitivity_build_line(rows, calibration_builds):
    found = sorted({r.get("build") or "" for r in rows} - {""})
    if not found:
        return "Its runs' build is not in the file (written before the file recorded it)."
    if set(found) <= set(calibration_builds):
        return "Its runs were of the build of the calibration above (%s)." % ", ".join(found)
    return ("Its runs were of build %s, not the calibration's (%s): the sensitivity was not run again on this "
            "build." % (", ".join(found), ", ".join(sorted(calibration_builds))))


def write_results(summaries, options, paths, wall_time, command):
    here = os.path.dirname(os.path.abspath(options.results))
    lines = ["# Calibration results", "",
             "Generated by `calibration/calibrate.py` on %s; do not edit by hand."
             % datetime.date.today().isoformat(), "", "Command: `%s`" % command, "",
             "Machine: %s, %d cores. Preset: %s." % (soil_tools.cpu_model(), os.cpu_count() or 0, options.preset), ""]
    lines += run_lines(summaries, options, wall_time) + [""]
    lines += stiffness_lines(summaries, options) + check_lines(summaries) + shear_stage_lines(summaries, options)
    lines += together_lines(here, {r.get("build", "unknown") for s in summaries for _, _, r in draught_records(s)})
    lines += ["", "## Micro-parameters", "", "| parameter | " + " | ".join(s["soil"] for s in summaries) + " |",
              "|---|" + "---|" * len(summaries)]
    tables = [micro_parameters(s, options) for s in summaries]
    for row in range(len(tables[0])):
        lines.append("| %s | %s |" % (tables[0][row][0], " | ".join(t[row][1] for t in tables)))
    lines += ["", "Inputs: the decks' defaults (`examples/README.md`) with these overrides: %s%s."
              % (json.dumps(dict(options.var)) if options.var else "none", "; reduced scene" if options.reduced else ""),
              "K_n stage: %d seeds a candidate, stop when the target lies within one standard error of the "
              "candidate's mean%s; bracket %g..%g N/m." % (
                  options.seeds, " or within %g of it" % options.tolerance if options.tolerance else "",
                  options.bracket[0], options.bracket[1]), ""]
    files = ["`%s`" % os.path.relpath(paths[k], here) for k in sorted(paths)]
    lines += ["Files: %s." % ", ".join(files), ""]
    os.makedirs(here, exist_ok=True)
    with open(options.results, "w") as handle:
        handle.write("\n".join(lines))
