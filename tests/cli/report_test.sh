#!/usr/bin/env bash
# End-to-end checks of evogait report and evogait video on runs of the run database: RUN ids,
# ranges, --sweep with its table, video --rank K, unknown ids.
set -u
bin="$1"
fail=0
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out="$dir/out" err="$dir/err"
source "$(dirname "$0")/check_lib.sh"
expect_err() {  # expect_err NAME TEXT: stderr is exactly "evogait: TEXT"
  if [ "$(cat "$err")" != "evogait: $2" ]; then
    echo "FAIL $1 message: $(cat "$err")"; fail=1
  fi
}
# The data a report carries, as JSON (the <script id="evogait-data"> element).
report_data() {
  python3 - "$1" <<'PY'
import json, re, sys
html = open(sys.argv[1], encoding="utf-8").read()
m = re.search(r'<script type="application/json" id="evogait-data">(.*?)</script>', html, re.S)
print(m.group(1).replace("<\\/", "</"))
PY
}
tiny=(--budget 12 --set episode.duration=0.5 --workers 1)
db="$dir/t.db"

check learn-1 0 "$bin" learn "${tiny[@]}" --seed 1 --db "$db" --out "$dir/run1"
check learn-2 0 "$bin" learn "${tiny[@]}" --seed 2 --no-db --out "$dir/nodb"

# A report of a RUN id: the stored configuration, generation log and best individual.
check report-id 0 "$bin" report 1 --db "$db" -o "$dir/r1.html" --json
report_data "$dir/r1.html" >"$dir/r1.json"
python3 - "$dir/r1.json" "$db" <<'PY' || fail=1
import json, sqlite3, sys
d = json.load(open(sys.argv[1]))
db = sqlite3.connect(sys.argv[2])
assert len(d["runs"]) == 1 and d["sweep"] is None, d.keys()
r = d["runs"][0]
assert r["name"] == "quadruped-oscillator-cmaes #1", r["name"]  # name #id
gens = db.execute("SELECT count(*) FROM generations WHERE run_id = 1").fetchone()[0]
assert len(r["log"]["best"]) == gens > 0, (len(r["log"]["best"]), gens)
best = db.execute("SELECT max(fitness) FROM individuals WHERE run_id = 1").fetchone()[0]
assert abs(r["best"]["fitness"] - best) < 1e-12, (r["best"]["fitness"], best)
assert r["summary"]["evaluations"] == 13 and r["summary"]["run_id"] == 1, r["summary"]
assert r["config"]["resolved"]["gait"], r["config"]
assert len(r["replay"]["poses"]) > 0 and len(r["replay"]["geoms"]) > 0
PY
# The same run from its output folder (learn's run.json) and from the database: same best.
check report-mixed 0 "$bin" report "$dir/run1" 1 "$dir/nodb" --db "$db" -o "$dir/r2.html" --json
grep -q '"runs": 3' "$out" || { echo "FAIL report-mixed: $(cat "$out")"; fail=1; }
report_data "$dir/r2.html" >"$dir/r2.json"
python3 - "$dir/r2.json" <<'PY' || fail=1
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
# name #id, from its folder as from the database (the second time "(2)"); a --no-db run has no
# id: its folder tells it apart.
names = [r["name"] for r in runs]
assert names[:2] == ["quadruped-oscillator-cmaes #1", "quadruped-oscillator-cmaes #1 (2)"], names
assert names[2].startswith("quadruped-oscillator-cmaes (") and names[2].endswith("/nodb)"), names
assert runs[0]["best"]["fitness"] == runs[1]["best"]["fitness"], (runs[0]["best"], runs[1]["best"])
assert runs[0]["parameters"] == runs[1]["parameters"]
PY
check report-range 0 "$bin" report 1-1 --db "$db" -o "$dir/r3.html" --json
grep -q '"runs": 1' "$out" || { echo "FAIL report-range: $(cat "$out")"; fail=1; }

# Bad RUN arguments: one line, exit 2, nothing written.
check report-unknown-id 2 "$bin" report 9 --db "$db" -o "$dir/x.html"
expect_err report-unknown-id "run 9 is not in $db"
check report-bad-range 2 "$bin" report 3-1 --db "$db" -o "$dir/x.html"
expect_err report-bad-range "run range must be FIRST-LAST with 1 <= FIRST <= LAST, got '3-1'"
check report-not-run 2 "$bin" report "$dir/nope" --db "$db" -o "$dir/x.html"
expect_err report-not-run "'$dir/nope' is neither a run id (7, 3-8) nor an output folder of evogait learn"
check report-no-db 2 "$bin" report 1 --db "$dir/none.db" -o "$dir/x.html"
check report-nothing 2 "$bin" report --db "$db" -o "$dir/x.html"
expect_err report-nothing "report: give run ids, output folders of learn or --sweep ID"
[ -e "$dir/x.html" ] && { echo "FAIL a refused report left x.html behind"; fail=1; }
[ -e "$dir/none.db" ] && { echo "FAIL report created $dir/none.db"; fail=1; }

# --sweep: every run of the sweep and its seed 002 table.
sdb="$dir/s.db"
check sweep 0 "$bin" sweep --grid sigma0=0.05,0.3 --repeats 1 --name tiny --db "$sdb" "${tiny[@]}"
check report-sweep 0 "$bin" report --sweep 1 --db "$sdb" -o "$dir/s.html" --json
grep -q '"runs": 2' "$out" || { echo "FAIL report-sweep runs: $(cat "$out")"; fail=1; }
"$bin" table --sweep 1 --db "$sdb" --style seed002 --format csv >"$dir/table.csv"
report_data "$dir/s.html" >"$dir/s.json"
python3 - "$dir/s.json" "$dir/table.csv" <<'PY' || fail=1
import csv, json, sys
d = json.load(open(sys.argv[1]))
s = d["sweep"]
assert s["title"] == "sweep 1 (tiny)", s["title"]
assert s["columns"] == ["run", "seed", "σ0", "λ", "μ", "Best f", "# Individuals",
                        "# Individuals for f ≥ 2"], s["columns"]
table = list(csv.DictReader(open(sys.argv[2])))
assert len(s["rows"]) == len(table) == 2, s["rows"]
for row, t in zip(s["rows"], table):
    assert row[0] == int(t["run_id"]) and row[2] == ("%.2f" % float(t["sigma0"])), (row, t)
    assert row[5].lstrip("*") == "%.3f" % float(t["best_f"]) and row[6] == int(t["individuals"])
assert [r["name"] for r in d["runs"]] == ["tiny sigma0=0.05 seed=1 #1",
                                     "tiny sigma0=0.3 seed=1 #2"], \
    [r["name"] for r in d["runs"]]
PY
check report-bad-sweep 2 "$bin" report --sweep 5 --db "$sdb" -o "$dir/x.html"

# video of a RUN id, --rank K (the video needs ffmpeg and EGL: tests/report/video_test.mjs).
if command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1; then
  check video-rank2 0 "$bin" video 1 --rank 2 --db "$db" --seconds 0.4 --size 160x120 \
    -o "$dir/r2.mp4" --json
  cp "$out" "$dir/video.json"
  second=$(sqlite3 "$db" "SELECT fitness FROM individuals WHERE run_id = 1 ORDER BY fitness DESC, id LIMIT 1 OFFSET 1" 2>/dev/null ||
    python3 -c "import sqlite3,sys;print(sqlite3.connect(sys.argv[1]).execute('SELECT fitness FROM individuals WHERE run_id = 1 ORDER BY fitness DESC, id LIMIT 1 OFFSET 1').fetchone()[0])" "$db")
  python3 - "$dir/video.json" "$second" <<'PY' || fail=1
import json, sys
v = json.load(open(sys.argv[1]))
assert v["rank"] == 2 and v["frames"] == 10 and v["width"] == 160, v
assert abs(v["fitness"] - float(sys.argv[2])) < 1e-9, (v["fitness"], sys.argv[2])
PY
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of csv=p=0 "$dir/r2.mp4")
  [ "$frames" = 10 ] || { echo "FAIL video-rank2: $frames frames, want 10"; fail=1; }
  check video-rank-too-big 2 "$bin" video 1 --rank 99 --db "$db" -o "$dir/y.mp4"
  expect_err video-rank-too-big "--rank must be in [1, 13] (run 1 has 13 individuals), got 99"
  check video-unknown-id 2 "$bin" video 9 --db "$db" -o "$dir/y.mp4"
  expect_err video-unknown-id "run 9 is not in $db"
  check video-rank-folder 2 "$bin" video "$dir/run1" --rank 2 -o "$dir/y.mp4"
  expect_err video-rank-folder "--rank 2: '$dir/run1' is an output folder, which keeps only the best individual (give a run id)"
  check video-rank-zero 2 "$bin" video 1 --rank 0 --db "$db" -o "$dir/y.mp4"
  expect_err video-rank-zero "--rank must be >= 1, got 0"
  ls "$dir"/y.mp4* >/dev/null 2>&1 && { echo "FAIL a refused video left y.mp4 behind"; fail=1; }
else
  echo "skip video checks: ffmpeg/ffprobe not on PATH"
  skipped=1
fi
# ctest shows a run that skipped a part as skipped (SKIP_RETURN_CODE 77), not as passed.
[ "$fail" -eq 0 ] && [ "${skipped:-0}" -eq 1 ] && exit 77
exit $fail
