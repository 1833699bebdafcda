# SPDX-License-Identifier: GPL-2.0-or-later
"""Continuing a cut that was killed (run_tillage.py --resume; examples/README.md,
"Resuming a cut").

The cut writes cut_<step>.restart every restartInterval of simulated time
(examples/common/output.in). A restart file is known to be whole once tillage.csv
holds a row of a later step: LIGGGHTS writes the restart file at the end of its
step, after that step's row, and prints the next row only after it. Resuming
cuts every output back to the newest whole restart file's step and runs the cut
stage from it (resumeStep), appending to the files; the steady draught is then
computed from the whole tillage.csv."""
import json
import math
import os
import re

import soil_tools
from soil_tools import SoilError

STATE_FILE = "cut_state.json"  # what the cut was run with, written at its start
RESTART_FILE = re.compile(r"^cut_(\d+)\.restart$")
OUTPUT_LINE = re.compile(r"^cut output: a sample every (\S+) steps, a restart file every (\S+) steps "
                         r"\(0: none\), time step (\S+) s, steady window from (\S+) s")
VTK_FRAME = re.compile(r"^(?:particles|blade|bonds)_(\d+)(?:_\d+)?\.(?:vtu|vtk|vtp|pvtp)$")
KEPT_RESTARTS = 2  # the newest is whole only once a later row exists; the one before it then is


def restart_steps(output_dir):
    """Steps of the cut's restart files in output_dir, ascending."""
    steps = [int(m.group(1)) for m in map(RESTART_FILE.match, os.listdir(output_dir)) if m]
    return sorted(steps)


def prune_restarts(output_dir):
    """Removes all but the newest KEPT_RESTARTS restart files (called while the cut runs)."""
    for step in restart_steps(output_dir)[:-KEPT_RESTARTS]:
        try:
            os.remove(os.path.join(output_dir, "cut_%d.restart" % step))
        except FileNotFoundError:
            pass


def remove_restarts(output_dir):
    for step in restart_steps(output_dir):
        os.remove(os.path.join(output_dir, "cut_%d.restart" % step))


def record_cut(output_dir, identity):
    """Writes what this cut is run with (the inputs, ranks, bin and build), so that
    --resume continues only the same cut."""
    with open(os.path.join(output_dir, STATE_FILE), "w") as handle:
        json.dump(identity, handle, indent=1, sort_keys=True)


def _same_cut(output_dir, identity):
    path = os.path.join(output_dir, STATE_FILE)
    if not os.path.exists(path):
        raise SoilError("--resume: %s holds no interrupted cut (no %s): run without --resume"
                        % (output_dir, STATE_FILE))
    with open(path) as handle:
        recorded = json.load(handle)
    differing = sorted(key for key in set(recorded) | set(identity) if recorded.get(key) != identity.get(key))
    if differing:
        key = differing[0]
        raise SoilError("--resume: the cut in %s was run with %s %s, not %s: give the same arguments"
                        % (output_dir, key, json.dumps(recorded.get(key)), json.dumps(identity.get(key))))


def _output_settings(lines, source):
    """(steps per sample, steps per restart file, time step (s), steady window start (s))
    that a cut printed."""
    match = soil_tools.last_match(lines, OUTPUT_LINE, "'cut output:'", source)
    return int(float(match.group(1))), int(float(match.group(2))), float(match.group(3)), float(match.group(4))


def _csv_rows(path):
    """(header, whole data lines) of a CSV file a kill may have cut off mid-line. A
    resumed cut's fix print appends the header again: those lines are not rows."""
    with open(path) as handle:
        lines = handle.read().split("\n")
    return lines[0], [line for line in lines[1:-1] if line != lines[0]]  # the last piece is empty, or cut off


def join_resumed_rows(output_dir):
    """Drops the headers a resumed cut appended to its CSV files."""
    for name in ("tillage.csv", "active_zone.csv"):
        path = os.path.join(output_dir, name)
        if os.path.exists(path):
            _write_rows(path, *_csv_rows(path))


def _write_rows(path, header, rows):
    with open(path, "w") as handle:
        handle.write("\n".join([header] + rows) + "\n")


def _truncate_dump(path, last_step):
    """Keeps the frames of a LIGGGHTS text dump up to last_step."""
    with open(path) as handle:
        lines = handle.read().split("\n")
    frames, k = [], 0
    while k < len(lines) - 1:
        if lines[k] != "ITEM: TIMESTEP":
            break
        count = int(lines[k + 3])
        frames.append((int(lines[k + 1]), lines[k:k + 9 + count]))
        k += 9 + count
    with open(path, "w") as handle:
        for step, frame in frames:
            if step <= last_step:
                handle.write("\n".join(frame) + "\n")


def _processes_in(directory):
    """PIDs of the processes working in directory (Linux /proc): MPI ranks outlive a
    killed mpirun for a while, each in its own process group, and still write there."""
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if os.path.realpath(os.readlink("/proc/%s/cwd" % entry)) == os.path.realpath(directory):
                    pids.append(int(entry))
            except OSError:  # gone, or not ours to read
                pass
    return pids


def prepare_resume(output_dir, identity):
    """Cuts the interrupted cut's outputs back to its newest whole restart file and
    returns that file's step (resumeStep); the log of the interrupted run is kept as
    cut_interrupted_<N>.log. Bad state is a SoilError, with nothing changed."""
    running = _processes_in(output_dir)
    if running:
        raise SoilError("--resume: process %s still runs in %s (a rank of the interrupted cut?): "
                        "wait until it has ended, or kill it" % (", ".join(map(str, running)), output_dir))
    _same_cut(output_dir, identity)
    if os.path.exists(os.path.join(output_dir, "result.json")):
        raise SoilError("--resume: the cut in %s is complete (result.json): nothing to resume" % output_dir)
    log = os.path.join(output_dir, "cut.log")
    if not os.path.exists(log):
        raise SoilError("--resume: %s has no cut.log of an interrupted cut" % output_dir)
    sample_steps, every, _, _ = _output_settings(open(log).read().splitlines(), log)
    if every == 0:
        raise SoilError("--resume: the cut in %s wrote no restart files (restartInterval 0)" % output_dir)
    series = os.path.join(output_dir, "tillage.csv")
    if not os.path.exists(series):
        raise SoilError("--resume: %s has no tillage.csv of the interrupted cut" % output_dir)
    header, rows = _csv_rows(series)
    last_row_step = len(rows) * sample_steps
    whole = [step for step in restart_steps(output_dir) if step < last_row_step]
    if not whole:
        raise SoilError("--resume: the cut in %s was stopped before its first whole restart file "
                        "(rows to step %d, restart files every %d steps): run it again without --resume"
                        % (output_dir, last_row_step, every))
    step = whole[-1]
    # The rows and frames up to the restart's step stand; the resumed cut writes the rest.
    _write_rows(series, header, rows[:step // sample_steps])
    zone = os.path.join(output_dir, "active_zone.csv")
    if os.path.exists(zone):
        header, rows = _csv_rows(zone)
        _write_rows(zone, header, [row for row in rows if int(row.split(",")[0]) <= step])
    positions = os.path.join(output_dir, "soil_positions.dump")
    if os.path.exists(positions):
        _truncate_dump(positions, step)
    vtk = os.path.join(output_dir, "vtk")
    if os.path.isdir(vtk):
        for name in os.listdir(vtk):
            frame = VTK_FRAME.match(name)
            if frame and int(frame.group(1)) > step:
                os.remove(os.path.join(vtk, name))
    for later in restart_steps(output_dir):
        if later > step:
            os.remove(os.path.join(output_dir, "cut_%d.restart" % later))
    number = 1
    while os.path.exists(os.path.join(output_dir, "cut_interrupted_%d.log" % number)):
        number += 1
    os.rename(os.path.join(output_dir, "cut.log"), os.path.join(output_dir, "cut_interrupted_%d.log" % number))
    return step


def steady_statistics(lines, log_path, series_csv):
    """The steady window's statistics of the whole cut from tillage.csv, as
    examples/common/output.in computes them (the samples from the window's start on):
    mean, std and vertical mean (N) and the sample count. lines: the cut's screen output."""
    _, _, time_step, start = _output_settings(lines, log_path)
    draughts, verticals = [], []
    for row in soil_tools.read_csv(series_csv):
        if float(row["time_s"]) >= start - 0.5 * time_step:
            draughts.append(float(row["draught_N"]))
            verticals.append(float(row["vertical_N"]))
    if not draughts:
        raise SoilError("no steady samples in %s" % series_csv, soil_tools.RUN_FAILURE)
    mean = sum(draughts) / len(draughts)
    square = sum(f * f for f in draughts) / len(draughts)
    return mean, math.sqrt(abs(square - mean * mean)), sum(verticals) / len(verticals), len(draughts)
