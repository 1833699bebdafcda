# SPDX-License-Identifier: GPL-2.0-or-later
"""run_tillage.py --resume on the reduced scene (coarse soil, 2 MPI ranks, VTK on):
a cut killed half way (SIGKILL to the driver, mpirun and every rank) and resumed
with the same arguments against the same cut run uninterrupted:
  - the rows and frames up to the restart file it resumed from are the killed
    cut's, byte for byte; tillage.csv then has every sample once (one header, the
    times one sample apart), as many as the uninterrupted cut's;
  - the first sample after the resume is within 1 % of the uninterrupted cut's
    (the blade, soil and bonds went on from where they were; a cut started again
    would give about 0 N there);
  - the frozen soil did not move (active_zone.csv, across the resume too); the
    broken-bond log has each bond once, in step order, as many rows as the broken
    count of the last sample; the VTK series has the uninterrupted cut's steps and
    bonds.pvd its times; soil_positions.dump the start and end snapshots;
  - the steady draught is within 3 sqrt(2) sigma/sqrt(n) of the uninterrupted
    cut's (sigma, n: the series' std and sample count): the two differ by the
    rounding LIGGGHTS' restart brings (examples/README.md, "Resuming a cut").
Refused with one line and exit 2: --resume where no cut ran, with other
arguments, while a process still works in the folder, before the first whole
restart file; a negative restartInterval is the deck's error."""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import decktest
from decktest import require, soil_tools
from check_tillage_reduced import DRIVER, driver
import cut_resume  # noqa: E402  (examples/cut_resume.py, on the path through decktest)

INTERVAL = "0.05"  # simulated time between restart files (s): 250 steps, 10 samples
ARGS = ("--var", "restartInterval", INTERVAL, "--var", "vtk", "1")
KILL_AT_ROWS = 35  # of 61: past the third restart file


def process_tree(root):
    """root and all its descendants (Linux /proc): Open MPI starts each rank in a
    process group of its own, so a kill of the driver's group would miss them."""
    children = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/stat" % entry) as handle:
                    parent = int(handle.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(parent, []).append(int(entry))
    tree, k = [root], 0
    while k < len(tree):
        tree += children.get(tree[k], [])
        k += 1
    return tree


def killed_cut(output_dir, cache_dir):
    """Starts the cut and kills the whole job once tillage.csv has KILL_AT_ROWS rows."""
    command = [sys.executable, DRIVER, "--soil", "coarse", "--reduced", "--ranks", "2",
               "--launcher", soil_tools.find_tool("launcher"), "--blade", soil_tools.find_tool("blade"),
               "--uee", soil_tools.find_tool("uee"), "--output-dir", output_dir, "--cache-dir", cache_dir]
    job = subprocess.Popen(command + list(ARGS), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    series = os.path.join(output_dir, "tillage.csv")
    deadline = time.time() + 600
    rows = 0
    while job.poll() is None and time.time() < deadline:
        time.sleep(0.002)
        if os.path.exists(series):
            with open(series) as handle:
                rows = handle.read().count("\n") - 1
            if rows >= KILL_AT_ROWS:
                break
    tree = process_tree(job.pid)
    for pid in tree:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    job.wait()
    for pid in tree:  # the ranks are not our children: wait until they are gone
        while os.path.exists("/proc/%d" % pid) and open("/proc/%d/stat" % pid).read().split()[2] != "Z":
            time.sleep(0.01)
    require(KILL_AT_ROWS <= rows < 61, "the cut was killed half way, at %d of 61 samples (%d processes)"
            % (rows, len(tree)))


def lines_of(path):
    with open(path) as handle:
        return handle.read().splitlines()


def frames(directory):
    return sorted(name for name in os.listdir(directory) if name[-4:] in (".vtu", ".vtk", ".vtp") or
                  name.endswith(".pvtp"))


def pvd_times(path):
    return [float(line.split('"')[1]) for line in lines_of(path) if "<DataSet" in line]


def check_refusals(work, cache_dir, resumed):
    code, text = driver(os.path.join(work, "empty"), cache_dir, "--resume", *ARGS)
    require(code == 2 and "holds no interrupted cut" in text, "--resume where no cut ran: exit 2, %s"
            % text.strip().splitlines()[-1])
    code, text = driver(resumed, cache_dir, "--resume", "--var", "bladeSpeed", "0.9", *ARGS)
    require(code == 2 and "bladeSpeed" in text and "give the same arguments" in text,
            "--resume with another bladeSpeed: exit 2 naming it")
    code, text = driver(resumed, cache_dir, "--resume", *ARGS)
    require(code == 2 and "is complete" in text, "--resume of a complete cut: exit 2")
    worker = subprocess.Popen(["sleep", "60"], cwd=resumed)
    try:
        code, text = driver(resumed, cache_dir, "--resume", *ARGS)
    finally:
        worker.kill()
        worker.wait()
    require(code == 2 and "still runs in" in text and str(worker.pid) in text,
            "--resume while a process works in the folder: exit 2 naming its PID")
    early = os.path.join(work, "early")
    shutil.copytree(resumed, early)
    os.remove(os.path.join(early, "result.json"))  # as if killed after its last restart file was removed
    code, text = driver(early, cache_dir, "--resume", *ARGS)
    require(code == 2 and "before its first whole restart file" in text,
            "--resume without a whole restart file: exit 2")
    code, text = driver(os.path.join(work, "negative"), cache_dir, "--var", "restartInterval", "-1")
    require(code != 0 and "restartInterval = -1" in text and "valid range" in text,
            "restartInterval -1: the deck's error naming its valid range")


def test():
    work = tempfile.mkdtemp(prefix="soil-tillage-resume-")
    cache_dir = os.path.join(work, "bins")
    whole, resumed = os.path.join(work, "whole"), os.path.join(work, "resumed")
    code, text = driver(whole, cache_dir, *ARGS)
    require(code == 0, "the uninterrupted cut ran")
    killed_cut(resumed, cache_dir)
    killed_rows = lines_of(os.path.join(resumed, "tillage.csv"))
    code, text = driver(resumed, cache_dir, "--resume", *ARGS)
    print(text[-1200:])
    require(code == 0, "the killed cut resumed")
    with open(os.path.join(resumed, "result.json")) as handle:
        result = json.load(handle)
    with open(os.path.join(whole, "result.json")) as handle:
        reference = json.load(handle)
    step = result["resumed_from_step"]
    # The steps per sample and per restart file, as the resumed cut printed them.
    log = os.path.join(resumed, "cut.log")
    settings = soil_tools.last_match(lines_of(log), cut_resume.OUTPUT_LINE, "'cut output:'", log)
    sample_steps, restart_steps = int(float(settings.group(1))), int(float(settings.group(2)))
    require(step > 0 and step % restart_steps == 0 and restart_steps % sample_steps == 0,
            "resumed from the restart file of step %d (one every %d steps, a sample every %d)"
            % (step, restart_steps, sample_steps))

    rows, whole_rows = lines_of(os.path.join(resumed, "tillage.csv")), lines_of(os.path.join(whole, "tillage.csv"))
    kept = step // sample_steps
    require(rows[:kept + 1] == killed_rows[:kept + 1] == whole_rows[:kept + 1],
            "the %d samples up to the resume are the killed cut's and the uninterrupted cut's, byte for byte" % kept)
    require(len(rows) == len(whole_rows) and rows.count(rows[0]) == 1,
            "tillage.csv: one header and %d samples, as the uninterrupted cut" % (len(rows) - 1))
    times = [float(row.split(",")[0]) for row in rows[1:]]
    spacing = [b - a for a, b in zip(times, times[1:])]
    require(max(spacing) - min(spacing) < 1e-9 * times[-1], "the samples are one output interval apart")
    first, reference_first = (float(r[kept + 1].split(",")[2]) for r in (rows, whole_rows))
    require(abs(first - reference_first) <= 0.01 * abs(reference_first),
            "the first sample after the resume, %.3f N, within 1 %% of the uninterrupted cut's %.3f N"
            % (first, reference_first))

    zone = lines_of(os.path.join(resumed, "active_zone.csv"))
    zone_steps = [int(row.split(",")[0]) for row in zone[1:]]
    moved = zone[0].split(",").index("frozen_max_displacement_m")
    require(zone.count(zone[0]) == 1 and zone_steps == sorted(set(zone_steps)) and
            all(float(row.split(",")[moved]) == 0.0 for row in zone[1:]),
            "active_zone.csv: each step once, the frozen soil never moved (%d rows)" % len(zone_steps))

    broken = decktest.read_csv(os.path.join(resumed, "broken.csv"))
    keys = [(int(r["step"]), int(r["atomA"]), int(r["atomB"])) for r in broken]
    last_step, last_count = len(rows[1:]) * sample_steps, int(float(rows[-1].split(",")[5]))
    require(keys == sorted(keys) and len(set(k[1:] for k in keys)) == len(keys) and
            sum(1 for k in keys if k[0] <= last_step) == last_count,
            "broken.csv: %d bonds, each once, in step order, %d of them by the last sample as it counts"
            % (len(keys), last_count))

    vtk, whole_vtk = os.path.join(resumed, "vtk"), os.path.join(whole, "vtk")
    require(frames(vtk) == frames(whole_vtk), "the VTK series has the uninterrupted cut's %d files"
            % len(frames(vtk)))
    times, whole_times = pvd_times(os.path.join(vtk, "bonds.pvd")), pvd_times(os.path.join(whole_vtk, "bonds.pvd"))
    require(len(times) == len(whole_times) and max(abs(a - b) for a, b in zip(times, whole_times)) < 1e-9,
            "bonds.pvd lists the %d frames with the uninterrupted cut's times" % len(times))
    snapshots = [line for line in lines_of(os.path.join(resumed, "soil_positions.dump")) if line == "ITEM: TIMESTEP"]
    require(len(snapshots) == 2, "soil_positions.dump: the start and end snapshots")

    bound = 3.0 * math.sqrt(2.0) * reference["draught_std_N"] / math.sqrt(reference["steady_samples"])
    difference = result["draught_mean_N"] - reference["draught_mean_N"]
    require(abs(difference) <= bound and result["steady_samples"] == reference["steady_samples"],
            "steady draught %.2f N resumed, %.2f N uninterrupted: %+.2f N within %.1f N"
            % (result["draught_mean_N"], reference["draught_mean_N"], difference, bound))
    require(not [n for n in os.listdir(resumed) if n.endswith(".restart")],
            "the restart files are removed once the cut is complete")
    check_refusals(work, cache_dir, resumed)
    decktest.cleanup(work)


if __name__ == "__main__":
    decktest.main(test)
