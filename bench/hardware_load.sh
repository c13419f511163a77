#!/usr/bin/env bash
# Command timing under load: `evogait bench hardware` on a recorded gait for 60 s of walking
# while a 2-worker `evogait learn` runs on the same machine, three times; one JSON object per
# line on stdout. docs/results.md, section "The way to the servos".
#   bench/hardware_load.sh EVOGAIT_BINARY DB RUN [REPEATS]
set -eu
bin="$1" db="$2" run="$3" repeats="${4:-3}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for k in $(seq 1 "$repeats"); do
  "$bin" learn --robot quadruped --workers 2 --budget 1000000 --no-db --out "$out/learn-$k" \
    >"$out/learn-$k.log" 2>&1 &
  pid=$!
  sleep 3  # the learn run's workers busy before the first command
  "$bin" bench hardware --run "$run" --db "$db" --seconds 60 --json 2>/dev/null |
    python3 -c 'import json, sys; print(json.dumps(json.load(sys.stdin)))'
  kill -INT "$pid"
  wait "$pid" || true
done
