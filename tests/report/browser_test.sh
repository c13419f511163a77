#!/usr/bin/env bash
# A report of two tiny runs (so curves are compared), opened in headless chromium.
#   browser_test.sh EVOGAIT_BINARY NODE ARTIFACT_DIR
set -euo pipefail
bin="$1" node="$2" art="$3"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$art" && mkdir -p "$art"
"$bin" learn --no-db --budget 24 --workers 1 --seed 1 --set episode.duration=1 --out "$art/seed1" 2>/dev/null
"$bin" learn --no-db --budget 24 --workers 1 --seed 2 --set episode.duration=1 --out "$art/seed2" 2>/dev/null
[ -s "$art/seed1/report.html" ] || { echo "FAIL learn did not write report.html"; exit 1; }
"$bin" report "$art/seed1" "$art/seed2" -o "$art/report.html"
"$node" "$here/browser_test.mjs" "$art/seed1/report.html" "$art/one-run.png"
"$node" "$here/browser_test.mjs" "$art/report.html" "$art/two-runs.png"
# The 3-D replay's sky, floor, shadow, overlay and camera.
"$node" "$here/replay_test.mjs" "$art/seed1/report.html" "$art/replay.png"
# A run stopped before its first generation was complete: its report shows it as far as it got.
"$bin" learn --set episode.duration=3000 --workers 1 --db "$art/early.db" --out "$art/early" \
  >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do [ -s "$art/early.db" ] && break; sleep 0.1; done
sleep 0.5
kill -TERM $pid
wait $pid || true
"$bin" report 1 --db "$art/early.db" -o "$art/early.html" 2>/dev/null
"$node" "$here/browser_test.mjs" "$art/early.html" "$art/early.png" --no-individual
