#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Pulls the blade through a bonded soil bin and prints the DEM steady draught
beside the Universal Earthmoving Equation's, for the coarse or the fine soil.

    python3 examples/run_tillage.py --soil coarse [--ranks 2] [--var NAME VALUE ...]
        [--launcher PATH] [--blade PATH] [--uee PATH] [--output-dir DIR]
        [--cache-dir DIR] [--reduced] [--bin-ranks N] [--scene narrow|wide-slice] [--resume]
        [--tool FILE.stl|SHAPE [--tool-units m|mm|in] [--depth D] [--tool-y Y]
         [--tool-reference X Y Z] [--tool-param NAME VALUE ...] | --rig FILE.toml]

The deck's inputs, their units and defaults are read from the decks themselves
(examples/<soil>_soil/soil.in and examples/common/*_inputs.in, soil_properties.in,
tillage.in); see examples/README.md. Settled, bonded bins are cached by the
inputs they depend on, the build and the number of ranks, and reused when only
blade, cut or output inputs change (examples/README.md, "Bin cache"). The cut
writes restart files as it goes; --resume continues a cut that was killed, with
the same arguments, from the newest of them (examples/cut_resume.py).

Importable: run_case() runs one case and returns its results (steady_draught()
just the mean draught); the calibration calls these. Failures raise
soil_tools.SoilError."""
import argparse
import csv
import fcntl
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import cut_resume
import soil_tools
import tool_scene
import wide_slice
from soil_tools import SoilError

EXAMPLES_DIR = os.path.dirname(os.path.abspath(__file__))
COMMON_DIR = os.path.join(EXAMPLES_DIR, "common")
SOILS = ("coarse", "fine")

# Which include defines which inputs: soil inputs shape the settled bin and go
# to both stages; bin inputs only to the bin stage (the cut stage reads the
# bin's own from bin_state.in); blade and run inputs leave the bin untouched.
SOIL_INPUT_FILES = ("preset.in", "soil_properties.in")
BIN_INPUT_FILES = ("bin_inputs.in",)
BLADE_INPUT_FILES = ("blade_inputs.in", "tillage.in")
# Set by this driver, not by --var.
DRIVER_VARIABLES = ("examplesDir", "stage", "binDir", "soilBlade", "soilUee", "resumeStep", "toolMode")
# Deck files a cached bin was built by: editing one invalidates the cache.
BIN_DECK_FILES = ("preset.in", "calibrated_stiffness.in", "soil_properties.in", "strength_rule.in", "bin_inputs.in",
                  "bin.in", "settle.in", "soil_model.in", "time_step.in", "bonding.in", "tillage.in")

# The reduced scene of the test suite: a small bin of large particles and a
# shallower cut, about 4.5k particles.
REDUCED_VARIABLES = {
    "binLength": "0.6", "binWidth": "0.4", "binSoilDepth": "0.15", "particleDiameter": "0.02",
    "bladeDepth": "0.1", "cutLength": "0.3", "steadyStartDistance": "0.15",
}

# An input is an index variable with a comment (its meaning and unit); loop
# variables of the decks have none.
VARIABLE_LINE = re.compile(r"^variable\s+(\w+)\s+index\s+(\S+)\s*#\s*(.*)$")
STEADY_LINE = re.compile(r"^steady draught: mean (\S+) N, std (\S+) N, vertical mean (\S+) N, "
                         r"over (\S+) samples of (\S+) s from blade edge travel (\S+) m to (\S+) m")
BIN_LINE = re.compile(r"^bin: (\S+) particles, particle density (\S+) kg/m\^3, bulk density (\S+) "
                      r"kg/m\^3 \(core\), (\S+) kg/m\^3 \(whole bin\)")
PARTICLES_LINE = re.compile(r"^particles: (\S+) at the start of the cut, (\S+) at its end")
PROGRESS_LINE = re.compile(r"^progress: (\S+)% of the cut, blade edge at (\S+) m, draught (\S+) N")
SETTLING_LINE = re.compile(r"^settling: t = (\S+) s, kinetic energy ratio (\S+) \(settled below (\S+)\)")
BUILT_LINE = "^variable %s equal (\\S+)$"  # a value bin_state.in records
WORD = re.compile(r"^[A-Za-z_]\w*$")  # the default of a word input; numbers and ${...} are not


def read_inputs(path):
    """{name: (default, comment)} of the `variable NAME index DEFAULT # comment` lines."""
    inputs = {}
    with open(path) as handle:
        for line in handle:
            match = VARIABLE_LINE.match(line.strip())
            if match:
                inputs[match.group(1)] = (match.group(2), match.group(3))
    return inputs


def soil_file(soil, name="soil.in"):
    """A file of the soil's deck folder: its soil.in, or presets.in."""
    return os.path.join(EXAMPLES_DIR, "%s_soil" % soil, name)


def deck_inputs(soil):
    """The deck's inputs by class: {'soil'|'bin'|'blade': {name: (default, comment)}}.
    A soil file's value overrides the common default of the same name."""
    classes = {"soil": {}, "bin": {}, "blade": {}}
    for cls, files in (("soil", SOIL_INPUT_FILES), ("bin", BIN_INPUT_FILES),
                       ("blade", BLADE_INPUT_FILES)):
        for name in files:
            classes[cls].update(read_inputs(os.path.join(COMMON_DIR, name)))
    for name, value in read_inputs(soil_file(soil)).items():
        for inputs in classes.values():
            if name in inputs:
                inputs[name] = value
    for inputs in classes.values():
        for name in DRIVER_VARIABLES:
            inputs.pop(name, None)
    return classes


def is_number(text):
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def check_variables(soil, variables):
    """Unknown names and non-numeric values of numeric inputs are errors here; ranges,
    and the names a word input (one whose default is a word, such as bondStrengthRule
    tension_cutoff) takes, are checked by the deck."""
    classes = deck_inputs(soil)
    known = {name: value for inputs in classes.values() for name, value in inputs.items()}
    for name, value in variables.items():
        if name in DRIVER_VARIABLES:
            raise SoilError("--var %s is set by run_tillage.py itself" % name)
        if name not in known:
            raise SoilError("unknown deck variable %r (known: %s)" % (name, ", ".join(sorted(known))))
        if not WORD.match(known[name][0]) and not is_number(value):
            raise SoilError("--var %s %s: a number is needed (%s)" % (name, value, known[name][1]))
    return classes


def effective_value(classes, variables, name):
    """The value the deck will use for a literal-default input."""
    if name in variables:
        return variables[name]
    for inputs in classes.values():
        if name in inputs:
            return inputs[name][0]
    raise KeyError(name)


def bin_key(soil, classes, variables, ranks, launcher):
    """Cache key of the settled bin: soil, the soil and bin inputs given, the deck files,
    the build (launcher and the libraries it loads) and the number of MPI ranks (the
    particles' insertion and packing depend on the decomposition)."""
    shaping = {name: value for name, value in variables.items()
               if name in classes["soil"] or name in classes["bin"]}
    files = [soil_file(soil), soil_file(soil, "presets.in"), soil_file(soil, "calibrated.in")] + \
        [os.path.join(COMMON_DIR, name) for name in BIN_DECK_FILES]
    text = json.dumps({"soil": soil, "inputs": shaping, "decks": soil_tools.file_digest(files),
                       "build": soil_tools.build_digest(launcher), "ranks": int(ranks)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16], shaping


def format_duration(seconds):
    seconds = int(round(seconds))
    return "%d:%02d" % (seconds // 60, seconds % 60)


class ProgressReport:
    """Turns the deck's settling and progress lines into the driver's progress lines."""

    def __init__(self, report, on_progress=None):
        self.report = report
        self.on_progress = on_progress  # called at each progress line of the cut
        self.started = time.time()
        self.cut_started = None
        self.last_settling_report = 0.0

    def __call__(self, line):
        settling = SETTLING_LINE.match(line)
        progress = PROGRESS_LINE.match(line)
        if settling and time.time() - self.last_settling_report >= 5.0:  # a line every 5 s at most
            self.last_settling_report = time.time()
            self.report("  settling: simulated %.3f s, kinetic energy ratio %.2e (target %s), elapsed %s"
                        % (float(settling.group(1)), float(settling.group(2)), settling.group(3),
                           format_duration(time.time() - self.started)))
        elif progress:
            if self.on_progress:
                self.on_progress()
            now = time.time()
            if self.cut_started is None:
                self.cut_started = now
            percent = float(progress.group(1))
            elapsed = now - self.cut_started
            remaining = elapsed * (100.0 - percent) / percent if percent > 0 else float("nan")
            self.report("  cut %5.1f%% | blade edge %6.3f m | draught %7.1f N | elapsed %s | remaining ~%s"
                        % (percent, float(progress.group(2)), float(progress.group(3)),
                           format_duration(now - self.started), format_duration(remaining)))
        elif line.startswith(("bin:", "bonds:", "time step", "steady draught", "particles:", "WARNING")):
            self.report("  " + line)


def run_deck(soil, stage, variables, workdir, bin_dir, ranks, launcher, log_path, report, on_progress=None):
    """Runs one stage of the deck in workdir; returns its screen output lines."""
    deck_variables = dict([("examplesDir", EXAMPLES_DIR), ("stage", stage), ("binDir", bin_dir)],
                          **variables)
    command = soil_tools.liggghts_command(launcher, soil_file(soil), ranks, deck_variables,
                                          line_buffered=True)
    code, lines = soil_tools.run(command, workdir, log_path, ProgressReport(report, on_progress))
    return soil_tools.check_run(code, lines, "in stage %s" % stage, log_path)


def cached_bin(soil, classes, variables, ranks, launcher, cache_dir, log_path, report):
    """Directory of the settled, bonded bin for these inputs, build and rank count,
    built if missing (its screen output in log_path, and in the cache entry once built)."""
    key, shaping = bin_key(soil, classes, variables, ranks, launcher)
    entry = os.path.join(cache_dir, "%s-%s" % (soil, key))
    os.makedirs(cache_dir, exist_ok=True)
    # One builder per bin: parallel runs of a calibration wait for each other.
    with open(entry + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if os.path.exists(os.path.join(entry, "bin.restart")):
            report("bin: reusing %s" % entry)
            shutil.copy(os.path.join(entry, "bin.log"), log_path)
            return entry
        report("bin: building %s (settling and bonding)" % entry)
        build = tempfile.mkdtemp(prefix=os.path.basename(entry) + ".", dir=cache_dir)
        try:
            run_deck(soil, "bin", variables, build, build, ranks, launcher, log_path, report)
            if not os.path.exists(os.path.join(build, "bin.restart")):
                raise SoilError("the bin stage wrote no bin.restart; log: %s" % log_path, soil_tools.RUN_FAILURE)
            shutil.copy(log_path, os.path.join(build, "bin.log"))
            with open(os.path.join(build, "inputs.json"), "w") as handle:
                json.dump({"soil": soil, "inputs": shaping, "ranks": ranks, "launcher": launcher,
                           "libraries": soil_tools.linked_libraries(launcher)}, handle, indent=1)
            os.rename(build, entry)
        except BaseException:
            shutil.rmtree(build, ignore_errors=True)
            raise
    return entry


def uee_solutions(uee, classes, variables):
    """soil-uee's CSV row ({column: text}) of the narrow (McKyes-Ali) and wide (2-D)
    UEE for the deck's soil and tool; a model the inputs are outside of gives its
    message instead."""
    def value(name):
        return effective_value(classes, variables, name)
    arguments = [uee, "--width", value("bladeWidth"), "--rake", value("bladeRakeAngle"),
                 "--depth", value("bladeDepth"), "--density", value("soilBulkDensity"),
                 "--cohesion", value("soilCohesion"), "--phi", value("soilFrictionAngle"),
                 "--delta", value("soilToolFrictionAngle"), "--speed", value("bladeSpeed"), "--csv"]
    solutions = {}
    for model in ("narrow", "wide"):
        proc = subprocess.run(arguments + ["--model", model], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, encoding="utf-8")
        if proc.returncode == 0:
            solutions[model] = next(csv.DictReader(proc.stdout.splitlines()))
        else:
            solutions[model] = proc.stderr.strip() or "soil-uee exit code %d" % proc.returncode
    return solutions


def uee_column(solutions, column):
    """{model: float(column)}, or soil-uee's message where the model gave none."""
    return {model: row if isinstance(row, str) else float(row[column]) for model, row in solutions.items()}


def uee_draughts(uee, classes, variables):
    """Draught F (N) of the narrow and wide UEE, as uee_solutions()."""
    return uee_column(uee_solutions(uee, classes, variables), "F_N")


def soil_response(result, classes, variables, solutions, output_dir, tools=None):
    """Furrow, heave, throw and rupture distance of the cut (examples/soil_response.py)
    from its start and end snapshots; adds their figures and files to result. A cut
    too short to leave a furrow behind the blade gets {"not_measured": why}: the
    draught stands without it."""
    try:
        import soil_response as response
    except ImportError as missing:
        raise SoilError("the soil response needs numpy (%s): install python3-numpy" % missing)

    def value(name):
        return float(effective_value(classes, variables, name))
    state = os.path.join(result["bin_dir"], "bin_state.in")
    with open(state) as handle:
        state_lines = handle.read().splitlines()

    def built(name):  # the bin's own value: a preset may have set it
        return float(soil_tools.last_match(state_lines, re.compile(BUILT_LINE % name), name, state).group(1))
    geometry = tool_scene.response_geometry(tools, value("binSoilDepth")) if tools else {}
    if isinstance(geometry, str):
        result["soil_response"] = {"not_measured": geometry}
        return
    scene = response.Scene(
        bin_length=value("binLength"), bin_width=value("binWidth"), soil_depth=value("binSoilDepth"),
        diameter=built("particleDiameter"), largest_diameter=built("largestDiameter"),
        blade_width=geometry.get("width", value("bladeWidth")), blade_depth=value("bladeDepth"),
        rake_deg=geometry.get("rake_deg", value("bladeRakeAngle")),
        thickness=value("bladeThickness"), clearance=value("bladeClearance"), blade_speed=value("bladeSpeed"),
        edge_x=value("cutLength"), packing=built("corePacking"), start_edge_x=-value("bladeStartGap"),
        steady_start_x=value("steadyStartDistance"), tool_outline=geometry.get("outline"))
    betas = {model: None if isinstance(beta, str) else beta
             for model, beta in uee_column(solutions, "beta_N_gamma_deg").items()}
    dump = os.path.join(output_dir, "soil_positions.dump")
    if not os.path.exists(dump):
        raise SoilError("the cut wrote no %s (examples/common/output.in)" % dump, soil_tools.RUN_FAILURE)
    try:
        analysis = response.analyse(dump, result["broken_bonds_csv"],
                                    result["output_interval_s"], scene, betas, output_dir, vtk=value("vtk") == 1)
    except response.ResponseError as failure:
        result["soil_response"] = {"not_measured": str(failure)}
        return
    result["soil_response"] = analysis["values"]
    for name, path in analysis["files"].items():
        result[name.replace(".", "_")] = path


def read_series(path):
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    return {name: [float(row[name]) for row in rows] for name in rows[0]} if rows else {}


def plot_forces(series, result, path):
    """PNG of the blade force history with the steady window and the UEE draughts."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SoilError("the force plot needs matplotlib: install python3-matplotlib")

    figure, (forces, bonds) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5),
                                           gridspec_kw={"height_ratios": [3, 1]})
    x = series["blade_x_m"]
    forces.plot(x, series["draught_N"], label="draught (horizontal)", color="tab:blue")
    forces.plot(x, series["vertical_N"], label="vertical (down)", color="tab:orange")
    forces.plot(x, series["lateral_N"], label="lateral", color="tab:gray", linewidth=0.8)
    start, end = result["steady_window_m"]
    forces.axvspan(start, end, color="tab:blue", alpha=0.08, label="steady window")
    forces.hlines(result["draught_mean_N"], start, end, color="tab:blue", linestyles="--",
                  label="DEM steady draught %.0f ± %.0f N" % (result["draught_mean_N"], result["draught_std_N"]))
    for model, style in (("narrow", ":"), ("wide", "-.")):
        if isinstance(result["uee_draught_N"][model], str):
            continue
        forces.axhline(result["uee_draught_N"][model], color="black", linestyle=style, linewidth=1,
                       label="UEE %s %.0f N" % (model, result["uee_draught_N"][model]))
    forces.set_ylabel("force on the blade (N)")
    forces.set_title("%s soil: blade force, %g s averages" % (result["soil"], result["output_interval_s"]))
    forces.legend(fontsize=8, loc="upper left")
    forces.grid(alpha=0.3)
    bonds.plot(x, series["broken_bonds"], color="tab:red")
    bonds.set_ylabel("broken bonds")
    bonds.set_xlabel("cutting-edge position x (m), bin from x = 0")
    bonds.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def write_broken_bond_vtk(csv_path, vtk_path):
    """Legacy-VTK point cloud of the broken bonds (position, step, mode)."""
    modes = {"tension": 1, "shear": 2, "bending": 3, "twist": 4, "reach": 5}
    with open(csv_path) as handle:
        rows = list(csv.DictReader(handle))
    with open(vtk_path, "w") as out:
        out.write("# vtk DataFile Version 3.0\nbroken bonds\nASCII\nDATASET POLYDATA\n")
        out.write("POINTS %d double\n" % len(rows))
        for row in rows:
            out.write("%s %s %s\n" % (row["x_m"], row["y_m"], row["z_m"]))
        out.write("VERTICES %d %d\n" % (len(rows), 2 * len(rows)))
        for k in range(len(rows)):
            out.write("1 %d\n" % k)
        out.write("POINT_DATA %d\nSCALARS step int 1\nLOOKUP_TABLE default\n" % len(rows))
        for row in rows:
            out.write("%s\n" % row["step"])
        out.write("SCALARS mode int 1\nLOOKUP_TABLE default\n")
        for row in rows:
            out.write("%d\n" % modes[row["mode"]])


def case_inputs(soil, variables, ranks, reduced):
    """The inputs given (the reduced scene's, then `variables`) and the deck's input
    classes; bad input is a SoilError."""
    if soil not in SOILS:
        raise SoilError("--soil must be one of %s (got %r)" % (", ".join(SOILS), soil))
    if int(ranks) < 1:
        raise SoilError("--ranks must be >= 1 (got %s)" % ranks)
    given = dict(REDUCED_VARIABLES) if reduced else {}
    given.update({name: str(value) for name, value in (variables or {}).items()})
    return given, check_variables(soil, given)


def case_output_dir(output_dir, soil, reduced, scene="narrow"):
    return os.path.abspath(output_dir or os.path.join(
        EXAMPLES_DIR, "output", "%s_soil%s%s" % (soil, "_wide_slice" if scene == "wide-slice" else "",
                                                 "_reduced" if reduced else "")))


def fresh_output_dir(output_dir):
    """The case's output folder, without the result, VTK frames or restart files of an
    earlier case."""
    os.makedirs(output_dir, exist_ok=True)
    shutil.rmtree(os.path.join(output_dir, "vtk"), ignore_errors=True)
    for name in ("result.json", cut_resume.STATE_FILE):
        if os.path.exists(os.path.join(output_dir, name)):
            os.remove(os.path.join(output_dir, name))
    cut_resume.remove_restarts(output_dir)
    return output_dir


def cut_summary(lines, log_path, steady=None):
    """The numbers of the cut's summary lines (steady draught, bin, particles); steady:
    those of the steady draught line, for a resumed cut computed by the driver."""
    def numbers(pattern, what):
        return [float(v) for v in soil_tools.last_match(lines, pattern, "'%s'" % what, log_path).groups()]
    mean, std, vertical, samples, interval, window_start, window_end = steady or numbers(STEADY_LINE, "steady draught:")
    if not math.isfinite(mean):
        raise SoilError("the steady draught is not finite (%s); log: %s" % (mean, log_path), soil_tools.RUN_FAILURE)
    particles, particle_density, core_density, bin_density = numbers(BIN_LINE, "bin:")
    return {
        "draught_mean_N": mean, "draught_std_N": std, "vertical_mean_N": vertical,
        "steady_samples": int(samples), "output_interval_s": interval,
        "steady_window_m": [window_start, window_end],
        "particles": int(particles), "particle_density_kg_m3": particle_density,
        "bulk_density_core_kg_m3": core_density, "bulk_density_bin_kg_m3": bin_density,
        "particles_at_end": int(numbers(PARTICLES_LINE, "particles:")[1]),
    }


def run_case(soil, variables=None, ranks=2, launcher=None, blade=None, uee=None,
             output_dir=None, cache_dir=None, reduced=False, report=print, bin_ranks=None, scene="narrow",
             resume=False, tools=None):
    """Runs one tillage case and returns a dict of results: the steady draught
    (draught_mean_N, draught_std_N, its window and sample count), vertical
    mean, bulk density, particle counts, UEE draughts, wall times, file paths.
    Raises soil_tools.SoilError on failure (exit_code 2: bad input or a missing
    tool; 1: a run failed). bin_ranks: the ranks that settle and bond the bin (default
    `ranks`), so that cuts on different numbers of ranks can start from one bin. scene: narrow,
    or wide-slice (examples/wide_slice.py). resume: continue the interrupted cut in output_dir
    (cut_resume.py). tools: tool_scene.ToolRequest list (--tool, --rig) pulled instead of the blade."""
    given, classes = case_inputs(soil, variables, ranks, reduced)
    given = wide_slice.scene_variables(scene, given, variables or {}, reduced)
    bin_ranks = ranks if bin_ranks is None else bin_ranks
    if int(bin_ranks) < 1:
        raise SoilError("--bin-ranks must be >= 1 (got %s)" % bin_ranks)
    launcher = soil_tools.find_tool("launcher", launcher)
    blade = soil_tools.find_tool("blade", blade)
    uee = soil_tools.find_tool("uee", uee)
    if tools:  # checked and placed before anything is written
        tools, tool_variables = tool_scene.prepare(
            tools, variables or {}, given, lambda name: effective_value(classes, given, name),
            lambda name: soil_file(soil, name), soil_tools.find_tool("tool"), uee)
        given.update(tool_variables)
    soil_tools.mpirun(ranks)  # mpirun is there
    output_dir = case_output_dir(output_dir, soil, reduced, scene)
    identity = {"soil": soil, "reduced": reduced, "scene": scene, "variables": given, "ranks": int(ranks),
                "bin_ranks": int(bin_ranks), "build": soil_tools.build_digest(launcher),
                "tools": [repr(tool.request) for tool in tools or []]}
    resume_step = cut_resume.prepare_resume(output_dir, identity) if resume else 0
    if not resume:
        fresh_output_dir(output_dir)
    if tools:
        tool_scene.write_includes(tools, output_dir)
    cache_dir = os.path.abspath(cache_dir or os.environ.get("SOIL_BIN_CACHE") or
                                os.path.join(EXAMPLES_DIR, "output", "bins"))
    deck_variables = dict(given, soilBlade=blade, soilUee=uee, toolMode="tools" if tools else "blade")

    started = time.time()
    bin_dir = cached_bin(soil, classes, deck_variables, bin_ranks, launcher, cache_dir,
                         os.path.join(output_dir, "bin.log"), report)
    bin_seconds = time.time() - started
    cut_variables = {name: value for name, value in deck_variables.items() if name not in classes["bin"]}
    cut_variables["resumeStep"] = str(resume_step)
    if not resume:
        cut_resume.record_cut(output_dir, identity)
    cut_started = time.time()
    cut_log = os.path.join(output_dir, "cut.log")
    lines = run_deck(soil, "cut", cut_variables, output_dir, bin_dir, ranks, launcher, cut_log, report,
                     lambda: cut_resume.prune_restarts(output_dir))
    cut_seconds = time.time() - cut_started

    with open(os.path.join(bin_dir, "bin.log")) as handle:
        bin_lines = handle.read().splitlines()
    solutions = uee_solutions(uee, classes, given) if not tools else {
        model: tool_scene.NO_REFERENCE for model in ("narrow", "wide")}
    steady = None
    if resume:  # the deck's statistics cover the resumed part only
        cut_resume.join_resumed_rows(output_dir)
        steady = cut_resume.steady_statistics(lines, cut_log, os.path.join(output_dir, "tillage.csv")) + tuple(
            float(effective_value(classes, given, name))
            for name in ("outputInterval", "steadyStartDistance", "cutLength"))
    result = dict(cut_summary(lines, cut_log, steady), **{
        "soil": soil, "reduced": reduced, "scene": scene, "variables": given, "ranks": ranks,
        "resumed_from_step": resume_step,
        "uee_draught_N": wide_slice.uee_models(scene, uee_column(solutions, "F_N")), "bin_dir": bin_dir,
        "bin_wall_s": bin_seconds, "cut_wall_s": cut_seconds,
        "bin_loops": soil_tools.loop_statistics(bin_lines), "cut_loops": soil_tools.loop_statistics(lines),
        "series_csv": os.path.join(output_dir, "tillage.csv"),
        "broken_bonds_csv": os.path.join(output_dir, "broken.csv"),
        "plot_png": os.path.join(output_dir, "force_history.png"),
    })
    series = read_series(result["series_csv"])
    if tools:
        result["tools"] = tool_scene.tool_results(
            tools, series, result["steady_window_m"][0],
            lambda width, rake, depth: uee_draughts(uee, classes, dict(
                given, bladeWidth=str(width), bladeRakeAngle=str(rake), bladeDepth=str(depth))))
    plot_forces(series, result, result["plot_png"])
    soil_response(result, classes, given, solutions, output_dir, tools)
    if float(effective_value(classes, given, "vtk")) == 1:
        write_broken_bond_vtk(result["broken_bonds_csv"], os.path.join(output_dir, "vtk", "broken_bonds.vtk"))
    with open(os.path.join(output_dir, "result.json"), "w") as handle:
        json.dump(result, handle, indent=1)
    cut_resume.remove_restarts(output_dir)  # only an interrupted cut needs them
    return result


def steady_draught(soil, variables=None, **options):
    """The DEM steady-state draught (N) of one case; options as run_case()."""
    return run_case(soil, variables, **options)["draught_mean_N"]


def uee_line(model, name, draught, mean):
    if draught == wide_slice.NOT_APPLICABLE:
        return "UEE draught %-7s %s" % (model, draught)
    if isinstance(draught, str):
        return "UEE draught %-7s not defined for these inputs: %s" % (model, draught)
    return "UEE draught %-7s %8.1f N  (%s)  DEM/UEE %.2f" % (model, draught, name, mean / draught)


def soil_response_lines(response):
    """Summary lines of the furrow and the rupture distance (examples/soil_response.py)."""
    def metres(value):
        return "n/a" if value is None else "%.3f m" % value
    if "not_measured" in response:
        return ["soil response       not measured: %s" % response["not_measured"]]
    return [
        "furrow width        %.3f ± %.3f m, depth %.3f ± %.3f m (mean ± std over the stations)"
        % (response["furrow_width_m"], response["furrow_width_std_m"], response["furrow_depth_m"],
           response["furrow_depth_std_m"]),
        "disturbed area      %.4f ± %.4f m^2 of cross-section moved > %.3g m; furrow area %.4f m^2"
        % (response["disturbed_area_m2"], response["disturbed_area_std_m2"], response["moved_threshold_m"],
           response["furrow_area_m2"]),
        "rupture distance    DEM %.3f m ahead of the edge (surface rise at the end), %.3f ± %.3f m (bond "
        "breaks, steady window); UEE D cot(beta*) narrow %s, wide %s"
        % (response["rupture_distance_m"], response["bond_failure_front_m"], response["bond_failure_front_std_m"],
           metres(response["uee_rupture_distance_narrow_m"]), metres(response["uee_rupture_distance_wide_m"])),
    ]


def summary(result):
    v = result["variables"]
    mean, uee = result["draught_mean_N"], result["uee_draught_N"]
    start, end = result["steady_window_m"]
    lines = [
        "%s soil%s%s: %d particles, bulk density %.0f kg/m^3 (core; whole bin %.0f), particle density %.0f kg/m^3"
        % (result["soil"], " (reduced scene)" if result["reduced"] else "",
           ", wide slice %s m periodic in y" % v["binWidth"] if result.get("scene") == "wide-slice" else "",
           result["particles"],
           result["bulk_density_core_kg_m3"], result["bulk_density_bin_kg_m3"], result["particle_density_kg_m3"]),
        "DEM steady draught  %8.1f N  (std %.1f N over %d samples of %g s, blade edge %.3g-%.3g m; vertical %.1f N)"
        % (mean, result["draught_std_N"], result["steady_samples"], result["output_interval_s"], start, end,
           result["vertical_mean_N"]),
    ] + (tool_scene.summary_lines(result["tools"]) if "tools" in result else [
        uee_line("narrow", "McKyes & Ali side crescents", uee["narrow"], mean),
        uee_line("wide", "2-D wedge", uee["wide"], mean),
    ]) + soil_response_lines(result["soil_response"]) + [
        "wall time: bin %s, cut %s; files: %s, %s" % (format_duration(result["bin_wall_s"]),
                                                     format_duration(result["cut_wall_s"]),
                                                     result["series_csv"], result["plot_png"]),
    ]
    for stage in ("bin", "cut"):
        loops = result[stage + "_loops"]
        lines.append("%s stage: %d steps, %.3g particle-steps in %.0f s of LIGGGHTS loops, %.3g particle-steps/s per rank"
                     % (stage, loops["steps"], loops["particle_steps"], loops["loop_s"],
                        loops["particle_steps_per_s_per_rank"]))
    if v:
        lines.insert(1, "inputs given: " + " ".join("%s=%s" % item for item in sorted(v.items())))
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--soil", required=True, choices=SOILS)
    parser.add_argument("--ranks", type=int, default=2, help="MPI ranks (default 2)")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                        help="set a deck variable (repeatable); see examples/README.md")
    parser.add_argument("--launcher", help="liggghts-soil (default $SOIL_LAUNCHER, PATH, build/)")
    parser.add_argument("--blade", help="soil-blade (default $SOIL_BLADE, PATH, build/)")
    parser.add_argument("--uee", help="soil-uee (default $SOIL_UEE, PATH, build/)")
    parser.add_argument("--output-dir", help="default examples/output/<soil>_soil[_reduced]")
    parser.add_argument("--cache-dir", help="settled bins (default $SOIL_BIN_CACHE or examples/output/bins)")
    parser.add_argument("--reduced", action="store_true", help="the small test scene")
    parser.add_argument("--bin-ranks", type=int, help="MPI ranks of the bin stage (default --ranks)")
    parser.add_argument("--scene", default="narrow", choices=wide_slice.SCENES,
                        help="narrow (default): the bin with side walls; wide-slice: periodic across its width, "
                             "the blade spanning it (a slice of a wide blade)")
    parser.add_argument("--resume", action="store_true",
                        help="continue the killed cut in the output folder from its newest restart file "
                             "(the same arguments as the cut's)")
    tool_scene.add_arguments(parser)
    args = parser.parse_args(argv)
    result = run_case(args.soil, dict(args.var), args.ranks, args.launcher, args.blade, args.uee,
                      args.output_dir, args.cache_dir, args.reduced, bin_ranks=args.bin_ranks, scene=args.scene,
                      resume=args.resume, tools=tool_scene.from_arguments(args))
    print(summary(result))
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("run_tillage.py", main))
