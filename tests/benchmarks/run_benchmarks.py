#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Cost of the parallel bond and of the tillage cut, measured in interleaved rounds.

    python3 tests/benchmarks/run_benchmarks.py [--rounds 3] [--steps 1000] [--only kernel,block,bed,push,cut,weak]
        [--launcher build/liggghts-soil] [--stock /usr/bin/liggghts] [--bed-data FILE] [--csv FILE]

Every configuration runs once per round, all of them in turn, so a drift of the
machine's speed touches them alike; the table gives each one's median LIGGGHTS
loop time and its ratio to the stock unbonded run of the same scene, and the
extra time per bond and step of the bonded runs. tests/README.md explains the
configurations and keeps the last table."""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "examples"))
from soil_tools import LOOP_LINE as LOOP  # noqa: E402  (examples/soil_tools.py)
BONDS = re.compile(r"^bonds: (\S+) intact")
BONDS_AT_END = re.compile(r"^bonds at the end: (\S+) intact")
BUILDS = re.compile(r"^Neighbor list builds = (\d+)")

# (scene, name, entry point, cohesion model, bonded)
DECK_CONFIGURATIONS = [
    ("stock unbonded", "stock", "off", 0),
    ("unbonded", "soil", "off", 0),
    ("bond model, no bonds", "soil", "parallel_bond", 0),
    ("bonded", "soil", "parallel_bond", 1),
    ("bonded, bending and twisting off", "soil", "parallel_bond bending off twisting off", 1),
]
SCENE_DECKS = {"block": "bond_cost.in", "bed": "bed_cost.in", "push": "bed_cost.in"}
# The push scene: the bed driven by a piston at this speed (bed_cost.in, pistonSpeed).
PISTON_SPEED = "1.0"


def run_deck(command, workdir):
    """Loop time (s), steps, atoms and neighbour-list builds of the timed (last) run, and the
    intact bonds printed before it (and after it, where bonds break)."""
    proc = subprocess.run(command, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          encoding="utf-8", errors="replace")
    lines = proc.stdout.splitlines()
    loops = [LOOP.match(line) for line in lines]
    loops = [m for m in loops if m]
    if proc.returncode != 0 or not loops:
        sys.exit("run_benchmarks.py: %s failed (exit %d):\n%s"
                 % (" ".join(command), proc.returncode, "\n".join(lines[-15:])))
    def printed(pattern, absent):
        found = [float(m.group(1)) for m in (pattern.match(line) for line in lines) if m]
        return found[-1] if found else absent
    last = loops[-1]
    bonds = printed(BONDS, 0.0)
    return {"loop_s": float(last.group(1)), "ranks": int(last.group(2)), "steps": int(last.group(3)),
            "atoms": int(last.group(4)), "bonds": bonds, "bonds_at_end": printed(BONDS_AT_END, bonds),
            "builds": int(printed(BUILDS, 0))}


def deck_command(args, scene, entry, cohesion, bonded):
    binary = args.stock if entry == "stock" else args.launcher
    command = [binary, "-in", os.path.join(HERE, SCENE_DECKS[scene]), "-log", "none",
               "-var", "cohesionModel", cohesion, "-var", "bonded", str(bonded),
               "-var", "benchmarkSteps", str(args.steps)]
    if scene in ("bed", "push"):
        command += ["-var", "bedData", args.bed_data]
    if scene == "push":
        command += ["-var", "pistonSpeed", PISTON_SPEED]
    return command


def run_cut(args, ranks, workdir, variables=()):
    """Loop time and particle-steps per second per rank of the coarse deck's cut stage (the
    settled bin comes from the cache, built on first use)."""
    output = os.path.join(workdir, "cut-np%d-%s" % (ranks, "-".join(variables) or "default"))
    command = [sys.executable, os.path.join(REPO, "examples", "run_tillage.py"), "--soil", "coarse",
               "--ranks", str(ranks), "--launcher", args.launcher, "--output-dir", output,
               "--cache-dir", args.cut_cache]
    for name, value in zip(variables[::2], variables[1::2]):
        command += ["--var", name, value]
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8",
                          errors="replace")
    if proc.returncode != 0:
        sys.exit("run_benchmarks.py: %s failed:\n%s" % (" ".join(command), proc.stdout[-3000:]))
    with open(os.path.join(output, "result.json")) as handle:
        loops = json.load(handle)["cut_loops"]
    return {"loop_s": loops["loop_s"], "ranks": ranks, "steps": loops["steps"],
            "atoms": loops["particle_steps"] / max(loops["steps"], 1), "bonds": 0.0,
            "rate": loops["particle_steps_per_s_per_rank"]}


def kernel_runners(args):
    """Runners of the two kernel rows (soil-kernel-benchmark, fastest of 3 rounds, ns per bond
    and step): the batch path ("fastest") runs the program, and the one-bond row, which follows it
    in the same round, reads its "one by one" line from that same run."""
    output = {}

    def figure(path):
        match = re.search(r"^%s: (\S+) ns per bond and step" % path, output["text"], re.M)
        if not match:
            sys.exit("run_benchmarks.py: %s printed no %r line:\n%s" % (args.kernel_benchmark, path, output["text"]))
        nanoseconds = float(match.group(1))
        return {"loop_s": nanoseconds * 1e-9, "ranks": 1, "steps": 1, "atoms": 0, "bonds": 1.0,
                "kernel_ns": nanoseconds}

    def batches(workdir):
        proc = subprocess.run([args.kernel_benchmark, "3"], cwd=workdir, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, encoding="utf-8")
        if proc.returncode != 0:
            sys.exit("run_benchmarks.py: %s failed:\n%s" % (args.kernel_benchmark, proc.stdout))
        output["text"] = proc.stdout
        return figure("fastest")

    return batches, lambda workdir: figure("one by one")


def configurations(args):
    """(scene, label, runner) for every configuration asked for."""
    chosen = []
    if "kernel" in args.only:
        batches, one_by_one = kernel_runners(args)
        chosen.append(("kernel", "bond kernel alone, in batches (the adapter's path)", batches))
        chosen.append(("kernel", "bond kernel alone, one bond at a time", one_by_one))
    for scene in ("block", "bed", "push"):
        if scene in args.only:
            for label, entry, cohesion, bonded in DECK_CONFIGURATIONS:
                command = deck_command(args, scene, entry, cohesion, bonded)
                chosen.append((scene, label, lambda workdir, c=command: run_deck(c, workdir)))
    if "cut" in args.only:
        for ranks in (1, 2):
            chosen.append(("cut", "coarse cut, %d rank%s" % (ranks, "s" if ranks > 1 else ""),
                           lambda workdir, r=ranks: run_cut(args, r, workdir)))
    if "weak" in args.only:
        # Weak scaling: the same particles per rank (a bin half as wide on one rank; the deck
        # splits the bin across its width), every particle computed (no active zone).
        for ranks, width in ((1, "0.3"), (2, "0.6")):
            chosen.append(("weak", "cut, bin %s m wide, %d rank%s" % (width, ranks, "s" if ranks > 1 else ""),
                           lambda workdir, r=ranks, w=width: run_cut(
                               args, r, workdir, ("binWidth", w, "activeZone", "0"))))
    return chosen


def summarise(samples):
    """One row per configuration: medians, ratios to the scene's stock run, ns per bond-step."""
    rows = []
    for (scene, label), runs in samples.items():
        median = statistics.median(r["loop_s"] for r in runs)
        rows.append({"scene": scene, "configuration": label, "rounds": len(runs), "median_loop_s": median,
                     "min_loop_s": min(r["loop_s"] for r in runs), "max_loop_s": max(r["loop_s"] for r in runs),
                     "steps": runs[0]["steps"], "atoms": runs[0]["atoms"], "ranks": runs[0]["ranks"],
                     "bonds": runs[0]["bonds"], "bonds_at_end": runs[0].get("bonds_at_end", runs[0]["bonds"]),
                     "neighbor_builds": runs[0].get("builds", "")})
    by_key = {(row["scene"], row["configuration"]): row for row in rows}
    for row in rows:
        stock = by_key.get((row["scene"], "stock unbonded"))
        unbonded = by_key.get((row["scene"], "unbonded"))
        row["ratio_to_stock"] = row["median_loop_s"] / stock["median_loop_s"] if stock else float("nan")
        row["ns_per_bond_step"] = float("nan")
        if row["scene"] == "kernel":
            row["ns_per_bond_step"] = row["median_loop_s"] * 1e9
        elif row["bonds"] > 0 and unbonded:
            # Where bonds break (push), per bond intact on average: the mean of start and end.
            intact = 0.5 * (row["bonds"] + row["bonds_at_end"])
            row["ns_per_bond_step"] = ((row["median_loop_s"] - unbonded["median_loop_s"]) /
                                       (intact * row["steps"]) * 1e9)
        row["particle_steps_per_s_per_rank"] = (row["atoms"] * row["steps"] / row["median_loop_s"] /
                                                row["ranks"]) if row["atoms"] else float("nan")
    one_rank = by_key.get(("cut", "coarse cut, 1 rank"))
    two_ranks = by_key.get(("cut", "coarse cut, 2 ranks"))
    if one_rank and two_ranks:
        two_ranks["speedup_over_1_rank"] = one_rank["median_loop_s"] / two_ranks["median_loop_s"]
    weak_one = by_key.get(("weak", "cut, bin 0.3 m wide, 1 rank"))
    weak_two = by_key.get(("weak", "cut, bin 0.6 m wide, 2 ranks"))
    if weak_one and weak_two:
        weak_two["weak_scaling_efficiency"] = weak_one["median_loop_s"] / weak_two["median_loop_s"]
    return rows


def print_table(rows, load):
    print("load average at the start: %s" % load)
    print("%-6s %-34s %9s %9s %9s %7s %11s %12s" % ("scene", "configuration", "median_s", "min_s", "max_s",
                                                   "x_stock", "ns/bond-step", "p-steps/s/rank"))
    for row in rows:
        print("%-6s %-34s %9.3f %9.3f %9.3f %7.2f %11.1f %12.3g" % (
            row["scene"], row["configuration"], row["median_loop_s"], row["min_loop_s"], row["max_loop_s"],
            row["ratio_to_stock"], row["ns_per_bond_step"], row["particle_steps_per_s_per_rank"]))
        if "speedup_over_1_rank" in row:
            print("%-6s %-34s %9.2f x the 1-rank speed" % ("", "", row["speedup_over_1_rank"]))
        if "weak_scaling_efficiency" in row:
            print("%-6s %-34s %9.2f weak-scaling efficiency (1-rank time / 2-rank time)"
                  % ("", "", row["weak_scaling_efficiency"]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (>= 1, default 3)")
    parser.add_argument("--steps", type=int, default=1000,
                        help="timed steps of the block, bed and push (default 1000)")
    parser.add_argument("--only", default="kernel,block,bed,push,cut",
                        help="comma-separated scenes: kernel, block, bed, push, cut, weak "
                             "(default kernel,block,bed,push,cut)")
    parser.add_argument("--kernel-benchmark", default=os.path.join(REPO, "build", "soil-kernel-benchmark"))
    parser.add_argument("--launcher", default=os.path.join(REPO, "build", "liggghts-soil"))
    parser.add_argument("--stock", default="/usr/bin/liggghts", help="Debian's LIGGGHTS")
    parser.add_argument("--bed-data", default=os.path.join(REPO, "build", "benchmarks", "bed.data"))
    parser.add_argument("--cut-cache", default=os.path.join(REPO, "build", "benchmarks", "bins"))
    parser.add_argument("--csv", default=os.path.join(REPO, "build", "benchmarks", "benchmarks.csv"))
    args = parser.parse_args(argv)
    args.only = set(args.only.split(","))
    if args.rounds < 1 or args.steps < 1 or not args.only <= {"kernel", "block", "bed", "push", "cut", "weak"}:
        parser.error("--rounds and --steps must be >= 1, --only a list of kernel, block, bed, push, cut, weak")
    if args.only & {"bed", "push"} and not os.path.exists(args.bed_data):
        parser.error("no bed data file %s: make it with bed_make.in (run.sh does)" % args.bed_data)
    load = open("/proc/loadavg").read().split()[:3]
    workdir = tempfile.mkdtemp(prefix="soil-benchmarks-")
    samples = {}
    chosen = configurations(args)
    for round_index in range(args.rounds):
        for scene, label, runner in chosen:
            result = runner(workdir)
            samples.setdefault((scene, label), []).append(result)
            figure = ("%8.1f ns per bond-step" % result["kernel_ns"] if "kernel_ns" in result
                      else "%8.3f s" % result["loop_s"])
            print("round %d/%d  %-6s %-34s %s" % (round_index + 1, args.rounds, scene, label, figure),
                  flush=True)
    rows = summarise(samples)
    print_table(rows, " ".join(load))
    os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
    with open(args.csv, "w", newline="") as handle:
        fields = ["scene", "configuration", "rounds", "median_loop_s", "min_loop_s", "max_loop_s", "steps",
                  "atoms", "ranks", "bonds", "bonds_at_end", "neighbor_builds", "ratio_to_stock", "ns_per_bond_step",
                  "particle_steps_per_s_per_rank", "speedup_over_1_rank", "weak_scaling_efficiency"]
        writer = csv.DictWriter(handle, fieldnames=fields, restval="")
        writer.writeheader()
        writer.writerows(rows)
    print("table written to %s" % args.csv)
    shutil.rmtree(workdir, ignore_errors=True)  # the runs' own files: the CSV holds what they measured
    return 0


if __name__ == "__main__":
    sys.exit(main())
