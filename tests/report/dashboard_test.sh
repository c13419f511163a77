#!/usr/bin/env bash
# `evogait dashboard` end to end: a run learns into a database from another process while the
# dashboard serves it (the browser check in dashboard_browser_test.mjs); bad input; no path
# outside the database served.
#   dashboard_test.sh EVOGAIT_BINARY NODE ARTIFACT_DIR
set -euo pipefail
bin="$1" node="$2" art="$3"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$art" && mkdir -p "$art"
db="$art/runs.db"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
fail() { echo "FAIL $*"; exit 1; }

# No database: one line naming it, exit 2.
set +e
msg=$("$bin" dashboard --db "$art/none.db" 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] && [ "$msg" = "evogait: $art/none.db: no such run database (evogait learn records runs into it)" ] \
  || fail "missing database: rc $rc, '$msg'"
echo "ok   missing database: $msg"

# A run that learns for a while (long episodes, one worker), recorded generation by generation.
"$bin" learn --budget 2000 --workers 1 --seed 1 --set episode.duration=4 --db "$db" \
  --out "$art/out" >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 1 300); do
  [ -s "$db" ] && "$bin" runs --db "$db" --json 2>/dev/null | grep -q '"generations": [1-9]' && break
  sleep 0.1
done
"$bin" dashboard --db "$db" --port 0 >"$art/url" 2>"$art/dashboard.err" &
pids+=($!)
for _ in $(seq 1 100); do [ -s "$art/url" ] && break; sleep 0.1; done
url=$(head -1 "$art/url")
[[ "$url" =~ ^http://127\.0\.0\.1:[0-9]+/$ ]] || fail "no URL printed: '$url'"
echo "ok   listening at $url"

# Nothing but the database's pages: traversal spelled several ways finds no file.
echo "a secret" > "$art/secret.txt"
for path in "../secret.txt" "runs/../../secret.txt" "%2e%2e/secret.txt" "runs.db" \
            "api/runs/1/..%2f..%2fsecret.txt" "../../../../etc/passwd"; do
  body=$(curl -s --path-as-is -w ' %{http_code}' "$url$path")
  case "$body" in
    *secret*|*root:*|*"SQLite format"*) fail "$path served a file: $body" ;;
    *" 404"|*" 400") echo "ok   $path: ${body##* }" ;;
    *) fail "$path: $body" ;;
  esac
done
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST "${url}api/runs")
[ "$code" = 405 ] || fail "POST answered $code"
echo "ok   POST refused (405)"

"$node" "$here/dashboard_browser_test.mjs" "$url" "$art/dashboard.png"

# --host beyond loopback warns; a bad port is one line, exit 2.
set +e
msg=$("$bin" dashboard --db "$db" --port 70000 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 2 ] && [ "$msg" = "evogait: --port must be 0 (any free port) to 65535, got 70000" ] \
  || fail "bad port: rc $rc, '$msg'"
echo "ok   bad port: $msg"
"$bin" dashboard --db "$db" --host 0.0.0.0 --port 0 >/dev/null 2>"$art/wide.err" &
wide=$!
pids+=($wide)
for _ in $(seq 1 50); do grep -q "dashboard of" "$art/wide.err" 2>/dev/null && break; sleep 0.1; done
kill -INT $wide
wait $wide || fail "dashboard did not stop cleanly on Ctrl-C"
grep -q "^warning: --host 0.0.0.0 serves the dashboard to every machine" "$art/wide.err" \
  || fail "no warning for --host 0.0.0.0: $(cat "$art/wide.err")"
echo "ok   --host 0.0.0.0 warns, Ctrl-C stops it with status 0"
