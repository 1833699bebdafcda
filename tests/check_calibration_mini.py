# SPDX-License-Identifier: GPL-2.0-or-later
"""The K_n calibration (calibration/calibrate.py, its default --stage draught).
  stopping   the stopping rule on known responses, without LIGGGHTS: it stops at
             the first candidate whose seeds' mean lies within one standard error
             (pooled seed spread / sqrt(n)) of the target and not before; its Newton
             steps use the prior slope first, then the fitted one; a candidate next
             to one already run gets more seeds there when the miss was within two
             standard errors, and is run as a new candidate when the miss was larger
             (the seeds agree closely); the bracket's end with the
             target beyond it is "no bracket"; the cache key differs for 1 and 2
             ranks, a launcher one byte longer and another seed, and repeats; --publish
             of a preset other than default writes into calibration/preset_<name>/;
  bad_input  an unknown preset, a negative tolerance, a bracket that cannot contain
             K_n*, a missing tool, an unknown --var and --publish with the reduced
             scene: one line, exit status 2, no run started;
  mini       from a fresh clone of HEAD with the default output folders, the reduced
             scene: the K_n stage (2 seeds a candidate) and the direct-shear check in
             the small box; K_n* found (exit 0), RESULTS.md with the check's c and phi,
             their 95% intervals beside the inputs, the summed wall time of the runs,
             their date and build digest and a command without absolute paths;
             calibrated.in in the output folder; git status clean; a second
             invocation takes every run from the cache with the same numbers."""
import argparse
import math
import os
import re
import shutil
import sys
import tempfile

import decktest
import fresh_clone
from decktest import soil_tools

CALIBRATE = os.path.join(decktest.ROOT, "calibration", "calibrate.py")
sys.path.insert(0, os.path.dirname(CALIBRATE))
import draught_stage  # noqa: E402


class Response:
    """F = a + b ln K_n plus a fixed offset per seed (the packings' scatter)."""

    def __init__(self, a=-400.0, b=80.0, scatter=(4.0, -4.0, 3.0, -3.0, 1.0, -1.0, 2.0, -2.0, 5.0, -5.0, 0.5, -0.5)):
        self.a, self.b, self.scatter = a, b, dict(zip(draught_stage.seeds(len(scatter)), scatter))
        self.calls = []

    def draught(self, stiffness, seed):
        return self.a + self.b * math.log(stiffness) + self.scatter[seed]

    def __call__(self, points):
        self.calls.append(list(points))
        return [self.draught(k, seed) for k, seed in points]


def check_stopping():
    target = 400.0
    response = Response()
    found = draught_stage.search_stiffness(response, target, 6000.0, (1e3, 1e5), 2, 6)
    root = math.exp((target - response.a) / response.b)
    decktest.require(found["outcome"].startswith("the target within one standard error") and
                     abs(found["draught"] - target) <= found["standard_error"] and
                     abs(math.log(found["stiffness"] / root)) <= 2 * found["standard_error"] / response.b,
                     "known response: K_n* %.5g N/m (root %.5g), %.2f +- %.2f N against %.0f N after %d candidates"
                     % (found["stiffness"], root, found["draught"], found["standard_error"], target, found["rounds"]))
    decktest.require(all(len(batch) == 2 for batch in response.calls) and
                     all(abs(m - target) > e for m, e in means_and_errors(response)[:-1]),
                     "two seeds side by side per candidate; every earlier candidate was more than one standard "
                     "error from the target")
    first_step = math.log(response.calls[1][0][0] / 6000.0)
    expected = (target - (response.a + response.b * math.log(6000.0))) / (draught_stage.PRIOR_RELATIVE_SLOPE * target)
    decktest.require(abs(first_step - max(-draught_stage.MAX_STEP, min(draught_stage.MAX_STEP, expected))) < 1e-9,
                     "the first step uses the prior slope %.2f x target per e-fold (step %.3f e-folds)"
                     % (draught_stage.PRIOR_RELATIVE_SLOPE, first_step))
    decktest.require(abs(found["slope"] - response.b) < 1e-6 * response.b and "fitted" in found["slope_source"],
                     "later steps use the fitted slope (%.3f N per e-fold, response %.0f)" % (found["slope"], response.b))
    # The target a hair beside the start: the next candidate is the start again, with 2 more seeds.
    near = Response(scatter=(6.0, 2.0, -3.0, -5.0, 1.0, -1.0, 2.0, -2.0))
    start_draught = near.a + near.b * math.log(5000.0)
    again = draught_stage.search_stiffness(near, start_draught + 1.0, 5000.0, (1e3, 1e5), 2, 4)
    first = near.calls[0][0][0]
    decktest.require([k for k, _ in near.calls[1]] == [first, first] and
                     [s for _, s in near.calls[1]] == draught_stage.seeds(4)[2:],
                     "a candidate within %g of one already run is that one with the next seeds: %s"
                     % (draught_stage.SAME_STIFFNESS, near.calls[:2]))
    decktest.require(len(again["points"][first]) >= 4, "the stiffness then has %d seeds" % len(again["points"][first]))
    # A miss of 10 standard errors whose Newton step is 3 %: a new candidate there, not more seeds.
    close = Response(scatter=(0.5, -0.5, 0.5, -0.5, 0.5, -0.5))
    close_target = close.a + close.b * math.log(5000.0) - 0.03 * draught_stage.PRIOR_RELATIVE_SLOPE * 400.0
    stepped = draught_stage.search_stiffness(close, close_target, 5000.0, (1e3, 1e5), 2, 6)
    second = close.calls[1][0][0]
    decktest.require(0.0 < 1.0 - second / 5000.0 < draught_stage.SAME_STIFFNESS and
                     stepped["outcome"].startswith("the target within one standard error"),
                     "a real miss whose step is within %g: the step taken (K_n %.5g after 5000 N/m), then %s"
                     % (draught_stage.SAME_STIFFNESS, second, stepped["outcome"]))
    try:
        draught_stage.search_stiffness(Response(), 2000.0, 6000.0, (1e3, 2e4), 2, 6)
        decktest.require(False, "a target above the bracket's draught is refused")
    except draught_stage.CalibrationError as failure:
        decktest.require(str(failure).startswith("no bracket: the draught at K_n = 2e+04 N/m"),
                         "a target beyond the bracket: %s" % failure)


def means_and_errors(response):
    """(mean, standard error) of each candidate as the search saw it."""
    points, out = {}, []
    for batch in response.calls:
        for k, seed in batch:
            points.setdefault(k, []).append(response.draught(k, seed))
        spread, _ = draught_stage.pooled_spread(points)
        k = batch[0][0]
        out.append((sum(points[k]) / len(points[k]), spread / math.sqrt(len(points[k]))))
    return out


def run_key(options, stiffness=1e3, seed=draught_stage.DECK_SEED):
    runs = draught_stage.DraughtRuns("coarse", options, {})
    return draught_stage.cache_key("coarse", stiffness, runs.settings, seed)


def check_cache_keys(workdir):
    options = argparse.Namespace(var=[], reduced=True, ranks=1, cache_dir=os.path.join(workdir, "keys"),
                                 launcher=soil_tools.find_tool("launcher"), preset="default")
    one = run_key(options)
    two = run_key(argparse.Namespace(**dict(vars(options), ranks=2)))
    changed = os.path.join(workdir, "liggghts-soil")
    shutil.copy(options.launcher, changed)
    with open(changed, "ab") as handle:
        handle.write(b"\0")
    other_build = run_key(argparse.Namespace(**dict(vars(options), launcher=changed)))
    other_seed = run_key(options, seed=draught_stage.seeds(2)[1])
    decktest.require(len({one, two, other_build, other_seed}) == 4 and run_key(options) == one,
                     "cache keys: 1 rank %s, 2 ranks %s, a launcher one byte longer %s, another seed %s; the same "
                     "inputs give the same key" % (one, two, other_build, other_seed))


def calibrate(folder, *extra, **environment):
    command = [sys.executable, os.path.join(folder, "calibration", "calibrate.py"), "--soil", "coarse", "--reduced",
               "--shear-scene", "small", "--shear-specimens", "2"] + list(extra)
    env = dict(os.environ, **environment)
    return soil_tools.run(command, folder, env=env, timeout=1200)


def check_bad_input():
    workdir = tempfile.mkdtemp(prefix="soil-calibration-input-")
    clone = fresh_clone.clone(workdir)
    missing = os.path.join(workdir, "no-such-soil-uee")
    for extra, environment, message in (
            (["--preset", "fastest"], {}, "--preset fastest is not a preset (valid: quick, default, converged)"),
            (["--tolerance", "-0.01"], {}, "--tolerance -0.01 must be in [0, 1)"),
            (["--bracket", "5e4", "1e3"], {}, "--bracket 50000 1000 cannot contain K_n*: it needs 0 < LOW < HIGH"),
            ([], {"SOIL_UEE": missing}, "$SOIL_UEE %s is not an executable file" % missing),
            (["--var", "bladeDepht", "0.1"], {}, "unknown deck variable 'bladeDepht' (known: "),
            (["--publish"], {}, "--publish replaces the committed results: not with --reduced")):
        code, lines = calibrate(clone, *extra, **environment)
        decktest.require(code == 2 and len(lines) == 1 and lines[0].startswith("calibrate.py: error: " + message),
                         "%s: one line, exit 2 (%d): %s" % (" ".join(extra) or environment, code, lines[:3]))
    decktest.require(not os.path.exists(os.path.join(clone, "calibration", "runs")) and
                     not os.path.exists(os.path.join(clone, "examples", "output")), "no run was started")
    fresh_clone.require_clean(clone, "the refused calibrations")
    decktest.cleanup(workdir)


def results_numbers(text):
    """The numbers of RESULTS.md's K_n* and direct-shear rows."""
    return [line for line in text.split("## Draught, φ and c together")[0].splitlines() if line.startswith("| coarse |")]


def check_mini():
    workdir = tempfile.mkdtemp(prefix="soil-calibration-mini-")
    check_cache_keys(workdir)
    clone = fresh_clone.clone(workdir)
    code, lines = calibrate(clone, "--start", "2000")
    print("\n".join(lines))
    decktest.require(code == 0 and any(l.startswith("coarse soil: K_n* = ") for l in lines),
                     "K_n* found on the reduced scene, exit 0 (%d)" % code)
    output = os.path.join(clone, "examples", "output", "calibration")
    rows = decktest.read_csv(os.path.join(output, "calibration_runs.csv"))
    decktest.require(len(rows) % 2 == 0 and 2 <= len(rows) <= 12 and
                     all(math.isfinite(float(r["draught_mean_N"])) and float(r["draught_mean_N"]) > 0 for r in rows),
                     "%d draught runs, two seeds a candidate, all finite and positive" % len(rows))
    with open(os.path.join(output, "RESULTS.md")) as handle:
        text = handle.read()
    table = results_numbers(text)
    check = [line for line in table if re.match(r"^\| coarse \| \S+ \| 35\.0 \| \S+ \[\S+, \S+\] \(input (inside|outside)\)"
                                                r" \| 2\.00 \| \S+ \[\S+, \S+\] \(input (inside|outside)\) \|", line)]
    decktest.require("## Direct shear of the calibrated soil" in text and len(check) == 1,
                     "RESULTS.md: the direct shear at K_n* beside the inputs 35 deg and 2 kPa, with intervals: %s" % check)
    total = sum(float(r["wall_time_s"]) for r in rows) + sum(
        float(r["wall_time_s"]) for r in decktest.read_csv(os.path.join(output, "calibration_shear_runs.csv")))
    summed = re.search(r"their wall times adding up to (\d+) s", text)
    decktest.require(summed and abs(int(summed.group(1)) - total) <= 1 and
                     re.search(r"they ran \d{4}-\d\d-\d\d \d\d:\d\d UTC.* with the build [0-9a-f]{12}", text),
                     "RESULTS.md sums the runs' own wall times (%.0f s) and names their date and build" % total)
    decktest.require(clone not in text and decktest.ROOT not in text and tempfile.gettempdir() not in text and
                     "Command: `calibration/calibrate.py --soil coarse --reduced" in text,
                     "RESULTS.md's command is relative to the repository and names no path of the machine")
    with open(os.path.join(output, "coarse_soil", "calibrated.in")) as handle:
        written = [l for l in handle if l.startswith("variable calibratedBallNormalStiffness_default index ")]
    decktest.require(len(written) == 1, "calibrated.in with K_n* of the default preset in the output folder")
    decktest.require("## Draught, φ and c together\n\nNot studied here" in text,
                     "RESULTS.md: no sensitivity table beside it, so the three targets together are 'not studied'")
    fresh_clone.require_clean(clone, "calibrate.py (the K_n stage and the check)")
    # A sensitivity answer beside the results (as sensitivity.py writes it) is reported.
    os.makedirs(os.path.join(output, "sensitivity"))
    with open(os.path.join(output, "sensitivity", "sensitivity_combination.csv"), "w") as handle:
        handle.write("soil,name,kind,calibrated,combination,steps,measured,measured_se,target,tolerance,met\n"
                     "coarse,bondStrengthScale,parameter,1,3.5,5.614,,,,,\n"
                     "coarse,phi,quantity,20.8,35,,,,35,7.1,no\n")
    code_again, _ = calibrate(clone, "--start", "2000")
    again = decktest.read_csv(os.path.join(output, "calibration_runs.csv"))
    with open(os.path.join(output, "RESULTS.md")) as handle:
        text_again = handle.read()
    decktest.require(code_again == 0 and all(r["cached"] == "1" for r in again) and
                     [r["draught_mean_N"] for r in again] == [r["draught_mean_N"] for r in rows] and
                     results_numbers(text_again) == table and "This invocation ran 0 of them anew" in text_again,
                     "a second invocation takes every run from the cache and reports the same numbers")
    decktest.require("| coarse | φ (°) | 20.8 | 35 | 7.1 | 35 | not run | no |" in text_again and
                     "coarse: bondStrengthScale 1 → 3.5 (+5.6 steps) — 5.6 steps at most: beyond the range where the "
                     "table can be trusted, so not run." in text_again,
                     "RESULTS.md reports the sensitivity's combination found beside it")
    decktest.require("Its runs' build is not in the file" in text_again,
                     "RESULTS.md says the sensitivity file does not name its runs' build")
    decktest.cleanup(workdir)


def check_publish_folders():
    """--publish of the default preset writes into calibration/, of another preset into
    calibration/preset_<name>/, so that one preset's report never replaces another's."""
    import calibrate  # noqa: E402  (calibration/calibrate.py; parses only, runs nothing)
    here = os.path.dirname(CALIBRATE)
    for preset, folder in (("default", here), ("quick", os.path.join(here, "preset_quick"))):
        options = calibrate.parse_arguments(["--soil", "coarse", "--preset", preset, "--publish"])
        decktest.require(options.output_dir == folder and options.results == os.path.join(folder, "RESULTS.md"),
                         "--publish --preset %s writes into %s" % (preset, os.path.relpath(folder, decktest.ROOT)))


SUBTESTS = {"stopping": lambda: (check_stopping(), check_publish_folders()), "bad_input": check_bad_input,
            "mini": check_mini}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SUBTESTS:
        sys.exit("usage: check_calibration_mini.py " + "|".join(SUBTESTS))
    decktest.main(SUBTESTS[sys.argv[1]])
