# SPDX-License-Identifier: GPL-2.0-or-later
"""Tools from STL files or the soil-tool library, alone or as a rig, in the
tillage scene of examples/run_tillage.py (--tool, --rig): the tool requests,
their placement in the bin, the bin's size, the LIGGGHTS include files of the
meshes and their force columns (examples/common/blade.in and output.in with
toolMode tools), and the forces per tool. Everything is checked before
LIGGGHTS starts; a refusal is a SoilError (exit status 2). examples/README.md,
"Tools and rigs"."""
import math
import os
import re
import subprocess
import tempfile
import tomllib
from dataclasses import dataclass, field

import tool_stl
from soil_tools import SoilError

SHAPES = ("blade", "chisel", "sweep", "subsoiler")
# Set for the deck from the tools: the governing tool's for the active zone's reach and the checks.
TOOL_SET_VARIABLES = ("bladeWidth", "bladeRakeAngle", "bladeDepth")
MESHES_FILE, SERIES_FILE = "tool_meshes.in", "tool_series.in"
NO_REFERENCE = "no closed-form reference for this tool"
RIG_KEYS = {"file", "shape", "parameters", "units", "y", "x", "depth", "reference", "name"}
TOOL_COLUMNS = (("draught_N", "-f_toolForce%d[1]"), ("vertical_N", "-f_toolForce%d[3]"),
                ("lateral_N", "f_toolForce%d[2]"), ("moment_x_Nm", "f_toolForce%d[4]"),
                ("moment_y_Nm", "f_toolForce%d[5]"), ("moment_z_Nm", "f_toolForce%d[6]"))


@dataclass
class ToolRequest:
    """One tool as asked for: a file (with its units) or a library shape (with
    soil-tool parameters, SI), its lateral centre y, its front x relative to the
    rig's foremost front, its depth (None: the scene's), a moment reference point
    in the file's own coordinates and units (None: the lowest point)."""
    source: str
    units: str = "m"
    parameters: dict = field(default_factory=dict)
    y: float = 0.0
    x: float = 0.0
    depth: float = None
    reference: tuple = None
    name: str = None

    @property
    def shape(self):
        return self.source if self.source in SHAPES else None


@dataclass
class PlacedTool:
    """A tool in the bin at the start of the cut (m): facets, reference point,
    working width below the surface, effective rake, failure-zone reach."""
    request: ToolRequest
    label: str
    facets: list
    reference: tuple
    depth: float
    working_width: float
    rake_deg: float
    reach: float = 0.0
    open_edges: int = 0


def number(value, what):
    try:
        result = float(value)
    except (TypeError, ValueError):
        raise SoilError("%s must be a number (got %r)" % (what, value))
    if not math.isfinite(result):
        raise SoilError("%s must be finite (got %r)" % (what, value))
    return result


def from_arguments(args):
    """The tool requests of --tool/--rig (None: the deck's blade)."""
    if args.tool and args.rig:
        raise SoilError("--tool and --rig exclude each other: a rig names its tools itself")
    single = (args.tool_units, args.tool_y, args.tool_reference, args.tool_param)
    if not args.tool and any(v not in (None, []) for v in single):
        raise SoilError("--tool-units, --tool-y, --tool-reference and --tool-param need --tool")
    if args.rig:
        return read_rig(args.rig)
    if not args.tool:
        if args.depth is not None:
            raise SoilError("--depth needs --tool or --rig (the blade's depth is --var bladeDepth)")
        return None
    return [ToolRequest(source=args.tool, units=args.tool_units or "m", y=number(args.tool_y or 0.0, "--tool-y"),
                        parameters=dict(args.tool_param or []), depth=args.depth,
                        reference=None if args.tool_reference is None else
                        tuple(number(v, "--tool-reference") for v in args.tool_reference))]


def add_arguments(parser):
    group = parser.add_argument_group("tools and rigs (examples/README.md, Tools and rigs)")
    group.add_argument("--tool", metavar="FILE.stl|SHAPE",
                       help="pull this tool instead of the blade: an STL file or a library shape (%s)"
                            % ", ".join(SHAPES))
    group.add_argument("--tool-units", choices=sorted(tool_stl.UNITS), help="units of the STL file (default m)")
    group.add_argument("--tool-param", nargs=2, action="append", metavar=("NAME", "VALUE"),
                       help="a soil-tool parameter of a library shape, e.g. point-length 0.1 (repeatable)")
    group.add_argument("--depth", type=float, help="working depth of the tool's lowest point (m; default bladeDepth)")
    group.add_argument("--tool-y", type=float, help="lateral centre of the tool (m, default 0)")
    group.add_argument("--tool-reference", nargs=3, metavar=("X", "Y", "Z"),
                       help="moment reference point in the STL's coordinates and units (default: lowest point)")
    group.add_argument("--rig", metavar="FILE.toml", help="several tools, [[tool]] tables (see the README)")


def read_rig(path):
    """The [[tool]] tables of a rig file; files are relative to it."""
    try:
        with open(path, "rb") as handle:
            rig = tomllib.load(handle)
    except tomllib.TOMLDecodeError as failure:
        raise SoilError("rig file %s: %s" % (path, failure))
    unknown = set(rig) - {"tool", "depth"}
    tables = rig.get("tool")
    if unknown or not isinstance(tables, list) or not tables:
        raise SoilError("rig file %s needs [[tool]] tables%s" % (
            path, " (unknown top-level keys: %s; valid: tool, depth)" % ", ".join(sorted(unknown)) if unknown else ""))
    depth = number(rig["depth"], "rig file %s: depth" % path) if "depth" in rig else None
    requests = []
    for k, table in enumerate(tables, 1):
        where = "rig file %s, tool %d" % (path, k)
        bad = set(table) - RIG_KEYS
        if bad:
            raise SoilError("%s: unknown keys %s (valid: %s)" % (where, ", ".join(sorted(bad)), ", ".join(sorted(RIG_KEYS))))
        if ("file" in table) == ("shape" in table):
            raise SoilError("%s: give either file or shape" % where)
        source = table.get("shape") or os.path.join(os.path.dirname(os.path.abspath(path)), table["file"])
        reference = table.get("reference")
        if reference is not None and (not isinstance(reference, list) or len(reference) != 3):
            raise SoilError("%s: reference must be [x, y, z]" % where)
        requests.append(ToolRequest(
            source=source, units=table.get("units", "m"), parameters=dict(table.get("parameters", {})),
            y=number(table.get("y", 0.0), where + ": y"), x=number(table.get("x", 0.0), where + ": x"),
            depth=number(table["depth"], where + ": depth") if "depth" in table else depth,
            reference=None if reference is None else tuple(number(v, where + ": reference") for v in reference),
            name=table.get("name")))
    return requests


def library_facets(request, depth, index, tool_exe):
    """The facets (m) soil-tool writes for a library shape."""
    command = [tool_exe, request.shape, "--depth", repr(depth)]
    for name, value in request.parameters.items():
        command += ["--%s" % str(name).replace("_", "-"), str(value)]
    with tempfile.TemporaryDirectory(prefix="soil-tool-") as scratch:
        path = os.path.join(scratch, "tool.stl")
        proc = subprocess.run(command + ["--output", path], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              encoding="utf-8")
        if proc.returncode != 0:
            raise SoilError("tool %d (%s): %s" % (index, request.shape, proc.stderr.strip().splitlines()[-1]))
        return tool_stl.read_stl(path)


def lowest_point(facets):
    """The lowest point: the middle (x, y) of the vertices within 1 um of the lowest z."""
    low = min(v[2] for f in facets for v in f)
    bottom = [v for f in facets for v in f if v[2] < low + 1e-6]
    return tuple(0.5 * (min(v[d] for v in bottom) + max(v[d] for v in bottom)) for d in range(2)) + (low,)


def clipped_below(facet, surface):
    """The part of a facet at or below z = surface: a polygon (its corners in order)."""
    polygon = []
    for i in range(3):
        a, b = facet[i], facet[(i + 1) % 3]
        if a[2] <= surface:
            polygon.append(a)
        if (a[2] - surface) * (b[2] - surface) < 0:
            t = (surface - a[2]) / (b[2] - a[2])
            polygon.append(tuple(p + t * (q - p) for p, q in zip(a, b)))
    return polygon


def below_surface(facets, surface):
    """Points of the facets at or below z = surface, with the edges' crossings."""
    return [point for facet in facets for point in clipped_below(facet, surface)]


def area_below(facet, surface):
    """Area of the part of a facet at or below z = surface."""
    polygon = clipped_below(facet, surface)
    return 0.5 * sum(tool_stl.norm(tool_stl.cross(tool_stl.sub(polygon[k], polygon[0]),
                                                  tool_stl.sub(polygon[k + 1], polygon[0])))
                     for k in range(1, len(polygon) - 1))


def effective_rake(facets, surface):
    """Rake (deg, from the horizontal) of the mean outward normal of the faces that
    look ahead and up below the surface (those that lift the soil), each weighted by
    its frontal (projected) area: a flat blade's own rake angle. For the failure-zone
    reach only."""
    nx = nz = 0.0
    for facet in facets:
        normal, _ = tool_stl.facet_normal_area(facet)
        if normal[0] > 0 and normal[2] >= 0:
            area = area_below(facet, surface)
            nx += area * normal[0] * normal[0]
            nz += area * normal[0] * normal[2]
    if nx == 0.0:
        raise SoilError("the tool has no face looking ahead (+x) below the soil surface: it cannot cut")
    return min(90.0, max(5.0, math.degrees(math.atan2(nx, nz))))


def place(request, index, facets, depth, surface, front_x, particle):
    """Moves a tool's facets (m) so that its lowest point is `depth` below the surface,
    its foremost point at front_x and its lateral middle at request.y."""
    lo, hi = tool_stl.extent(facets)
    label = request.name or ("%s" % request.shape if request.shape else os.path.basename(request.source))
    if hi[2] - lo[2] <= depth:
        raise SoilError("tool %d (%s) is %.4g m tall: it cannot reach depth %g m and still come out of the soil"
                        % (index, label, hi[2] - lo[2], depth))
    shift = (front_x - hi[0], request.y - 0.5 * (lo[1] + hi[1]), surface - depth - lo[2])
    moved = [tuple(tuple(c + s for c, s in zip(v, shift)) for v in f) for f in facets]
    if request.reference is None:
        reference = lowest_point(moved)
    else:
        scale = 1.0 if request.shape else tool_stl.UNITS[request.units]
        reference = tuple(scale * c + s for c, s in zip(request.reference, shift))
    points = below_surface(moved, surface)
    width = max(p[1] for p in points) - min(p[1] for p in points)
    if width < particle:
        raise SoilError("tool %d (%s) is %.4g m wide below the surface, less than one particle (%g m): the soil "
                        "cannot resolve it%s" % (index, label, width, particle,
                                                 "" if request.shape else " (check --tool-units)"))
    return PlacedTool(request, label, moved, reference, depth, width, effective_rake(moved, surface))


def preset_diameter(soil_file, value):
    """The particle diameter the bin will have (a preset's, or particleDiameter)."""
    preset = value("preset")
    if preset != "default":
        with open(soil_file("presets.in")) as handle:
            match = re.search(r"^variable\s+presetDiameter_%s\s+index\s+(\S+)" % re.escape(preset),
                              handle.read(), re.M)
        if match:
            return float(match.group(1))
    return float(value("particleDiameter"))


def failure_reach(uee, tool, value):
    """D (cot alpha + cot beta*) of the narrow UEE for the tool's width, effective rake, depth."""
    command = [uee, "--width", repr(tool.working_width), "--rake", repr(tool.rake_deg), "--depth", repr(tool.depth),
               "--density", value("soilBulkDensity"), "--cohesion", value("soilCohesion"),
               "--phi", value("soilFrictionAngle"), "--delta", value("soilToolFrictionAngle"),
               "--speed", value("bladeSpeed"), "--csv"]
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, encoding="utf-8")
    if proc.returncode != 0:
        raise SoilError("tool %s: no failure-zone reach from soil-uee: %s" % (tool.label, proc.stderr.strip()))
    row = dict(zip(*[line.split(",") for line in proc.stdout.strip().splitlines()[:2]]))
    beta = math.radians(float(row["beta_N_gamma_deg"]))
    return tool.depth * (1.0 / math.tan(math.radians(tool.rake_deg)) + 1.0 / math.tan(beta))


def round_up(value, step=0.01):
    return math.ceil(value / step - 1e-9) * step


def prepare(requests, user_variables, given, value, soil_file, tool_exe, uee):
    """Reads, checks and places the tools; returns (tools, the deck variables to set).
    given: the inputs given so far (updated with the bin's size where not given);
    value(name): the effective value of an input."""
    for name in TOOL_SET_VARIABLES:
        if name in user_variables:
            raise SoilError("--var %s does not apply with --tool/--rig: the tools set it (use --depth or a "
                            "rig's depth)" % name)
    d = preset_diameter(soil_file, value)
    largest = d * (1.0 + float(value("particleSizeSpread")))
    surface_given = "binSoilDepth" in given
    default_depth = float(value("bladeDepth"))
    raw = []
    for k, request in enumerate(requests, 1):
        depth = default_depth if request.depth is None else request.depth
        if not depth > 0:
            raise SoilError("tool %d: depth must be > 0 m (got %g)" % (k, depth))
        if request.shape:
            facets = library_facets(request, depth, k, tool_exe)
            open_edges = tool_stl.check_facets(facets, "soil-tool %s" % request.shape)
        else:
            if request.parameters:
                raise SoilError("tool %d: parameters apply to library shapes (%s), not to a file"
                                % (k, ", ".join(SHAPES)))
            if not os.path.exists(request.source) and "." not in os.path.basename(request.source):
                raise SoilError("tool %d: %r is neither a file nor a library shape (%s)"
                                % (k, request.source, ", ".join(SHAPES)))
            facets, open_edges = tool_stl.load(request.source, request.units)
        raw.append((request, facets, depth, open_edges))
    lead = max(request.x for request, _, _, _ in raw)
    start_front = -float(value("bladeStartGap"))
    surface = float(value("binSoilDepth"))
    if not surface_given:
        deepest = max(depth for _, _, depth, _ in raw)
        surface = round_up(deepest + max(0.5 * deepest, 4 * largest))
        given["binSoilDepth"] = "%g" % surface
    tools = []
    for k, (request, facets, depth, open_edges) in enumerate(raw, 1):
        tool = place(request, k, facets, depth, surface, start_front + request.x - lead, d)
        tool.open_edges = open_edges
        tool.reach = failure_reach(uee, tool, value)
        tools.append(tool)
    size_bin(tools, given, value, largest)
    check_fit(tools, given, value, surface, largest)
    governing = max(tools, key=lambda t: t.reach)
    variables = {"bladeWidth": "%.6g" % governing.working_width, "bladeRakeAngle": "%.6g" % governing.rake_deg,
                 "bladeDepth": "%.6g" % governing.depth}
    return tools, variables


def size_bin(tools, given, value, largest):
    """The bin's width and length where not given: the tools' lateral extent plus the
    failure-zone reach on either side, the cut plus the reach ahead, walls beyond."""
    reach = max(t.reach for t in tools)
    if "binWidth" not in given:
        surface = float(given.get("binSoilDepth", value("binSoilDepth")))
        side = max(max(abs(p[1]) for p in below_surface(t.facets, surface)) + t.reach for t in tools)
        whole = max(abs(v[1]) for t in tools for f in t.facets for v in f)
        given["binWidth"] = "%g" % round_up(2 * (max(side, whole) + 2 * largest))
    if "binLength" not in given:
        given["binLength"] = "%g" % round_up(float(value("cutLength")) + reach + 2 * largest)


def check_fit(tools, given, value, surface, largest):
    """Each tool inside the bin's width and above its floor."""
    half = 0.5 * float(given.get("binWidth", value("binWidth")))
    for k, tool in enumerate(tools, 1):
        lo, hi = tool_stl.extent(tool.facets)
        if lo[1] < -half + largest or hi[1] > half - largest:
            raise SoilError("tool %d (%s) spans y %.4g to %.4g m: it does not fit the bin (binWidth %g m, walls at "
                            "+-%g m, one particle of room)" % (k, tool.label, lo[1], hi[1], 2 * half, half))
        if tool.depth > surface - 2 * largest:
            raise SoilError("tool %d (%s) at depth %g m comes within two particles of the bin's floor "
                            "(binSoilDepth %g m): it does not fit the bin" % (k, tool.label, tool.depth, surface))


def write_includes(tools, workdir):
    """tool_N.stl, tool_meshes.in and tool_series.in for the cut in workdir."""
    meshes = " ".join("tool%d" % k for k in range(1, len(tools) + 1))
    lo = min(tool_stl.extent(t.facets)[0][0] for t in tools)
    top = max(tool_stl.extent(t.facets)[1][2] for t in tools)
    lines = ["# Written by examples/tool_scene.py for examples/common/blade.in (toolMode tools): %d tool(s)."
             % len(tools),
             "# The box holds the tools' path and their tops; its y is the bin's.",
             "variable toolTop equal %.9g+v_boxMargin" % top,
             "# A resumed cut's box is the widened one already (examples/common/blade.in).",
             'if "${resumeStep} > 0" then "jump SELF toolBoxReady"',
             "run 0 post no",
             "change_box all x final $(%.9g-v_boxMargin) $(v_binLength+v_boxMargin) &" % lo,
             "    z final $(-v_boxMargin) $(v_boxTop+(v_toolTop>v_boxTop)*(v_toolTop-v_boxTop)) units box",
             "label toolBoxReady"]
    for k, tool in enumerate(tools, 1):
        name = "tool_%d.stl" % k
        tool_stl.write_ascii(os.path.join(workdir, name), tool.facets, "tool%d" % k)
        lines.append("# tool %d: %s, %d facets, depth %g m, moments about (%.6g, %.6g, %.6g) m"
                     % ((k, tool.label, len(tool.facets), tool.depth) + tuple(tool.reference)))
        lines.append("fix tool%d all mesh/surface/stress file %s type 2 reference_point %.9g %.9g %.9g"
                     % ((k, name) + tuple(tool.reference)))
    lines.append("fix bladeWall all wall/gran ${toolWallModel} mesh n_meshes %d meshes %s" % (len(tools), meshes))
    for k in range(1, len(tools) + 1):
        lines.append("fix toolMotion%d all move/mesh mesh tool%d linear ${bladeSpeed} 0 0" % (k, k))
    lines.append('variable toolMeshes string "%s"' % meshes)
    for axis, component in (("X", 1), ("Y", 2), ("Z", 3)):
        lines.append("variable toolForce%s equal %s" % (axis, "+".join("f_tool%d[%d]" % (k, component)
                                                                        for k in range(1, len(tools) + 1))))
    with open(os.path.join(workdir, MESHES_FILE), "w") as handle:
        handle.write("\n".join(lines) + "\n")

    series = ["# Written by examples/tool_scene.py for examples/common/output.in (toolMode tools): each tool's"
              " force (N) and its moment about its reference point (N m), averaged over each output interval."]
    titles, values = [], []
    for k in range(1, len(tools) + 1):
        series.append("fix toolForce%d all ave/time 1 ${outputSteps} ${outputSteps} %s"
                      % (k, " ".join("f_tool%d[%d]" % (k, c) for c in range(1, 7))))
        for column, expression in TOOL_COLUMNS:
            series.append("variable tool%d_%s equal %s" % (k, column, expression % k))
            titles.append("tool%d_%s" % (k, column))
            values.append("${tool%d_%s}" % (k, column))
    series.append("variable toolSeriesTitle index ,%s" % ",".join(titles))
    series.append("variable toolSeriesValues index ',%s\"'" % ",".join(values))
    with open(os.path.join(workdir, SERIES_FILE), "w") as handle:
        handle.write("\n".join(series) + "\n")


def mean_std(values):
    mean = sum(values) / len(values)
    return mean, math.sqrt(max(0.0, sum((v - mean) ** 2 for v in values) / len(values)))


def tool_results(tools, series, window_start, blade_uee):
    """Per tool: its steady means (the samples from the leading front's window start on),
    its request and, for a flat blade of the library, the UEE (blade_uee(width, rake,
    depth) -> {model: draught N or message}); other tools get NO_REFERENCE."""
    steady = [k for k, x in enumerate(series["blade_x_m"]) if x >= window_start - 1e-9]
    results = []
    for k, tool in enumerate(tools, 1):
        entry = {"tool": k, "label": tool.label, "source": tool.request.source, "units": tool.request.units,
                 "parameters": tool.request.parameters, "y_m": tool.request.y, "x_offset_m": tool.request.x,
                 "depth_m": tool.depth, "reference_point_m": list(tool.reference),
                 "working_width_m": tool.working_width, "effective_rake_deg": tool.rake_deg,
                 "failure_zone_reach_m": tool.reach, "open_edges": tool.open_edges, "steady_samples": len(steady)}
        for column, _ in TOOL_COLUMNS:
            mean, std = mean_std([series["tool%d_%s" % (k, column)][i] for i in steady])
            quantity, unit = column.rsplit("_", 1)
            entry["%s_mean_%s" % (quantity, unit)] = mean
            if column == "draught_N":
                entry["draught_std_N"] = std
        if tool.request.shape == "blade":
            p = tool.request.parameters
            entry["uee_draught_N"] = blade_uee(p.get("width", 0.1), p.get("rake", 45.0), tool.depth)
        else:
            entry["uee_draught_N"] = NO_REFERENCE
        results.append(entry)
    return results


def summary_lines(results):
    lines = []
    for r in results:
        uee = r["uee_draught_N"]
        if isinstance(uee, str):
            reference = uee
        else:
            reference = ", ".join("UEE %s %s" % (model, value if isinstance(value, str) else "%.1f N (DEM/UEE %.2f)"
                                                 % (value, r["draught_mean_N"] / value))
                                  for model, value in sorted(uee.items()))
        lines.append("tool %d: draught %.1f N (std %.1f N), vertical %.1f N, lateral %.1f N; moments about "
                     "(%.3f, %.3f, %.3f) m: %.2f, %.2f, %.2f N m (x, y, z); %s at y %.3f m, depth %.3f m; %s"
                     % ((r["tool"], r["draught_mean_N"], r["draught_std_N"], r["vertical_mean_N"],
                         r["lateral_mean_N"]) + tuple(r["reference_point_m"]) +
                        (r["moment_x_mean_Nm"], r["moment_y_mean_Nm"], r["moment_z_mean_Nm"], r["label"],
                         r["y_m"], r["depth_m"], reference)))
    if len(results) > 1:
        lines.append("rig: draught %.1f N in total over %d tools" % (sum(r["draught_mean_N"] for r in results),
                                                                     len(results)))
    return lines


def response_geometry(tools, surface):
    """For examples/soil_response.py: the working width and depth and the side outline
    (x, z at the start) of the tools as one, or a reason the furrow analysis (one furrow on
    the centre line) does not apply."""
    ys = [p[1] for t in tools for p in below_surface(t.facets, surface)]
    if abs(max(ys) + min(ys)) > 0.05 * (max(ys) - min(ys)):
        return "the tools' working width is not centred on y = 0 (the furrow analysis measures one furrow there)"
    points = sorted({(v[0], v[2]) for t in tools for f in t.facets for v in f})
    return {"width": max(ys) - min(ys), "depth": max(t.depth for t in tools), "outline": convex_hull(points),
            "rake_deg": min(t.rake_deg for t in tools)}


def convex_hull(points):
    """Counter-clockwise hull of sorted 2-D points, closed (first point repeated)."""
    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    hull = []
    for sweep in (points, points[::-1]):
        chain = []
        for p in sweep:
            while len(chain) >= 2 and turn(chain[-2], chain[-1], p) <= 0:
                chain.pop()
            chain.append(p)
        hull += chain[:-1]
    return hull + hull[:1]
