# SPDX-License-Identifier: GPL-2.0-or-later
"""The K_n (draught) stage of the calibration, after Mak, Chen & Sadek (2012): the
ball normal stiffness K_n (N/m, PFC ball value) at which the DEM steady draught
matches the Universal Earthmoving Equation. search_stiffness() is plain Python over
an evaluate([(K_n, seed), ...]) callable, so that its stopping rule is tested on a
known response; DraughtRuns runs and caches the tillage cuts. Method and stopping
rule: calibration/README.md, "K_n stage"."""
import concurrent.futures
import datetime
import glob
import hashlib
import json
import math
import os
import re
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "examples"))
import run_tillage  # noqa: E402  (examples/run_tillage.py)
import soil_tools  # noqa: E402  (examples/soil_tools.py)

# The draught rises by about this fraction of the UEE target per e-fold of K_n near
# K_n* (the --stage draught calibration of 23 December 2026: coarse 118 N over
# 3026..6000 N/m against 472 N, 0.36; fine 65 N over 2.0e4..2.54e4 N/m against 860 N,
# 0.31): the slope of the first step, before two stiffnesses have run.
PRIOR_RELATIVE_SLOPE = 0.35
# One step moves K_n by at most this many e-folds, so that a slope estimated from noisy
# neighbours cannot throw the search out of the range it knows.
MAX_STEP = 1.5
# A new candidate this close (relative, in K_n) to one already run is that one again,
# with more seeds, when the last miss was within NOISY_MISS standard errors (it may be the
# seeds' noise); a larger miss is real and takes its step, however small.
SAME_STIFFNESS = 0.05
NOISY_MISS = 2.0
DECK_SEED = 15485863  # the decks' particleSeed


class CalibrationError(soil_tools.SoilError):
    """A soil that could not be calibrated: reported in RESULTS.md, exit status 1."""

    def __init__(self, message):
        super().__init__(message, soil_tools.RUN_FAILURE)


def stiffness_text(stiffness):
    """K_n (N/m) as the runs are given it and keyed by; calibrated.in carries the same text,
    so that a deck reading it runs the very K_n the calibration ran."""
    return "%.6e" % stiffness


def seeds(count, first=DECK_SEED):
    """The particle seeds of a point's runs: the decks' and the primes after it."""
    return ([first] + soil_tools.primes_after(first, count - 1))[:count]


def cache_key(soil, stiffness, settings, seed=DECK_SEED):
    text = json.dumps({"soil": soil, "ballNormalStiffness": stiffness_text(stiffness), "particleSeed": seed,
                       "settings": settings}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class NotCached(Exception):
    """A run that DraughtRuns(cached_only=True) would have had to start."""


class DraughtRuns:
    """DEM draught as a function of K_n and the particle seed for one soil, cached on disk.
    With cached_only, a point not in the cache raises NotCached instead of running."""

    def __init__(self, soil, options, variables, cached_only=False):
        self.soil = soil
        self.cached_only = cached_only
        self.options = options
        self.variables = dict(variables)
        if options.preset != "default":
            self.variables["preset"] = options.preset
        # A changed deck, driver or build, or another rank count, is a new run. calibrated.in
        # is not in the key: every run here sets ballNormalStiffness itself.
        decks = sorted(glob.glob(os.path.join(run_tillage.COMMON_DIR, "*.in"))) + \
            [run_tillage.soil_file(soil), run_tillage.soil_file(soil, "presets.in"), run_tillage.__file__,
             soil_tools.__file__]
        launcher = soil_tools.find_tool("launcher", options.launcher)
        self.settings = {"variables": self.variables, "reduced": options.reduced,
                         "ranks": options.ranks, "decks": soil_tools.file_digest(decks),
                         "build": soil_tools.build_digest(launcher)}
        self.cache_dir = os.path.join(options.cache_dir, soil)
        os.makedirs(self.cache_dir, exist_ok=True)
        self.results = {}  # (K_n, seed) -> record

    def run_dir(self, point):
        """The folder of a (K_n, seed) point's cut: its tillage.csv, snapshots and result.json."""
        return os.path.join(self.cache_dir, cache_key(self.soil, point[0], self.settings, point[1]))

    def run_one(self, point, need=()):
        """The record of a (K_n, seed) point: from the cache, or run. A cached record without
        the fields in `need` (kept before records had them) gets them from the run again;
        its own figures, wall time and date stay."""
        stiffness, seed = point
        run_dir = self.run_dir(point)
        path = run_dir + ".json"
        cached = None
        if os.path.exists(path):
            with open(path) as handle:
                cached = json.load(handle)
            if all(name in cached for name in need):
                return dict(cached, cached=True)
        if self.cached_only:
            raise NotCached("K_n = %g N/m, seed %d" % point)
        variables = dict(self.variables, ballNormalStiffness=stiffness_text(stiffness), particleSeed=str(seed))
        started = time.time()
        try:
            case = run_tillage.run_case(self.soil, variables, ranks=self.options.ranks,
                                        reduced=self.options.reduced, output_dir=run_dir,
                                        cache_dir=os.path.join(self.options.cache_dir, "bins"),
                                        launcher=self.options.launcher, blade=self.options.blade,
                                        uee=self.options.uee, report=lambda *_: None)
        except soil_tools.SoilError as failure:
            raise CalibrationError("run at K_n = %g N/m, seed %d failed: %s" % (stiffness, seed, failure))
        # What else the cut measured, for studies that judge a calibration on what it was not
        # calibrated on (examples/calibrated_presets.py); None where the cut left no furrow.
        response = case.get("soil_response", {})
        packing, bonds_per_particle = bin_structure(case["bin_dir"])
        record = {"soil": self.soil, "ballNormalStiffness_N_m": stiffness, "particleSeed": seed,
                  "draught_mean_N": case["draught_mean_N"], "draught_std_N": case["draught_std_N"],
                  "vertical_mean_N": case["vertical_mean_N"], "furrow_width_m": response.get("furrow_width_m"),
                  "rupture_distance_m": response.get("rupture_distance_m"), "particles": case["particles"],
                  "core_packing": packing, "bonds_per_particle": bonds_per_particle,
                  "wall_time_s": time.time() - started, "build": self.settings["build"][:12],
                  "finished": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC")}
        if not (record["draught_mean_N"] > 0 and math.isfinite(record["draught_mean_N"])):
            raise CalibrationError("run at K_n = %g N/m gave draught %r" % (stiffness, record["draught_mean_N"]))
        if cached is not None:
            if abs(record["draught_mean_N"] - cached["draught_mean_N"]) > 1e-9 * cached["draught_mean_N"]:
                raise CalibrationError("run at K_n = %g N/m, seed %d again: draught %.6f N, cached %.6f N: the "
                                       "build or decks are not those of the cache record %s"
                                       % (stiffness, seed, record["draught_mean_N"], cached["draught_mean_N"], path))
            record = dict(cached, **{name: record[name] for name in record if name not in cached},
                          fields_added=record["finished"])
        with open(path, "w") as handle:
            json.dump(record, handle, indent=1)
        return dict(record, cached=False)

    def evaluate(self, points, need=()):
        """Draughts (N) of (K_n, seed) points, the new ones options.jobs at a time; `need`:
        record fields a point's record must have (DraughtRuns.run_one)."""
        todo = [p for p in points if p not in self.results or not all(n in self.results[p] for n in need)]
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.options.jobs) as pool:
            for point, record in zip(todo, pool.map(lambda p: self.run_one(p, need), todo)):
                self.results[point] = record
                print("  %s: K_n = %9.4g N/m, seed %d -> draught %8.2f N (window std %.2f)%s"
                      % (self.soil, point[0], point[1], record["draught_mean_N"], record["draught_std_N"],
                         " [cached]" if record["cached"] else ""), flush=True)
        return [self.results[p]["draught_mean_N"] for p in points]


def bin_structure(bin_dir):
    """The settled bin's solid fraction in its core and its bonds per particle (2 x bonds /
    particles), from what bin.in and bonding.in wrote; None where a line is missing."""
    found = {}
    patterns = {"packing": (os.path.join(bin_dir, "bin_state.in"), re.compile(r"^variable corePacking equal (\S+)$")),
                "bonds": (os.path.join(bin_dir, "bin.log"), re.compile(r"^bonds: \S+ created, (\S+) per particle$"))}
    for name, (path, pattern) in patterns.items():
        with open(path) as handle:
            matches = [pattern.match(line.strip()) for line in handle]
        values = [float(m.group(1)) for m in matches if m]
        found[name] = values[-1] if values else None
    return found["packing"], found["bonds"]


def pooled_spread(points):
    """The seed-to-seed standard deviation pooled over every stiffness run with two or
    more seeds (it hardly depends on K_n near K_n*), and its degrees of freedom."""
    squares, dof = 0.0, 0
    for draughts in points.values():
        if len(draughts) >= 2:
            mean = sum(draughts) / len(draughts)
            squares += sum((d - mean) ** 2 for d in draughts)
            dof += len(draughts) - 1
    return (math.sqrt(squares / dof) if dof else float("nan")), dof


def local_slope(points, log_stiffness, target):
    """dF/d ln K_n from the means of the (up to) three stiffnesses nearest ln K_n
    (least squares), or the prior slope where fewer than two have run or the fit is
    not rising (the draught rises with K_n: a falling fit is noise)."""
    near = sorted(points, key=lambda k: abs(math.log(k) - log_stiffness))[:3]
    if len(near) >= 2:
        xs = [math.log(k) for k in near]
        ys = [sum(points[k]) / len(points[k]) for k in near]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        if slope > 0:
            return slope, "fitted over %d stiffnesses" % len(near)
    return PRIOR_RELATIVE_SLOPE * target, "prior (%.2f x the target per e-fold)" % PRIOR_RELATIVE_SLOPE


def search_stiffness(evaluate, target, start, bracket, seed_count, max_rounds, tolerance=0.0):
    """K_n* of one soil. Each round runs the candidate K_n at seed_count seeds side by side
    (evaluate([(K_n, seed), ...]) -> draughts) and stops when the UEE target lies within
    the standard error of the candidate's mean draught, s/sqrt(n) with s the seed spread
    pooled over every stiffness run so far (or within tolerance x target, if larger);
    otherwise it takes a Newton step on ln K_n with the local slope (local_slope), at
    most MAX_STEP e-folds, clamped to the bracket. A candidate within SAME_STIFFNESS of
    one already run is that one with seed_count more seeds, if the last miss was within
    NOISY_MISS standard errors. Returns a dict: stiffness,
    draught, standard_error, spread, slope, rounds, points ({K_n: [draughts]}), outcome;
    a CalibrationError where the bracket's end is reached with the target beyond it, or
    after max_rounds."""
    low, high = math.log(bracket[0]), math.log(bracket[1])
    points, used, noisy = {}, {}, True
    candidate = min(bracket[1], max(bracket[0], start))
    for number in range(1, max_rounds + 1):
        near = [k for k in points if abs(k / candidate - 1) <= SAME_STIFFNESS] if noisy else []
        stiffness = near[0] if near else candidate
        first = used.get(stiffness, 0)
        batch = [(stiffness, seed) for seed in seeds(first + seed_count)[first:]]
        points.setdefault(stiffness, []).extend(evaluate(batch))
        used[stiffness] = first + seed_count
        draughts = points[stiffness]
        mean = sum(draughts) / len(draughts)
        spread, dof = pooled_spread(points)
        error = spread / math.sqrt(len(draughts)) if dof else float("nan")  # no seed spread yet: no stop
        slope, how = local_slope(points, math.log(stiffness), target)
        result = {"stiffness": stiffness, "draught": mean, "standard_error": error, "spread": spread,
                  "spread_dof": dof, "slope": slope, "slope_source": how, "rounds": number, "points": points}
        print("  candidate %d: K_n %.5g N/m, %d seed(s): %.2f N +- %.2f N (seed spread %.2f N, %d dof) against "
              "%.2f N; slope %.1f N per e-fold (%s)" % (number, stiffness, len(draughts), mean, error, spread, dof,
                                                       target, slope, how), flush=True)
        within_error, within_tolerance = abs(mean - target) <= error, abs(mean - target) <= tolerance * target
        if within_error or within_tolerance:
            result["outcome"] = ("the target within %s of the mean of %d seeds at candidate %d"
                                 % ("one standard error" if within_error else "the tolerance %g" % tolerance,
                                    len(draughts), number))
            return result
        noisy = abs(mean - target) <= NOISY_MISS * error
        step = max(-MAX_STEP, min(MAX_STEP, (target - mean) / slope))
        next_k = min(high, max(low, math.log(stiffness) + step))
        if abs(next_k - math.log(stiffness)) < 1e-12:
            raise CalibrationError("no bracket: the draught at K_n = %.4g N/m, the end of the bracket %g..%g N/m, "
                                   "is %.2f N against the UEE target %.2f N" % (stiffness, bracket[0], bracket[1],
                                                                                mean, target))
        candidate = math.exp(next_k)
    raise CalibrationError("the target %.2f N not within the standard error after %d rounds (last: K_n %.4g N/m, "
                           "%.2f +- %.2f N)" % (target, max_rounds, result["stiffness"], result["draught"],
                                                result["standard_error"]))
