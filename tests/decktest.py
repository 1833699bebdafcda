# SPDX-License-Identifier: GPL-2.0-or-later
"""Runs LIGGGHTS decks through one of the extension's entry points and reads
what they write. Entry points:
  launcher  liggghts-soil (our launcher)
  preload   /usr/bin/liggghts with LD_PRELOAD=libliggghts_soil_preload.so
  overlay   liggghts-soil-overlay (LIGGGHTS built from source with src_extension)
Paths come from the environment CTest sets (SOIL_LAUNCHER, SOIL_PRELOAD_LIBRARY,
SOIL_STOCK_LIGGGHTS, SOIL_OVERLAY)."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

DECK_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "decks")
ENTRY_POINTS = ("launcher", "preload", "overlay")


class DeckFailure(AssertionError):
    pass


def entry_points_available():
    """The launcher and preload always; the overlay when it was built."""
    return [e for e in ENTRY_POINTS if e != "overlay" or os.environ.get("SOIL_OVERLAY")]


def command(entry, ranks):
    env = dict(os.environ)
    if entry == "launcher":
        exe = [os.environ["SOIL_LAUNCHER"]]
    elif entry == "preload":
        exe = [os.environ.get("SOIL_STOCK_LIGGGHTS", "/usr/bin/liggghts")]
        env["LD_PRELOAD"] = os.environ["SOIL_PRELOAD_LIBRARY"]
    elif entry == "overlay":
        exe = [os.environ["SOIL_OVERLAY"]]
    else:
        raise ValueError("unknown entry point " + entry)
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)]
    if entry == "preload":
        mpi += ["-x", "LD_PRELOAD"]
    return mpi + exe, env


def run(deck, variables=None, entry="launcher", ranks=1, timeout=600, expect_error=None,
        workdir_from=None):
    """Runs tests/decks/<deck> in a fresh directory (or in workdir_from, to
    continue from the files an earlier run left); returns that directory.
    With expect_error, the run must fail with that text on screen."""
    workdir = workdir_from or tempfile.mkdtemp(
        prefix="soil-%s-%s-np%d-" % (deck.split(".")[0], entry, ranks))
    exe, env = command(entry, ranks)
    args = exe + ["-in", os.path.join(DECK_DIR, deck), "-log", "log.liggghts",
                  "-var", "deckdir", DECK_DIR]
    for name, value in (variables or {}).items():
        args += ["-var", name, str(value)]
    proc = subprocess.run(args, cwd=workdir, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, encoding="utf-8", errors="replace",
                          timeout=timeout)
    if expect_error is not None:
        if proc.returncode == 0 and "ERROR" not in proc.stdout:
            raise DeckFailure("%s ran although it should fail with %r" % (deck, expect_error))
        if expect_error not in proc.stdout:
            raise DeckFailure("%s failed without the expected message %r:\n%s"
                              % (deck, expect_error, proc.stdout[-3000:]))
        return workdir
    if proc.returncode != 0 or "ERROR" in proc.stdout:
        raise DeckFailure("%s failed (%s, %d ranks, rc %d):\n%s"
                          % (deck, entry, ranks, proc.returncode, proc.stdout[-4000:]))
    return workdir


def read_table(path):
    """Whitespace- or comma-separated numeric table with a '#' header line."""
    with open(path) as handle:
        text = handle.read().splitlines()
    header = None
    rows = []
    for line in text:
        if line.startswith("#"):
            header = line.lstrip("#").replace(",", " ").split()
            continue
        if line.strip():
            rows.append([float(x) for x in line.replace(",", " ").split()])
    if header is None:
        raise DeckFailure("%s has no header line" % path)
    return {name: [row[k] for row in rows] for k, name in enumerate(header)}


def read_csv(path):
    with open(path) as handle:
        return list(csv.DictReader(handle))


def require(condition, message):
    if not condition:
        raise DeckFailure(message)
    print("ok:", message)


def main(test):
    """Runs test() and turns a failure into a non-zero exit with its message."""
    try:
        test()
    except DeckFailure as failure:
        print("FAILED:", failure)
        sys.exit(1)


def cleanup(workdir):
    if not os.environ.get("SOIL_KEEP_TEST_OUTPUT"):
        shutil.rmtree(workdir, ignore_errors=True)
