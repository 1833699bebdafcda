# SPDX-License-Identifier: GPL-2.0-or-later
"""What the drivers (examples/run_tillage.py, examples/direct_shear/run_direct_shear.py,
calibration/calibrate.py) and the deck tests (tests/decktest.py and the checks)
share: finding the tools, the mpirun command, running LIGGGHTS, reading what it
prints and writes, the identity of the build a cache entry came from, and
turning a user's error into one line and exit status 2 instead of a traceback.

A tool is looked up in this order (examples/README.md, "Finding the tools"):
  1. the command-line option (--launcher, --blade, --uee);
  2. the environment variable (SOIL_LAUNCHER, SOIL_BLADE, SOIL_UEE, ...);
  3. the PATH (liggghts-soil, soil-blade, soil-uee);
  4. the repository's build folder (build/liggghts-soil, build/src_extension/tools/soil-blade,
     build/calibration/soil-uee)."""
import argparse
import collections
import csv
import hashlib
import os
import re
import shutil
import subprocess
import sys
import threading

REPO_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD_DIR = os.path.join(REPO_DIR, "build")

USAGE_ERROR = 2   # bad input, a missing tool: the user can fix it
RUN_FAILURE = 1   # a LIGGGHTS run or a tool failed


class SoilError(Exception):
    """A failure with a message for the user and the exit status it gives."""

    def __init__(self, message, exit_code=USAGE_ERROR):
        super().__init__(message)
        self.exit_code = exit_code


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one line and exit status 2 (a SoilError for run_main),
    without the usage text before it."""

    def error(self, message):
        raise SoilError(message)


def run_main(program, main, argv=None):
    """Exit status of main(argv); a SoilError becomes `program: error: message` on stderr,
    and so does a file the user named that cannot be read or written (exit status 2)."""
    try:
        return main(argv)
    except SoilError as failure:
        print("%s: error: %s" % (program, failure), file=sys.stderr)
        return failure.exit_code
    except OSError as failure:
        print("%s: error: %s" % (program, failure), file=sys.stderr)
        return USAGE_ERROR


# --- tools -------------------------------------------------------------------

# option: the command-line option; variable: the environment variable; name: the file
# looked for on the PATH (None: not looked for there); built: its place in the build folder.
Tool = collections.namedtuple("Tool", "option variable name built")
TOOLS = {
    "launcher": Tool("--launcher", "SOIL_LAUNCHER", "liggghts-soil", "liggghts-soil"),
    "blade": Tool("--blade", "SOIL_BLADE", "soil-blade", "src_extension/tools/soil-blade"),
    "tool": Tool(None, "SOIL_TOOL", "soil-tool", "src_extension/tools/soil-tool"),
    "uee": Tool("--uee", "SOIL_UEE", "soil-uee", "calibration/soil-uee"),
    "stock": Tool(None, "SOIL_STOCK_LIGGGHTS", "liggghts", None),
    "preload": Tool(None, "SOIL_PRELOAD_LIBRARY", None, "libliggghts_soil_preload.so"),
    "overlay": Tool(None, "SOIL_OVERLAY", "liggghts-soil-overlay", "liggghts-soil-overlay"),
}


def usable(path, kind):
    """An executable file; the preload library need only be a file."""
    return os.path.isfile(path) and (kind == "preload" or os.access(path, os.X_OK))


def find_tool(kind, given=None):
    """Absolute path of a tool (TOOLS) in the documented order: the option's value,
    the environment variable, the PATH, the build folder."""
    tool = TOOLS[kind]
    for source, path in ((tool.option, given), ("$" + tool.variable, os.environ.get(tool.variable))):
        if path:
            if not usable(path, kind):
                raise SoilError("%s %s is not an executable file" % (source, path))
            return os.path.abspath(path)
    if tool.name and shutil.which(tool.name):
        return os.path.abspath(shutil.which(tool.name))
    if tool.built and usable(os.path.join(BUILD_DIR, tool.built), kind):
        return os.path.join(BUILD_DIR, tool.built)
    ways = [way for way in ("pass %s PATH" % tool.option if tool.option else None,
                            "set %s" % tool.variable,
                            "put %s on the PATH" % tool.name if tool.name else None,
                            "build the project into %s" % BUILD_DIR if tool.built else None) if way]
    raise SoilError("cannot find %s: %s" % (tool.name or os.path.basename(tool.built), ", ".join(ways)))


def mpirun(ranks, exported=()):
    """The mpirun prefix for `ranks` ranks (root may run it; more ranks than cores are
    allowed; no binding to cores; idle ranks yield their core), passing the environment variables `exported` to the ranks."""
    if int(ranks) < 1:
        raise SoilError("the number of MPI ranks must be >= 1 (got %s)" % ranks)
    if not shutil.which("mpirun"):
        raise SoilError("mpirun is not on the PATH (Debian package openmpi-bin)")
    command = ["mpirun"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    # Open MPI binds the ranks of each job to the first cores: jobs run side by side (the
    # calibration's, the tests') would all share core 0; and a rank waiting for a message
    # spins on its core unless it yields it to the ranks of the jobs beside it
    # (tests/README.md, "Jobs side by side").
    command += ["--oversubscribe", "--bind-to", "none", "--mca", "mpi_yield_when_idle", "1", "-np", str(int(ranks))]
    for name in exported:
        command += ["-x", name]
    return command


def liggghts_command(executable, deck, ranks, variables=None, log="none", exported=(), line_buffered=False):
    """mpirun ... executable -in deck -log log -var NAME VALUE ... (LIGGGHTS keeps the
    first -var of a name, so the order of `variables` is kept)."""
    command = mpirun(ranks, exported)
    if line_buffered and shutil.which("stdbuf"):
        command += ["stdbuf", "-oL"]  # lines arrive as they are printed
    command += [executable, "-in", deck, "-log", log]
    for name, value in (variables or {}).items():
        command += ["-var", name, str(value)]
    return command


def run(command, workdir, log_path=None, on_line=None, env=None, timeout=None):
    """Runs command in workdir; returns (exit code, screen lines). Each line goes to
    on_line and to log_path (which starts with the command) as it arrives; a run
    longer than timeout (s) is stopped and is a SoilError."""
    stopped = threading.Event()
    # Line by line: the log of a killed run keeps what it printed (run_tillage.py --resume reads it).
    log = open(log_path, "w", buffering=1) if log_path else None
    try:
        if log:
            log.write("# " + " ".join(command) + "\n")
        process = subprocess.Popen(command, cwd=workdir, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, encoding="utf-8", errors="replace")

        def stop():
            stopped.set()
            process.terminate()  # mpirun passes it on to the ranks
        watchdog = threading.Timer(timeout, stop) if timeout else None
        if watchdog:
            watchdog.start()
        lines = []
        for line in process.stdout:
            if log:
                log.write(line)
            lines.append(line.rstrip("\n"))
            if on_line:
                on_line(lines[-1])
        code = process.wait()
        if watchdog:
            watchdog.cancel()
    finally:
        if log:
            log.close()
    if stopped.is_set():
        raise SoilError("%s stopped after the timeout of %g s" % (" ".join(command), timeout), RUN_FAILURE)
    return code, lines


def error_lines(lines):
    return [line for line in lines if "ERROR" in line]


# LIGGGHTS' own errors end with their source location, "(./src/modify.cpp:850)"; the
# decks' input checks (`print 'ERROR: ...' quit`) print none.
SOURCE_LOCATION = re.compile(r"\(\S+:\d+\)\s*$")


def check_run(code, lines, where, log_path=None):
    """The lines, unless the run ended with a code other than 0 or printed an ERROR
    (a deck's `print 'ERROR: ...' quit` ends with 0): then a SoilError, exit status 2
    with the deck's own message when a deck check refused its inputs, 1 with
    LIGGGHTS' ERROR lines (or the last lines) otherwise. `where` says which run
    ("in stage bin")."""
    errors = error_lines(lines)
    if code == 0 and not errors:
        return lines
    log = "; log: %s" % log_path if log_path else ""
    if errors and errors[0].startswith("ERROR: ") and not SOURCE_LOCATION.search(errors[0]):
        raise SoilError("%s (the deck stopped %s%s)" % (errors[0][len("ERROR: "):], where, log))
    if errors:  # with the line before the first, which often names the input
        first = lines.index(errors[0])
        detail = lines[max(first - 1, 0):first] + errors
    else:
        detail = lines[-20:]
    raise SoilError("LIGGGHTS failed %s (exit code %d)%s\n%s" % (where, code, log, "\n".join(detail)), RUN_FAILURE)


# --- what LIGGGHTS prints and writes -----------------------------------------

LOOP_LINE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def last_match(lines, pattern, what, source):
    """The match of the last line that matches pattern (a compiled regex); a SoilError
    (exit 1) naming the missing line and where it was looked for otherwise."""
    for line in reversed(lines):
        match = pattern.match(line)
        if match:
            return match
    raise SoilError("no %s line in %s" % (what, source), RUN_FAILURE)


def loop_statistics(lines):
    """Steps, particle-steps and LIGGGHTS loop wall time (s) summed over the runs printed."""
    steps = particle_steps = seconds = 0.0
    ranks = 1
    for line in lines:
        match = LOOP_LINE.match(line)
        if match:
            seconds += float(match.group(1))
            ranks = int(match.group(2))
            steps += int(match.group(3))
            particle_steps += int(match.group(3)) * int(match.group(4))
    rate = particle_steps / seconds / ranks if seconds > 0 else float("nan")
    return {"steps": int(steps), "particle_steps": particle_steps, "loop_s": seconds,
            "particle_steps_per_s_per_rank": rate}


def read_table(path):
    """{column: [values]} of a whitespace- or comma-separated numeric table whose
    column names are on a '#' line (fix print with a title, fix ave/time)."""
    try:
        with open(path) as handle:
            text = handle.read().splitlines()
    except OSError as failure:
        raise SoilError("cannot read %s: %s" % (path, failure.strerror), RUN_FAILURE)
    header = None
    rows = []
    for line in text:
        if line.startswith("#"):
            header = line.lstrip("#").replace(",", " ").split()
        elif line.strip():
            rows.append([float(x) for x in line.replace(",", " ").split()])
    if header is None:
        raise SoilError("%s has no header line" % path, RUN_FAILURE)
    return {name: [row[k] for row in rows] for k, name in enumerate(header)}


def write_csv(path, header, rows):
    """A CSV file of a header line and rows."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def read_csv(path):
    """The rows of a CSV file with a header line, as dicts of strings."""
    try:
        with open(path) as handle:
            return list(csv.DictReader(handle))
    except OSError as failure:
        raise SoilError("cannot read %s: %s" % (path, failure.strerror), RUN_FAILURE)


# --- the identity of a build ---------------------------------------------------

LDD_LINE = re.compile(r"^\s*(libliggghts\S*)\s+=>\s+(/\S+)")


def linked_libraries(launcher):
    """The LIGGGHTS libraries (ours: libliggghts_soil.so, and Debian's libliggghts.so)
    that the dynamic loader gives the launcher, as ldd resolves them; without ldd,
    the libliggghts_soil*.so files next to the launcher."""
    if shutil.which("ldd"):
        proc = subprocess.run(["ldd", launcher], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              encoding="utf-8", errors="replace")
        return sorted(os.path.realpath(m.group(2)) for m in map(LDD_LINE.match, proc.stdout.splitlines()) if m)
    folder = os.path.dirname(launcher)
    return sorted(os.path.join(folder, name) for name in os.listdir(folder)
                  if name.startswith("libliggghts_soil") and ".so" in name)


def file_digest(paths):
    """sha256 of the files' contents, in the given order."""
    digest = hashlib.sha256()
    for path in paths:
        with open(path, "rb") as handle:
            digest.update(handle.read())
    return digest.hexdigest()


def cpu_model():
    """The processor's name from /proc/cpuinfo, for the reports' machine lines."""
    try:
        with open("/proc/cpuinfo") as handle:
            return next(line.split(":", 1)[1].strip() for line in handle if line.startswith("model name"))
    except (OSError, StopIteration):
        return "unknown CPU"


def build_digest(launcher):
    """sha256 over the launcher and the libraries it loads (linked_libraries): a new
    build, or a new LIGGGHTS, is a new digest."""
    return file_digest([launcher] + linked_libraries(launcher))


# --- what the studies share ------------------------------------------------------

def primes_after(start, count):
    """The `count` primes above `start`: the seeds of repeated runs (LIGGGHTS wants
    primes > 10000 for its particle seeds)."""
    found, n = [], start
    while len(found) < count:
        n += 1
        if n % 2 and all(n % k for k in range(3, int(n ** 0.5) + 1, 2)):
            found.append(n)
    return found


def repository_command(program, argv):
    """The command line of a study as a report prints it: paths inside the repository
    relative to its root, paths outside it as <outside the repository>/NAME (a report
    names no path of the machine it was made on)."""
    root = os.path.realpath(REPO_DIR)
    words = [os.path.relpath(os.path.realpath(program), root)]
    for word in argv:
        if os.sep in word and os.path.exists(word):
            path = os.path.realpath(word)
            inside = path == root or path.startswith(root + os.sep)
            word = os.path.relpath(path, root) if inside else "<outside the repository>/" + os.path.basename(path)
        words.append(word)
    return " ".join(words)


def publish_folder(given, default, publish, option="--output-dir"):
    """The folder a study writes into: `given`, else `default` (under examples/output/);
    with `publish` the committed folder, which no other option may then redirect."""
    if publish is not None:
        if given is not None:
            raise SoilError("--publish writes the committed results; %s cannot be given with it" % option)
        return publish
    return given if given is not None else default
