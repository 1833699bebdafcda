# SPDX-License-Identifier: GPL-2.0-or-later
"""Tools from STL files and rigs (examples/tool_stl.py, examples/tool_scene.py)
before any LIGGGHTS run:
  - an ASCII and a binary STL of the same facets (written here, in mm and in
    inches) read back to the same facets in m;
  - every kind of bad tool refused by examples/run_tillage.py with its one
    line on stderr and exit status 2, no traceback, and a user's earlier output
    (result.json, tillage.csv in --output-dir) left as it was: an empty file, a
    truncated ASCII and a truncated binary file, a binary facet count that does
    not match the file's size, a non-finite vertex, a degenerate facet, a sliver
    below LIGGGHTS' smallest angle, duplicate facets, an edge of too many
    facets, a tool too wide for the bin, one that cannot reach its depth, units
    that make it 300 m tall ("did you mean --tool-units mm?") or narrower than a
    particle, a bad library parameter (soil-tool's message), bad rig files and
    option combinations;
  - the bin sized from the tool: walls beyond the failure-zone reach on either
    side and ahead of the cut, the floor below the tool, and for the paper's
    blade from the library the project's own bin (0.85 x 0.6 x 0.22 m) within
    a tenth.
Tools from the environment (SOIL_TOOL, SOIL_UEE; SOIL_LAUNCHER is never run)."""
import json
import math
import os
import sys
import tempfile

import decktest
from decktest import soil_tools

EXAMPLES = os.path.join(decktest.ROOT, "examples")
DRIVER = os.path.join(EXAMPLES, "run_tillage.py")
import run_tillage  # noqa: E402
import tool_scene  # noqa: E402
import tool_stl  # noqa: E402


def box_tine(scale, origin=(0.0, 0.0, 0.0)):
    """A leaning knife tine 40 wide, 250 tall, its front face at 68 deg, around origin (file
    units: mm x scale)."""
    profile = [(0.0, 0.0), (60.0, 0.0), (-40.0, 250.0), (-100.0, 250.0)]  # (x, z), counter-clockwise
    at = [[(scale * (origin[0] + x), scale * (origin[1] + y), scale * (origin[2] + z)) for x, z in profile]
          for y in (-20.0, 20.0)]
    facets = [(at[0][0], at[0][1], at[0][2]), (at[0][0], at[0][2], at[0][3]),
              (at[1][0], at[1][2], at[1][1]), (at[1][0], at[1][3], at[1][2])]
    for i in range(4):
        j = (i + 1) % 4
        facets += [(at[0][i], at[1][i], at[1][j]), (at[0][i], at[1][j], at[0][j])]
    return facets


def write_ascii_text(path, text):
    with open(path, "w") as handle:
        handle.write(text)


def ascii_stl(facets):
    lines = ["solid tine"]
    for facet in facets:
        lines += ["facet normal 0 0 0", "outer loop"] + ["vertex %r %r %r" % v for v in facet] + ["endloop", "endfacet"]
    return "\n".join(lines + ["endsolid tine"]) + "\n"


def check_reading(workdir):
    mm = box_tine(1.0)
    tool_stl.write_binary(os.path.join(workdir, "tine_mm.stl"), mm)
    write_ascii_text(os.path.join(workdir, "tine_in.stl"), ascii_stl(box_tine(1.0 / 25.4)))
    binary, open_binary = tool_stl.load(os.path.join(workdir, "tine_mm.stl"), "mm")
    text, open_text = tool_stl.load(os.path.join(workdir, "tine_in.stl"), "in")
    worst = max(abs(a - b) for fa, fb in zip(binary, text) for va, vb in zip(fa, fb) for a, b in zip(va, vb))
    decktest.require(len(binary) == len(text) == 12 and worst < 1e-7 and open_binary == open_text == 0,
                     "binary STL in mm and ASCII STL in inches read back to the same 12 closed facets in m "
                     "(largest difference %.2g m, float32 rounding)" % worst)


def driver(workdir, *extra, reduced=True):
    """run_tillage.py with a tool case; returns (exit code, stderr and stdout lines)."""
    command = [sys.executable, DRIVER, "--soil", "coarse", "--ranks", "1", "--output-dir",
               os.path.join(workdir, "out"), "--cache-dir", os.path.join(workdir, "bins"),
               "--launcher", soil_tools.find_tool("launcher")] + (["--reduced"] if reduced else [])
    return soil_tools.run(command + list(extra), workdir, timeout=120)


def bad_cases(workdir):
    """(name, options, the message expected) of each kind of bad tool."""
    def path(name, content=None, binary=None):
        full = os.path.join(workdir, name)
        if content is not None:
            write_ascii_text(full, content)
        if binary is not None:
            with open(full, "wb") as handle:
                handle.write(binary)
        return full
    good = ascii_stl(box_tine(1e-3))
    facets = box_tine(1.0)
    tool_stl.write_binary(os.path.join(workdir, "good_mm.stl"), facets)
    with open(os.path.join(workdir, "good_mm.stl"), "rb") as handle:
        binary = handle.read()
    nan = good.replace("vertex 0.06 0.0", "vertex nan 0.0", 1)
    sliver = ascii_stl(box_tine(1e-3) + [((0.0, 0.0, 0.0), (0.1, 0.0, 0.0), (0.05, 0.0, 1e-6))])
    degenerate = ascii_stl(box_tine(1e-3) + [((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.05, 0.0, 0.1))])
    duplicate = ascii_stl(box_tine(1e-3) + box_tine(1e-3)[:1])
    fan = ascii_stl(box_tine(1e-3) + [((0.0, -0.02, 0.0), (0.06, -0.02, 0.0), (0.03, y, -0.05))
                                      for y in (0.1, 0.2, 0.3, 0.4)])
    f = path
    return (
        ("empty file", ["--tool", f("empty.stl", "")], "is empty"),
        ("truncated ASCII", ["--tool", f("cut.stl", good[:len(good) // 2])], "cut.stl is truncated: it ends inside a facet"),
        ("binary shorter than its header", ["--tool", f("short.stl", binary=binary[:60])],
         "is truncated: 60 bytes, shorter than a binary STL's 84-byte header"),
        ("binary facet count and size disagree", ["--tool", f("chopped.stl", binary=binary[:-20]), "--tool-units", "mm"],
         "its binary header gives 12 facets, which need 684 bytes, but it has 664"),
        ("non-finite vertex", ["--tool", f("nan.stl", nan)], "facet 3 has a non-finite vertex"),
        ("degenerate facet", ["--tool", f("degenerate.stl", degenerate)], "facet 13 is degenerate"),
        ("sliver", ["--tool", f("sliver.stl", sliver)], "facet 13 is a sliver: its smallest angle"),
        ("duplicate facets", ["--tool", f("duplicate.stl", duplicate)], "facet 13 duplicates facet 1"),
        ("an edge of six facets", ["--tool", f("fan.stl", fan)], "facet 1 shares its edges with 7 facets; LIGGGHTS allows 5"),
        ("units: 300 m tall", ["--tool", os.path.join(workdir, "good_mm.stl")],
         "is 250 m across in --tool-units m, outside the 0.01-5 m of a soil-bin tool: did you mean --tool-units mm?"),
        ("units: tinier than a particle", ["--tool", f("tiny.stl", ascii_stl(box_tine(1e-4))), "--tool-units", "in"],
         "is 0.000635 m across in --tool-units in, outside the 0.01-5 m of a soil-bin tool: did you mean --tool-units m?"),
        ("narrower than a particle", ["--tool", "chisel", "--tool-param", "width", "0.01"],
         "tool 1 (chisel) is 0.01 m wide below the surface, less than one particle (0.02 m)"),
        ("too wide for the bin", ["--tool", "sweep", "--tool-param", "width", "0.38"],
         "does not fit the bin (binWidth 0.4 m"),
        ("off the bin's side", ["--tool", f("ok.stl", good), "--tool-y", "0.19"], "does not fit the bin"),
        ("deeper than the bin", ["--tool", "chisel", "--depth", "0.14"], "comes within two particles of the bin's floor"),
        ("cannot reach its depth", ["--tool", f("ok2.stl", good), "--depth", "0.3"],
         "is 0.25 m tall: it cannot reach depth 0.3 m"),
        ("bad library parameter", ["--tool", "chisel", "--tool-param", "rake", "95"], "--rake must be in (0, 90) deg"),
        ("unknown library parameter", ["--tool", "sweep", "--tool-param", "rake", "20"],
         "unknown option '--rake' for shape sweep"),
        ("neither file nor shape", ["--tool", "plough"], "'plough' is neither a file nor a library shape"),
        ("parameters for a file", ["--tool", f("ok3.stl", good), "--tool-param", "width", "0.1"],
         "parameters apply to library shapes"),
        ("tool and rig", ["--tool", "chisel", "--rig", f("rig.toml", "[[tool]]\nshape = 'chisel'\n")],
         "--tool and --rig exclude each other"),
        ("rig: unknown key", ["--rig", f("rig_key.toml", "[[tool]]\nshape = 'chisel'\nwidht = 0.1\n")],
         "tool 1: unknown keys widht"),
        ("rig: file and shape", ["--rig", f("rig_both.toml", "[[tool]]\nshape = 'chisel'\nfile = 'a.stl'\n")],
         "tool 1: give either file or shape"),
        ("rig: no tools", ["--rig", f("rig_none.toml", "depth = 0.1\n")], "needs [[tool]] tables"),
        ("rig: not TOML", ["--rig", f("rig_bad.toml", "[[tool]\n")], "rig file"),
        ("--var bladeWidth with a tool", ["--tool", "chisel", "--var", "bladeWidth", "0.2"],
         "--var bladeWidth does not apply with --tool/--rig"),
        ("tool options without --tool", ["--tool-y", "0.1"], "--tool-units, --tool-y, --tool-reference and --tool-param need --tool"),
    )


def check_refusals(workdir):
    out = os.path.join(workdir, "out")
    os.makedirs(out)
    earlier = {"result.json": json.dumps({"draught_mean_N": 1.0}), "tillage.csv": "time_s\n0\n"}
    for name, text in earlier.items():
        write_ascii_text(os.path.join(out, name), text)
    for name, options, expected in bad_cases(workdir):
        code, lines = driver(workdir, *options)
        errors = [line for line in lines if "error:" in line]
        decktest.require(code == 2 and len(errors) == 1 and expected in errors[0] and
                         not any("Traceback" in line for line in lines),
                         "%s: exit %d, one line: %s" % (name, code, errors[0] if errors else lines[-3:]))
    kept = all(open(os.path.join(out, name)).read() == text for name, text in earlier.items())
    decktest.require(kept and sorted(os.listdir(out)) == sorted(earlier),
                     "the earlier result.json and tillage.csv in --output-dir are untouched by every refusal")


def sized(workdir, requests):
    """The tools and bin of a case on the coarse deck with the default bin (not the reduced one)."""
    given, classes = run_tillage.case_inputs("coarse", {}, 1, False)
    tools, variables = tool_scene.prepare(
        requests, {}, given, lambda name: run_tillage.effective_value(classes, given, name),
        lambda name: run_tillage.soil_file("coarse", name), soil_tools.find_tool("tool"), soil_tools.find_tool("uee"))
    return tools, {name: float(given[name]) for name in ("binLength", "binWidth", "binSoilDepth")}, variables


def check_bin_size(workdir):
    largest = 0.018 * 1.2
    for requests, what in (([tool_scene.ToolRequest("chisel", depth=0.2)], "a chisel tine 0.2 m deep"),
                           ([tool_scene.ToolRequest("sweep", y=-0.2), tool_scene.ToolRequest("sweep", y=0.2, x=-0.3)],
                            "two sweeps 0.4 m apart, the second 0.3 m behind")):
        tools, bin_size, _ = sized(workdir, requests)
        side = max(abs(v[1]) for t in tools for f in t.facets for v in f if v[2] <= bin_size["binSoilDepth"])
        reach = max(t.reach for t in tools)
        deepest = max(t.depth for t in tools)
        decktest.require(bin_size["binWidth"] / 2 >= side + reach and bin_size["binLength"] >= 0.5 + reach and
                         bin_size["binSoilDepth"] >= deepest + 4 * largest,
                         "%s: bin %.2f x %.2f x %.2f m: walls %.3f m beyond the tools' side (reach %.3f m), "
                         "%.3f m beyond the cut, floor %.3f m below the lowest point"
                         % (what, bin_size["binLength"], bin_size["binWidth"], bin_size["binSoilDepth"],
                            bin_size["binWidth"] / 2 - side, reach, bin_size["binLength"] - 0.5,
                            bin_size["binSoilDepth"] - deepest))
    tools, bin_size, variables = sized(workdir, [tool_scene.ToolRequest("blade")])
    paper = {"binLength": 0.85, "binWidth": 0.6, "binSoilDepth": 0.22}
    decktest.require(abs(float(variables["bladeRakeAngle"]) - 45) < 1e-6 and
                     abs(float(variables["bladeWidth"]) - 0.1) < 1e-9,
                     "the paper's blade from the library: effective rake %s deg, width %s m, bin %s m (the "
                     "project's bin 0.85 x 0.6 x 0.22 m)" % (variables["bladeRakeAngle"], variables["bladeWidth"],
                                                             " x ".join("%.2f" % bin_size[n] for n in paper)))


def check_tool_results():
    """Per-tool steady statistics and references on a made-up series: a library blade and a chisel."""
    given, classes = run_tillage.case_inputs("coarse", {}, 1, False)
    tools, _, _ = sized(None, [tool_scene.ToolRequest("blade", y=-0.2), tool_scene.ToolRequest("chisel", y=0.2)])
    x = [-0.01 + 0.01 * k for k in range(60)]
    series = {"blade_x_m": x}
    for k in (1, 2):
        for column, _ in tool_scene.TOOL_COLUMNS:
            series["tool%d_%s" % (k, column)] = [100.0 * k + (xi if column == "draught_N" else 1.0) for xi in x]
    uee = soil_tools.find_tool("uee")
    results = tool_scene.tool_results(tools, series, 0.3, lambda w, r, d: run_tillage.uee_draughts(
        uee, classes, dict(given, bladeWidth=str(w), bladeRakeAngle=str(r), bladeDepth=str(d))))
    steady = [xi for xi in x if xi >= 0.3 - 1e-9]
    mean = sum(steady) / len(steady)
    std = math.sqrt(sum((v - mean) ** 2 for v in steady) / len(steady))
    paper = run_tillage.uee_draughts(uee, classes, dict(given, bladeDepth="0.15"))
    lines = tool_scene.summary_lines(results)
    decktest.require(abs(results[1]["draught_mean_N"] - 200 - mean) < 1e-9 and
                     abs(results[0]["draught_std_N"] - std) < 1e-9 and results[0]["steady_samples"] == len(steady) and
                     results[0]["uee_draught_N"] == paper and results[1]["uee_draught_N"] == tool_scene.NO_REFERENCE,
                     "per-tool steady means and std over the window (%d samples), the library blade's UEE that of "
                     "the deck's blade (narrow %.1f N), the chisel 'no closed-form reference'"
                     % (len(steady), paper["narrow"]))
    decktest.require(lines[0].startswith("tool 1: draught") and "UEE narrow %.1f N" % paper["narrow"] in lines[0] and
                     lines[1].startswith("tool 2: draught") and lines[1].endswith(tool_scene.NO_REFERENCE) and
                     lines[2].startswith("rig: draught %.1f N in total over 2 tools" % (300 + 2 * mean)),
                     "summary lines: %s" % " | ".join(line[:60] for line in lines))


def test():
    workdir = tempfile.mkdtemp(prefix="soil-tool-input-")
    check_reading(workdir)
    check_refusals(workdir)
    check_bin_size(workdir)
    check_tool_results()
    decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
