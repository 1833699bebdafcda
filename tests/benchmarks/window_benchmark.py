#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Cost and draught of the travelling window of the active zone (fix active_zone/mesh with its
rest keywords, activeZoneRefreeze 1) against every particle computed (activeZone 0).

    python3 tests/benchmarks/window_benchmark.py [--decks coarse,fine] [--seeds S1,S2,S3]
        [--long] [--reduced] [--ranks 2] [--rounds 1] [--launcher L --blade B --uee U]
        [--cache-dir build/benchmarks/bins] [--output-dir build/benchmarks/window] [--csv FILE]

For each deck and seed the cut runs with the window and without a zone, in turn (both from the
same cached bin, built by the first of them); --long adds the coarse deck's window in a 2.55 m
bin (binLength 2.55, cutLength 2.2, steadyStartDistance 1.2) and its 0.85 m bin, each seed, to
compare the cost per metre of blade travel. The table: LIGGGHTS' loop time of each cut, its cost
per metre of travel (cutLength + bladeStartGap), the steady draught and the frozen share averaged
over the cut's rows of active_zone.csv; then per deck the speed-up (median over seeds of the
loop-time ratio), the draughts' mean and sample std over seeds and whether the window's mean lies
within the seeds' spread of the mean without a zone; and the long bin's cost per metre over the
short bin's. tests/README.md, "Window benchmark", keeps the figures."""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DRIVER = os.path.join(REPO, "examples", "run_tillage.py")
LONG_BIN = {"binLength": "2.55", "cutLength": "2.2", "steadyStartDistance": "1.2"}
DEFAULT_CUT, DEFAULT_GAP = 0.5, 0.01  # the decks' cutLength and bladeStartGap (m)
CONFIGURATIONS = (("window", {}), ("off", {"activeZone": "0"}))


def cut(args, deck, seed, label, variables):
    output_dir = os.path.join(args.output_dir, "%s-%s-%s" % (deck, seed, label))
    command = [sys.executable, DRIVER, "--soil", deck, "--ranks", str(args.ranks),
               "--output-dir", output_dir, "--cache-dir", args.cache_dir]
    command += ["--reduced"] if args.reduced else []
    for option in ("launcher", "blade", "uee"):
        if getattr(args, option):
            command += ["--" + option, getattr(args, option)]
    for name, value in dict(variables, particleSeed=seed).items():
        command += ["--var", name, str(value)]
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8",
                          errors="replace")
    if proc.returncode != 0:
        sys.exit("window_benchmark.py: %s failed (exit %d):\n%s"
                 % (" ".join(command), proc.returncode, proc.stdout[-3000:]))
    with open(os.path.join(output_dir, "result.json")) as handle:
        result = json.load(handle)
    travel = float(result["variables"].get("cutLength", DEFAULT_CUT)) + DEFAULT_GAP
    zone_log = os.path.join(output_dir, "active_zone.csv")
    share = float("nan")
    if os.path.exists(zone_log):
        with open(zone_log) as handle:
            share = statistics.mean(float(row["frozen_share"]) for row in csv.DictReader(handle))
    row = {"deck": deck, "seed": seed, "case": label, "loop_s": result["cut_loops"]["loop_s"],
           "travel_m": travel, "s_per_m": result["cut_loops"]["loop_s"] / travel,
           "draught_N": result["draught_mean_N"], "draught_std_N": result["draught_std_N"],
           "frozen_share_mean": share}
    print("%-6s %-10s %-12s loop %8.2f s  %7.2f s/m  draught %7.1f N  frozen share %.3f"
          % (deck, seed, label, row["loop_s"], row["s_per_m"], row["draught_N"], share), flush=True)
    return row


def summary(rows, decks):
    for deck in decks:
        by = {case: {r["seed"]: r for r in rows if r["deck"] == deck and r["case"] == case}
              for case in ("window", "off", "long window")}
        seeds = sorted(set(by["window"]) & set(by["off"]))
        if seeds:
            ratios = [by["off"][s]["loop_s"] / by["window"][s]["loop_s"] for s in seeds]
            means = {case: [by[case][s]["draught_N"] for s in seeds] for case in ("window", "off")}
            spread = statistics.stdev(means["off"]) if len(seeds) > 1 else float("nan")
            difference = statistics.mean(means["window"]) - statistics.mean(means["off"])
            verdict = ("one seed, no spread" if len(seeds) < 2 else
                       "within the spread" if abs(difference) <= spread else "OUTSIDE the spread")
            print("%s: speed-up over activeZone 0 %.2f x (median of %s); steady draught %.1f N with the window, "
                  "%.1f N without (seeds' std %.1f N): difference %+.1f N, %s"
                  % (deck, statistics.median(ratios), ", ".join("%.2f" % r for r in ratios),
                     statistics.mean(means["window"]), statistics.mean(means["off"]), spread, difference, verdict))
        long_seeds = sorted(set(by["long window"]) & set(by["window"]))
        if long_seeds:
            ratios = [by["long window"][s]["s_per_m"] / by["window"][s]["s_per_m"] for s in long_seeds]
            print("%s: 2.55 m bin costs %.2f x the 0.85 m bin per metre of travel (median of %s)"
                  % (deck, statistics.median(ratios), ", ".join("%.2f" % r for r in ratios)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--decks", default="coarse,fine")
    parser.add_argument("--seeds", default="15485863,49979687,67867967")
    parser.add_argument("--long", action="store_true", help="add the coarse 2.55 m bin")
    parser.add_argument("--reduced", action="store_true", help="the small test scene (to try the script)")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--launcher")
    parser.add_argument("--blade")
    parser.add_argument("--uee")
    parser.add_argument("--cache-dir", default=os.path.join(REPO, "build", "benchmarks", "bins"))
    parser.add_argument("--output-dir", default=os.path.join(REPO, "build", "benchmarks", "window"))
    parser.add_argument("--csv", help="default <output-dir>/window.csv")
    args = parser.parse_args()
    decks = [d for d in args.decks.split(",") if d]
    seeds = [s for s in args.seeds.split(",") if s]
    if not decks or not seeds or args.ranks < 1 or args.rounds < 1 or any(d not in ("coarse", "fine") for d in decks):
        print("window_benchmark.py: error: --decks takes coarse and/or fine, --seeds one or more primes, "
              "--ranks and --rounds >= 1", file=sys.stderr)
        return 2
    os.makedirs(args.output_dir, exist_ok=True)
    rows = []
    for _ in range(args.rounds):
        for deck in decks:
            for seed in seeds:
                for label, variables in CONFIGURATIONS:
                    rows.append(cut(args, deck, seed, label, variables))
                if args.long and deck == "coarse":
                    rows.append(cut(args, deck, seed, "long window", LONG_BIN))
    path = args.csv or os.path.join(args.output_dir, "window.csv")
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    load = os.getloadavg()
    print("load average %.2f %.2f %.2f; table in %s" % (load[0], load[1], load[2], path))
    summary(rows, decks)
    return 0


if __name__ == "__main__":
    sys.exit(main())
