#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Tools of the library in the coarse soil (examples/README.md, "Tools and rigs"):
a chisel tine at three depths, two tines side by side at three spacings beside a
single tine (draught per tine against spacing), and a sweep.

    python3 examples/tool_study.py [--ranks 2] [--output-dir DIR] [--figures DIR]

Each case is examples/run_tillage.py's run_case() with --tool or a rig; a case
whose result.json is there already is read back, not run again. Writes
tool_study.csv, tool_study.png (draught against depth and spacing) and the
sweep's force history and heave map into --figures (default examples/tools)."""
import argparse
import csv
import json
import os
import shutil
import sys

import run_tillage
import soil_tools
import tool_scene

EXAMPLES_DIR = os.path.dirname(os.path.abspath(__file__))
# One bin for every case, the size run_tillage.py gives the widest rig (0.3 m apart at 0.1 m)
# and the deepest tine (0.15 m) (0.76 x 0.82 x 0.19 m and 0.84 x 0.72 x 0.24 m), at the quick
# preset's resolution (d = 0.027 m; examples/ACCURACY.md): trends, not converged draughts.
BIN = {"binLength": "0.84", "binWidth": "0.82", "binSoilDepth": "0.24", "preset": "quick"}
DEPTHS = (0.1, 0.125, 0.15)           # chisel tine, m
SPACING_DEPTH = 0.1                   # m; the single tine at this depth is the first depth's case
SPACINGS = (0.1, 0.2, 0.3)            # centre to centre, m
SWEEP_DEPTH = 0.1                     # m


def cases():
    """(name, tool requests)."""
    tool = tool_scene.ToolRequest
    found = [("chisel_depth_%g" % d, [tool("chisel", depth=d)]) for d in DEPTHS]
    found += [("chisel_pair_%g" % s, [tool("chisel", y=-s / 2, depth=SPACING_DEPTH),
                                      tool("chisel", y=s / 2, depth=SPACING_DEPTH)]) for s in SPACINGS]
    found.append(("sweep_%g" % SWEEP_DEPTH, [tool("sweep", depth=SWEEP_DEPTH)]))
    return found


def run_all(output_dir, ranks):
    results = {}
    for name, requests in cases():
        case_dir = os.path.join(output_dir, name)
        path = os.path.join(case_dir, "result.json")
        if not os.path.exists(path):
            print("%s: running" % name, flush=True)
            result = run_tillage.run_case("coarse", dict(BIN), ranks, output_dir=case_dir,
                                          cache_dir=os.path.join(output_dir, "bins"), tools=requests,
                                          report=lambda line: None)
            print(run_tillage.summary(result), flush=True)
        with open(path) as handle:
            results[name] = json.load(handle)
    return results


def rows(results):
    table = []
    for name, result in results.items():
        for tool in result["tools"]:
            table.append({"case": name, "tool": tool["tool"], "shape": tool["label"], "y_m": tool["y_m"],
                          "depth_m": tool["depth_m"], "draught_N": round(tool["draught_mean_N"], 1),
                          "draught_std_N": round(tool["draught_std_N"], 1),
                          "vertical_N": round(tool["vertical_mean_N"], 1), "lateral_N": round(tool["lateral_mean_N"], 1),
                          "moment_y_Nm": round(tool["moment_y_mean_Nm"], 2), "particles": result["particles"],
                          "furrow_width_m": result["soil_response"].get("furrow_width_m", ""),
                          "furrow_depth_m": result["soil_response"].get("furrow_depth_m", "")})
    return table


def plot(results, figures):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (depth_axes, spacing_axes) = plt.subplots(1, 2, figsize=(11, 4.3))
    tines = [results["chisel_depth_%g" % d]["tools"][0] for d in DEPTHS]
    for key, label, colour in (("draught", "draught (bars: std of its 0.005 s samples)", "tab:blue"),
                               ("vertical", "vertical (down)", "tab:orange")):
        depth_axes.errorbar(DEPTHS, [t["%s_mean_N" % key] for t in tines],
                            yerr=[t["draught_std_N"] for t in tines] if key == "draught" else None,
                            marker="o", color=colour, capsize=3, label=label)
    depth_axes.set_xlabel("working depth of the point (m)")
    depth_axes.set_ylabel("steady force on the tine (N)")
    depth_axes.set_title("chisel tine (w 0.05 m, point 25 deg), coarse soil, preset quick")
    depth_axes.grid(alpha=0.3)
    depth_axes.legend(fontsize=8)
    single = results["chisel_depth_%g" % SPACING_DEPTH]["tools"][0]["draught_mean_N"]
    for k, marker in ((0, "<"), (1, ">")):
        spacing_axes.plot(SPACINGS, [results["chisel_pair_%g" % s]["tools"][k]["draught_mean_N"] for s in SPACINGS],
                          marker=marker, linestyle="none", label="tine %d of the pair" % (k + 1))
    spacing_axes.plot(SPACINGS, [sum(t["draught_mean_N"] for t in results["chisel_pair_%g" % s]["tools"]) / 2
                                 for s in SPACINGS], color="tab:green", marker="o", label="mean per tine")
    spacing_axes.axhline(single, color="black", linestyle="--", label="one tine alone %.0f N" % single)
    spacing_axes.set_xlabel("tine spacing, centre to centre (m)")
    spacing_axes.set_ylabel("steady draught per tine (N)")
    spacing_axes.set_title("two tines side by side, depth %g m" % SPACING_DEPTH)
    spacing_axes.grid(alpha=0.3)
    spacing_axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(os.path.join(figures, "tool_study.png"), dpi=110)
    plt.close(figure)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--output-dir", default=os.path.join(EXAMPLES_DIR, "output", "tool_study"))
    parser.add_argument("--figures", default=os.path.join(EXAMPLES_DIR, "tools"))
    args = parser.parse_args(argv)
    results = run_all(os.path.abspath(args.output_dir), args.ranks)
    os.makedirs(args.figures, exist_ok=True)
    table = rows(results)
    with open(os.path.join(args.figures, "tool_study.csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(table[0]))
        writer.writeheader()
        writer.writerows(table)
    plot(results, args.figures)
    sweep = results["sweep_%g" % SWEEP_DEPTH]
    for name in ("plot_png", "heave_map_png"):
        if name in sweep:
            shutil.copy(sweep[name], os.path.join(args.figures, "sweep_" + os.path.basename(sweep[name])))
    return 0


if __name__ == "__main__":
    sys.exit(soil_tools.run_main("tool_study.py", main))
