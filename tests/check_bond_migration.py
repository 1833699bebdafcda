# SPDX-License-Identifier: GPL-2.0-or-later
"""Bonds move with their atoms between MPI ranks (decks/bonded_cluster_migration.in): a bonded
cube of eight spheres, vibrating and spinning, thrown across the subdomains of 2 and 4 ranks,
ends in the state of the 1-rank run, with all 12 bonds intact. The ranks sum an atom's forces in
another order, so the states agree to rounding (here below 1e-14 m, 1e-10 m/s and 1e-8 rad/s), not to
the last digit. The same cube whose bonds are created again halfway (recreate 1: what a bond whose
state were lost at a change of rank would do) ends outside the tolerances by orders of magnitude,
so a lost or reset state cannot pass."""
import decktest

TOLERANCES = (("positions", 1e-11, "m", slice(0, 3)), ("velocities", 1e-7, "m/s", slice(3, 6)),
              ("spins", 1e-5, "rad/s", slice(6, 9)))


def final_state(ranks, recreate=0):
    """{atom ID: [x, y, z, vx, vy, vz, omegax, omegay, omegaz]} at the end, and the counts table."""
    workdir = decktest.run("bonded_cluster_migration.in", {"recreate": recreate}, "launcher", ranks)
    with open(workdir + "/final.dump") as handle:
        lines = handle.read().splitlines()
    # The dump holds step 0 and the last step: the rows after the last header.
    last = max(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    state = {int(row.split()[0]): [float(value) for value in row.split()[1:]] for row in lines[last + 1:]}
    counts = decktest.read_table(workdir + "/counts.dat")
    decktest.cleanup(workdir)
    return state, counts


def deviations(state, other):
    """Largest difference of each quantity of TOLERANCES over the atoms."""
    return [max(abs(a - b) for i in state for a, b in zip(state[i][columns], other[i][columns]))
            for _, _, _, columns in TOLERANCES]


def describe(found):
    return ", ".join("%s %.2g %s (tolerance %g)" % (name, value, unit, tolerance)
                     for (name, tolerance, unit, _), value in zip(TOLERANCES, found))


def test():
    state, counts = final_state(1)
    created, intact = counts["created"][-1], counts["intact"][-1]
    decktest.require(created == 12 and intact == 12, "12 bonds created and all intact at the end (%g, %g)"
                     % (created, intact))
    end = counts["centre_x_m"][-1]
    decktest.require(end > 0.1, "the cube, started at x = -0.145 m, crossed x = -0.1, 0 and 0.1, the "
                                "boundaries of 4 ranks (centre at %.3f m at the end)" % end)
    reset, _ = final_state(1, recreate=1)
    found = deviations(state, reset)
    decktest.require(all(value > 100 * tolerance for (_, tolerance, _, _), value in zip(TOLERANCES, found)),
                     "bonds created again halfway: far outside the tolerances (%s)" % describe(found))
    for ranks in (2, 4):
        other, _ = final_state(ranks)
        decktest.require(sorted(other) == sorted(state), "%d ranks: the same 8 atoms" % ranks)
        found = deviations(state, other)
        decktest.require(all(value <= tolerance for (_, tolerance, _, _), value in zip(TOLERANCES, found)),
                         "%d ranks: the state of 1 rank within rounding (%s)" % (ranks, describe(found)))


if __name__ == "__main__":
    decktest.main(test)
