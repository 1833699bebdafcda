# SPDX-License-Identifier: GPL-2.0-or-later
"""fix active_zone/mesh with several meshes (tests/decks/active_zone_meshes.in):
the distance is measured to the nearest mesh's bounding box, so a particle
above each of two tools 1 m apart stays active and one half-way between them,
0.45 m from both (L = 0.2 m), is frozen; the start line names both meshes;
'mesh' without an ID is refused.
On 1 and 2 ranks (with 2, each rank owns one tool's triangle). Tools from the
environment: SOIL_LAUNCHER."""
import re

import decktest

FROZEN = re.compile(r"^frozen: (\S+) in group: (\S+) at x = (\S+) m$", re.M)


def test():
    for ranks in (1, 2):
        workdir = decktest.run("active_zone_meshes.in", ranks=ranks)
        with open(workdir + "/log.liggghts") as handle:
            log = handle.read()
        decktest.require("frozen beyond 0.2 m of mesh toolA toolB" in log,
                         "%d rank(s): the start line names both meshes" % ranks)
        frozen = FROZEN.search(log)
        decktest.require(frozen and float(frozen.group(1)) == 1 and float(frozen.group(2)) == 1
                         and abs(float(frozen.group(3)) - 0.55) < 1e-12,
                         "%d rank(s): only the particle half-way between the tools (x = 0.55 m) is frozen: %s"
                         % (ranks, frozen.group(0) if frozen else "no 'frozen:' line"))
        decktest.cleanup(workdir)
    decktest.run("active_zone_meshes.in", {"meshes": "mesh distance 0.2"},
                 expect_error="keyword 'mesh' without a mesh ID")
    print("ok: 'mesh' followed by another keyword is refused: keyword 'mesh' without a mesh ID")


if __name__ == "__main__":
    decktest.main(test)
