# SPDX-License-Identifier: GPL-2.0-or-later
"""A fresh git clone of the repository's HEAD, for the tests that check that a study
run from a checkout writes only into its git-ignored output folders (git status
stays clean). The tools come from the environment CTest sets (SOIL_LAUNCHER, ...),
since a clone has no build folder."""
import os
import subprocess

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
