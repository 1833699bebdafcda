# SPDX-License-Identifier: GPL-2.0-or-later
"""A fresh git clone of the repository's HEAD, for the tests that check that a study
run from a checkout writes only into its git-ignored output folders (git status
stays clean). The tools come from the environment CTest sets (SOIL_LAUNCHER, ...),
since a clone has no build folder."""
import os
import subprocess
import sys

import decktest


def git(folder, *arguments):
    proc = subprocess.run(["git", "-C", folder] + list(arguments), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          encoding="utf-8", errors="replace")
    if proc.returncode != 0:
        raise decktest.DeckFailure("git %s in %s (rc %d): %s" % (" ".join(arguments), folder, proc.returncode,
                                                                 proc.stdout.strip()[-500:]))
    return proc.stdout


def clone(workdir):
    """A clone of the repository at the commit checked out here, in workdir/clone."""
    head = git(decktest.ROOT, "rev-parse", "HEAD").strip()
    folder = os.path.join(workdir, "clone")
    git(workdir, "clone", "--quiet", "--no-checkout", decktest.ROOT, folder)
    git(folder, "checkout", "--quiet", head)
    return folder


def require_clean(folder, what):
    """git status --porcelain (ignored files left out) is empty."""
    status = git(folder, "status", "--porcelain").strip()
    decktest.require(status == "", "%s left the clone's git status clean%s" % (what, "" if not status else
                                                                                ":\n" + status))


def run_study(clone, script, arguments, what, timeout=1500):
    """Runs examples/<script> in the clone with `arguments` and the launcher CTest gave;
    the process. `what` names it in the failure a nonzero exit status makes unless
    `what` is None (a call expected to fail)."""
    proc = subprocess.run([sys.executable, os.path.join(clone, "examples", script)] + list(arguments) +
                          ["--launcher", os.environ["SOIL_LAUNCHER"]], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, encoding="utf-8", timeout=timeout, cwd=clone)
    if what is not None:
        decktest.require(proc.returncode == 0, "%s runs (rc %d)%s" % (what, proc.returncode, "" if proc.returncode == 0
                                                                      else ":\n" + proc.stdout[-3000:]))
    return proc


def require_refused(proc, line, what):
    """A refused call: exit status 2 and the one line `line` on screen."""
    decktest.require(proc.returncode == 2 and proc.stdout.strip().splitlines() == [line],
                     "%s: one line, exit 2 (%d: %s)" % (what, proc.returncode, proc.stdout.strip()[-500:]))


def require_all_cached(output):
    """A study's second call: every DEM point it printed came from the cache."""
    points = [line for line in output.splitlines() if " -> draught " in line]
    decktest.require(points and all(line.endswith("[cached]") for line in points),
                     "the second call reused every run (%d points)" % len(points))
