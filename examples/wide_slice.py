# SPDX-License-Identifier: GPL-2.0-or-later
"""The wide-blade slice of run_tillage.py (--scene wide-slice): a bin periodic
across its width (y), no side walls, and a blade spanning that width, so that
its edges meet across the boundary: a slice of an infinitely wide blade, the
UEE's 2-D wedge (examples/README.md, "Wide-blade slice").

    python3 examples/wide_slice.py --open-sides blade.stl

removes the blade's two side faces from soil-blade's ASCII STL (examples/common/blade.in runs
it in the wide slice): there the faces' edges meet their periodic images', and a side face
would lie on its image's."""
import sys

from soil_tools import SoilError

SCENES = ("narrow", "wide-slice")
# Slice width (m) where --var binWidth does not give one: about 11 median particles of the
# default decks, 7.5 of the reduced scene (at least 6 of the largest, as every bin dimension).
SLICE_WIDTH = {False: "0.2", True: "0.15"}
NOT_APPLICABLE = "not applicable to a slice of a wide blade (no soil beside it)"


def scene_variables(scene, given, user, reduced):
    """The deck inputs of the scene: `given` (the reduced scene's and the user's), with, for
    the wide slice, binPeriodicWidth 1, binWidth the slice width (the user's, else
    SLICE_WIDTH) and bladeWidth equal to it. `user`: the inputs the user gave."""
    if scene not in SCENES:
        raise SoilError("--scene must be one of %s (got %r)" % (", ".join(SCENES), scene))
    if scene == "narrow":
        return dict(given)
    if float(user.get("binPeriodicWidth", 1)) != 1:
        raise SoilError("--var binPeriodicWidth %s: the wide slice is periodic across its width (1)"
                        % user["binPeriodicWidth"])
    width = user.get("binWidth", SLICE_WIDTH[bool(reduced)])
    if "bladeWidth" in user and float(user["bladeWidth"]) != float(width):
        raise SoilError("--var bladeWidth %s: in the wide slice the blade spans the slice, binWidth = %s m "
                        "(give the slice width as binWidth)" % (user["bladeWidth"], width))
    return dict(given, binPeriodicWidth="1", binWidth=width, bladeWidth=width)


def uee_models(scene, draughts):
    """{model: draught or message}: the wide slice has no side crescents, so no narrow model."""
    return dict(draughts, narrow=NOT_APPLICABLE) if scene == "wide-slice" else draughts


def open_sides(path):
    """Rewrites the ASCII STL at path without its side faces: the facets whose three vertices
    lie at the smallest or the largest y of the solid. Returns how many it removed."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    starts = [k for k, line in enumerate(lines) if line.split()[:1] == ["facet"]]
    facets = [lines[k:k + 7] for k in starts]
    ys = [[float(line.split()[2]) for line in facet if line.split()[:1] == ["vertex"]] for facet in facets]
    if not facets or any(len(y) != 3 for y in ys) or lines[-1].split()[:1] != ["endsolid"]:
        raise SoilError("%s is not an ASCII STL of triangles" % path)
    ends = (min(min(y) for y in ys), max(max(y) for y in ys))
    kept = [facet for facet, y in zip(facets, ys) if not (min(y) == max(y) and y[0] in ends)]
    with open(path, "w") as out:
        out.write("\n".join([lines[0]] + [line for facet in kept for line in facet] + [lines[-1]]) + "\n")
    return len(facets) - len(kept)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] != "--open-sides":
        sys.stderr.write("usage: wide_slice.py --open-sides BLADE.stl\n")
        sys.exit(2)
    try:
        print("wide slice: %d side facets removed from %s" % (open_sides(sys.argv[2]), sys.argv[2]))
    except (OSError, ValueError, SoilError) as failure:
        sys.stderr.write("wide_slice.py: error: %s\n" % failure)
        sys.exit(2)
