#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The cost of every optional effect, as the ratio of run times with and
# without it (tests/README.md, "Benchmarks"). Two scenes, the other settings at the
# tillage decks' defaults (bending and twisting on, tension_cutoff, local damping,
# broken-bond log, no rolling resistance, no VTK):
#   bed  tests/benchmarks/effects_bed.in on 1 rank: a bonded block sheared under gravity,
#        measured as the instructions it executes (valgrind's callgrind, METER=instructions,
#        the default when valgrind is installed: exact, whatever the machine's load; one round
#        of BED_STEPS=20 steps, VTK every 10) or its CPU time (METER=cpu, /usr/bin/time user +
#        system; 1000 steps, VTK every 50), each less that of the same run without time steps
#   cut  the reduced tillage cut (examples/run_tillage.py --reduced) on 2 ranks, cut stage
#        only: the effects that leave the settled bin alone (VTK, active zone)
# Each configuration runs once per round, rounds interleaved, so that a change of the
# machine's load falls on all alike; the table gives the ratio of the fastest runs,
# the median of the per-round ratios and their spread.
#
#   tests/benchmarks/effects.sh [BUILD_DIR]          (default build/; ROUNDS=5, CUT_ROUNDS=3,
#                                                    SCENES="bed cut")
#   tests/benchmarks/effects.sh --draught [BUILD_DIR] the coarse deck with each effect toggled,
#                                                    2 ranks: steady draughts (long: minutes each)
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
mode=costs
if [ "${1:-}" = "--draught" ]; then
  mode=draught
  shift
fi
build=$(cd "${1:-$repo/build}" && pwd)
rounds=${ROUNDS:-5}
if command -v valgrind > /dev/null; then meter=${METER:-instructions}; else meter=${METER:-cpu}; fi
if [ "$meter" = instructions ]; then
  bed_steps=${BED_STEPS:-20}
  vtk_every=10
else
  bed_steps=${BED_STEPS:-1000}
  vtk_every=50
fi
cut_rounds=${CUT_ROUNDS:-3}  # the cut scene in the first rounds only: its runs are long
scenes=${SCENES:-bed cut}
launcher=$build/liggghts-soil
for tool in "$launcher" "$build/src_extension/tools/soil-blade" "$build/calibration/soil-uee"; do
  [ -x "$tool" ] || { echo "effects.sh: $tool not found: build first (cmake --build $build)" >&2; exit 2; }
done
work=$(mktemp -d -t soil-effects-XXXXXX)
results=$work/results.tsv
: > "$results"
echo "effects.sh: $mode, working in $work; load at start: $(uptime)"

# name | effect | the -var settings that differ from the reference (';' between words)
bed_configurations=(
  "setup|the run without time steps (subtracted)|benchmarkSteps;0"
  "reference|-|"
  "reference_again|noise: the reference against itself|"
  "bending_off|bending moments|bending;off"
  "twisting_off|twisting moments|twisting;off"
  "mohr_coulomb|Mohr-Coulomb strength rule|strengthRule;tension_cutoff on mohr_coulomb on"
  "damping_off|local damping|damping;0"
  "rolling_cdt|rolling resistance cdt|rolling;cdt"
  "rolling_epsd|rolling resistance epsd|rolling;epsd"
  "rolling_epsd2|rolling resistance epsd2|rolling;epsd2"
  "rolling_epsd3|rolling resistance epsd3|rolling;epsd3"
  "log_off|broken-bond log|bondOptions;"
  "particle_vtk|VTK of the particles|vtkEvery;$vtk_every"
  "bond_vtk|VTK of the bonds|bondVtkEvery;$vtk_every"
)
bed_reference=(bending on twisting on damping 1 bondOptions "log broken.csv" benchmarkSteps "$bed_steps")

# Cut scene: only inputs that leave the settled bin alone (one bin for all); the bond and
# rolling settings are soil inputs, each of which would settle a bin of its own.
cut_configurations=(
  "reference|-|"
  "reference_again|noise: the reference against itself|"
  "vtk|VTK of particles and blade (vtk 1, every 0.01 s)|vtk;1"
)
# Draught mode: the coarse deck with each effect toggled (a bin per soil input).
draught_configurations=(
  "reference|-|"
  "bending_off|bending moments|bondBending;off"
  "twisting_off|twisting moments|bondTwisting;off"
  "mohr_coulomb|Mohr-Coulomb strength rule|bondStrengthRule;mohr_coulomb"
  "rolling_epsd2|rolling resistance epsd2|rollingFriction;epsd2"
)
# The active zone, when the decks have it (fix active_zone/mesh, -var activeZone 0|1).
if grep -q "^variable activeZone " "$repo"/examples/common/*.in; then
  cut_configurations+=("active_zone_off|active zone|activeZone;0" "active_zone_on|active zone|activeZone;1")
  draught_configurations+=("active_zone_off|active zone|activeZone;0")
fi

# Fills the array `settings` from a configuration's ';'-separated field.
split_settings() {
  settings=()
  [ -n "$1" ] && IFS=';' read -r -a settings <<< "$1"
  # read drops a trailing empty field: "name;" sets name to the empty string.
  if (( ${#settings[@]} % 2 )); then settings+=(""); fi
  return 0
}

run_bed() {  # name round settings...
  local name=$1 round=$2
  shift 2
  local dir=$work/bed_${name}_$round
  mkdir -p "$dir"
  # LIGGGHTS keeps the first -var of a name: the configuration's own settings go first.
  local args=() overrides=("$@" "${bed_reference[@]}") k
  for ((k = 0; k < ${#overrides[@]}; k += 2)); do
    args+=(-var "${overrides[k]}" "${overrides[k + 1]}")
  done
  local measure=(/usr/bin/time -f "cpu %U %S" -o cpu.txt)
  [ "$meter" = instructions ] && measure=(valgrind --tool=callgrind --callgrind-out-file=/dev/null)
  (cd "$dir" && "${measure[@]}" "$launcher" -in "$repo/tests/benchmarks/effects_bed.in" -log none \
     "${args[@]}" > screen.txt 2>&1) ||
    { echo "effects.sh: bed $name failed, see $dir/screen.txt" >&2; tail -5 "$dir/screen.txt" >&2; exit 1; }
  local value
  if [ "$meter" = instructions ]; then
    value=$(sed -n 's/^==[0-9]*== Collected : \([0-9]*\)$/\1/p' "$dir/screen.txt")
  else
    value=$(awk '/^cpu/ {print $2 + $3}' "$dir/cpu.txt")
  fi
  printf 'bed\t%s\t%s\t%s\n' "$name" "$round" "$value" >> "$results"
  rm -rf "$dir/vtk"
}

run_cut() {  # name round output-dir settings...
  local name=$1 round=$2 out=$3
  shift 3
  local args=() pairs=("$@") k
  for ((k = 0; k < ${#pairs[@]}; k += 2)); do
    args+=(--var "${pairs[k]}" "${pairs[k + 1]}")
  done
  /usr/bin/python3 "$repo/examples/run_tillage.py" --soil "${soil:-coarse}" ${reduced:+--reduced} --ranks 2 \
    --launcher "$launcher" --blade "$build/src_extension/tools/soil-blade" --uee "$build/calibration/soil-uee" \
    --cache-dir "$work/bins" --output-dir "$out" "${args[@]}" > "$out.txt" 2>&1 ||
    { echo "effects.sh: cut $name failed, see $out.txt" >&2; tail -5 "$out.txt" >&2; exit 1; }
  /usr/bin/python3 - "$out/result.json" "$name" "$round" "$scene" >> "$results" <<'EOF'
import json, sys
result = json.load(open(sys.argv[1]))
print("%s\t%s\t%s\t%.6g\t%.6g\t%.6g" % (sys.argv[4], sys.argv[2], sys.argv[3], result["cut_loops"]["loop_s"],
                                       result["draught_mean_N"], result["draught_std_N"]))
EOF
  rm -rf "$out/vtk"
}

if [ "$mode" = costs ]; then
  for ((round = 1; round <= rounds; round++)); do
    for scene in $scenes; do
      if [ "$scene" = cut ] && ((round > cut_rounds)); then
        continue
      elif [ "$scene" = bed ]; then
        # Instruction counts are the same in every round.
        [ "$meter" = instructions ] && ((round > 1)) && continue
        for configuration in "${bed_configurations[@]}"; do
          IFS='|' read -r name effect fields <<< "$configuration"
          split_settings "$fields"
          run_bed "$name" "$round" "${settings[@]}"
        done
      else
        reduced=1
        for configuration in "${cut_configurations[@]}"; do
          IFS='|' read -r name effect fields <<< "$configuration"
          split_settings "$fields"
          mkdir -p "$work/cut"
          run_cut "$name" "$round" "$work/cut/${name}_$round" "${settings[@]}"
        done
      fi
    done
    echo "effects.sh: round $round of $rounds done; load $(uptime | sed 's/.*load average: //')"
  done
else
  # One coarse cut per configuration (draughts are deterministic for given inputs and ranks).
  scene=coarse
  reduced=
  for configuration in "${draught_configurations[@]}"; do
    IFS='|' read -r name effect fields <<< "$configuration"
    split_settings "$fields"
    mkdir -p "$work/coarse"
    run_cut "$name" 1 "$work/coarse/$name" "${settings[@]}"
    echo "effects.sh: coarse $name done; load $(uptime | sed 's/.*load average: //')"
  done
fi

echo "effects.sh: load at end: $(uptime)"
/usr/bin/python3 - "$results" "$mode" "$meter" <<'EOF'
import statistics, sys
rows = [line.rstrip("\n").split("\t") for line in open(sys.argv[1]) if line.strip()]
# The pairs compared: (scene, effect, with, without); an effect on by default is "with" in the reference.
pairs = [
    ("bending moments", "reference", "bending_off"),
    ("twisting moments", "reference", "twisting_off"),
    ("Mohr-Coulomb strength rule", "mohr_coulomb", "reference"),
    ("local damping", "reference", "damping_off"),
    ("rolling resistance cdt", "rolling_cdt", "reference"),
    ("rolling resistance epsd", "rolling_epsd", "reference"),
    ("rolling resistance epsd2", "rolling_epsd2", "reference"),
    ("rolling resistance epsd3", "rolling_epsd3", "reference"),
    ("broken-bond log", "reference", "log_off"),
    ("VTK of the particles (dump custom/vtk)", "particle_vtk", "reference"),
    ("VTK of the bonds (fix parallel_bond/vtk)", "bond_vtk", "reference"),
    ("VTK of particles and blade (vtk 1)", "vtk", "reference"),
    ("active zone", "active_zone_on", "active_zone_off"),
    ("noise: reference against itself", "reference_again", "reference"),
]
times = {}
for row in rows:
    times.setdefault((row[0], row[1]), {})[int(row[2])] = [float(v) for v in row[3:]]
# Bed: instructions or CPU seconds of the time steps alone, the same round's setup-only run
# subtracted.
setup = times.pop(("bed", "setup"), {})
for (scene, name), values in times.items():
    if scene == "bed":
        for r in values:
            values[r][0] -= setup[r][0]
if sys.argv[2] == "draught":
    reference = times[("coarse", "reference")][1]
    print("\n| configuration | cut loop time (s) | ratio to reference | steady draught (N) | std (N) | change (N) |")
    print("|---|---|---|---|---|---|")
    for (scene, name), values in times.items():
        loop, draught, std = values[1]
        print("| %s | %.1f | %.3f | %.1f | %.1f | %+.1f |" % (name, loop, loop / reference[0], draught, std,
                                                          draught - reference[1]))
    sys.exit(0)
unit = "10^9 instructions" if sys.argv[3] == "instructions" else "s"
scale = 1e-9 if sys.argv[3] == "instructions" else 1.0
print("\nbed: %s of the time steps (%s); cut: LIGGGHTS loop time of the cut (s, wall clock)"
      % ("instructions" if sys.argv[3] == "instructions" else "CPU time", unit))
# Load only ever slows a run down, so the fastest of the rounds is the best estimate of the work;
# the per-round ratios show the spread.
print("\n| scene | effect | fastest with / without | ratio of the fastest | median of per-round ratios | per-round ratios |")
print("|---|---|---|---|---|---|")
for scene in ("bed", "cut"):
    for effect, on, off in pairs:
        if (scene, on) not in times or (scene, off) not in times:
            continue
        with_, without = times[(scene, on)], times[(scene, off)]
        ratios = [with_[r][0] / without[r][0] for r in sorted(with_) if r in without]
        fastest_with, fastest_without = min(v[0] for v in with_.values()), min(v[0] for v in without.values())
        factor = scale if scene == "bed" else 1.0
        print("| %s | %s | %.3f / %.3f | %.3f | %.3f | %s |" % (
            scene, effect, fastest_with * factor, fastest_without * factor, fastest_with / fastest_without,
            statistics.median(ratios), " ".join("%.2f" % r for r in ratios)))
EOF
echo "effects.sh: raw times in $results"
