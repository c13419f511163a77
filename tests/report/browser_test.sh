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
