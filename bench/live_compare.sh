#!/bin/sh
# issue #6 section 3, seed 003's point: directed-ga against ga in live mode, same budget, SEEDS
# seeds: robot trials each needs to first reach a common speed (90 % of the lower of the two
# final best speeds, pooled over seeds as the median), and falls.
# Usage: bench/live_compare.sh EVOGAIT [ROBOT] [GAIT] [BUDGET] [SEEDS]
# One run after another on one core (a live run is one robot: it cannot run trials in parallel).
set -eu
EVOGAIT=${1:?usage: live_compare.sh EVOGAIT [ROBOT] [GAIT] [BUDGET] [SEEDS]}
ROBOT=${2:-brat}
GAIT=${3:-fourier}
BUDGET=${4:-60}
SEEDS=${5:-5}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
for opt in ga directed-ga; do
  s=1
  while [ "$s" -le "$SEEDS" ]; do
    "$EVOGAIT" live --robot "$ROBOT" --gait "$GAIT" --optimizer "$opt" --budget "$BUDGET" \
      --seed "$s" --no-db --out "$DIR/out" --json >"$DIR/$opt-$s.json" 2>/dev/null
    s=$((s + 1))
  done
done
python3 - "$DIR" "$SEEDS" "$ROBOT" "$GAIT" "$BUDGET" <<'PY'
import json, statistics, sys
d, seeds, robot, gait, budget = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
runs = {o: [json.load(open(f"{d}/{o}-{s}.json"))["live"] for s in range(1, seeds + 1)]
        for o in ("ga", "directed-ga")}
final = {o: statistics.median(r["best_speed_mps"] for r in rs) for o, rs in runs.items()}
common = 0.9 * min(final.values())
out = {"robot": robot, "gait": gait, "budget": int(budget), "seeds": seeds,
       "common_speed_mps": common}
for o, rs in runs.items():
    trials = []
    for r in rs:
        hit = [p["trial"] for p in r["best_speed_curve"] if p["best_speed_mps"] >= common]
        trials.append(hit[0] if hit else None)
    reached = [t for t in trials if t is not None]
    out[o] = {"final_best_speed_median_mps": final[o], "trials_to_common_speed": trials,
              "median_trials_to_common_speed": statistics.median(reached) if reached else None,
              "reached": len(reached), "falls": [r["falls"] for r in rs],
              "interventions": [r["human_interventions"] for r in rs],
              "trials": [r["trials"] for r in rs]}
a, b = out["ga"]["median_trials_to_common_speed"], out["directed-ga"]["median_trials_to_common_speed"]
out["ga_over_directed_ga"] = a / b if a and b else None
print(json.dumps(out, indent=2))
PY
