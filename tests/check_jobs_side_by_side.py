# SPDX-License-Identifier: GPL-2.0-or-later
"""Two MPI jobs started side by side through the drivers' mpirun prefix (soil_tools.mpirun),
as the calibration and the test suite start them: neither job's rank may be bound to fewer
CPUs than this process may use (Open MPI's default binding put every 1-rank job on core 0;
tests/README.md, "Jobs side by side"), and each must yield its core while it waits for a
message (Open MPI's mpi_yield_when_idle; a spinning 2-rank job slowed the one beside it about
four times). Each rank prints its CPU affinity and the yield setting Open MPI gave it."""
import os
import subprocess
import sys

import decktest
from decktest import soil_tools

AFFINITY = ("import os; print(' '.join(str(c) for c in sorted(os.sched_getaffinity(0))));"
            "print(os.environ.get('OMPI_MCA_mpi_yield_when_idle', 'unset'))")


def test():
    allowed = sorted(os.sched_getaffinity(0))
    command = soil_tools.mpirun(1) + [sys.executable, "-c", AFFINITY]
    jobs = [subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, encoding="utf-8")
            for _ in range(2)]
    for number, job in enumerate(jobs, 1):
        output, _ = job.communicate(timeout=120)
        decktest.require(job.returncode == 0, "job %d ran (rc %d): %s" % (number, job.returncode, output.strip()))
        lines = output.split("\n")
        cpus = [int(c) for c in lines[0].split()]
        decktest.require(cpus == allowed, "job %d's rank may use CPUs %s, as this process may (%s)"
                         % (number, cpus, allowed))
        decktest.require(lines[1] == "1", "job %d's rank yields its core when idle (mpi_yield_when_idle = %s)"
                         % (number, lines[1]))


if __name__ == "__main__":
    decktest.main(test)
