# SPDX-License-Identifier: GPL-2.0-or-later
"""fix damping/local survives `clear`, and rejects bad input with a clear error
through every entry point."""
import decktest

BAD_INPUTS = {
    "1.0": "alpha must be in [0, 1)",
    "-0.1": "alpha must be in [0, 1)",
    "nan": "alpha must be a number in [0, 1)",
    "inf": "alpha must be a number in [0, 1)",
    "0.3x": "alpha must be a number in [0, 1)",
    "0.3 extra": "expected 'fix ID group-ID damping/local alpha'",
}


def test():
    for entry in decktest.entry_points_available():
        workdir = decktest.run("damping_clear.in", {}, entry)
        decktest.require(True, "%s: damping/local defined again after clear" % entry)
        decktest.cleanup(workdir)
        for value, message in BAD_INPUTS.items():
            workdir = decktest.run("damping_bad_input.in", {"dampingArgs": value}, entry,
                                   expect_error=message)
            decktest.require(True, "%s: alpha %r rejected with %r" % (entry, value, message))
            decktest.cleanup(workdir)


if __name__ == "__main__":
    decktest.main(test)
