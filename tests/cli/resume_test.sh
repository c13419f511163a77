#!/usr/bin/env bash
# End-to-end checks of the run database: kill -9 and resume (bench/kill_resume.sh,
# a few trials), two learns writing one file at once, runs/show/export/replay/--init-from, and
# bad input (unknown run, a file that is not an evogait database, a newer schema, a read-only
# database): exit 2, one line, the file unchanged.
set -u
bin="$1"
here="$(cd "$(dirname "$0")" && pwd)"
fail=0
work=$(mktemp -d)
chmod 755 "$work"
trap 'rm -rf "$work"' EXIT
out="$work/out" err="$work/err"
source "$(dirname "$0")/check_lib.sh"
tiny=(--budget 24 --set episode.duration=1 --set episode.settle=0.2 --workers 1)

# Kill -9 at several moments, once inside a transaction, then resume: bit-identical.
check kill-resume 0 "$here/../../bench/kill_resume.sh" "$bin" 3 48
cat "$out"

# Two learns writing one database file at the same time both complete.
db="$work/two.db"
"$bin" learn "${tiny[@]}" --seed 1 --db "$db" --out "$work/a" --json >"$work/a.json" 2>/dev/null &
p1=$!
"$bin" learn "${tiny[@]}" --seed 2 --db "$db" --out "$work/b" --json >"$work/b.json" 2>/dev/null &
p2=$!
wait $p1; r1=$?
wait $p2; r2=$?
[ $r1 -eq 0 ] && [ $r2 -eq 0 ] || { echo "FAIL concurrent learns: exit $r1 and $r2"; fail=1; }
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'finished'")" = 2 ] ||
  { echo "FAIL concurrent learns: not both finished"; fail=1; }
[ "$(sqlite3 "$db" "SELECT count(*) FROM individuals")" = 50 ] ||
  { echo "FAIL concurrent learns: individuals missing"; fail=1; }
[ "$(sqlite3 "$db" "PRAGMA integrity_check")" = ok ] || { echo "FAIL concurrent integrity"; fail=1; }
grep -q '"run_id"' "$work/a.json" || { echo "FAIL learn --json lacks run_id"; fail=1; }
echo "ok   concurrent-learns"

# Looking at runs.
check runs 0 "$bin" runs --db "$db"
grep -q "quadruped-oscillator-cmaes" "$out" || { echo "FAIL runs lists no run"; fail=1; }
check runs-json 0 "$bin" runs --db "$db" --json
[ "$(grep -c '"status": "finished"' "$out")" = 2 ] || { echo "FAIL runs --json status"; fail=1; }
# Sorted, filtered, cut short.
check runs-sort 0 "$bin" runs --db "$db" --sort=-id --json
python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert [x["id"] for x in r] == [2, 1], r' "$out" ||
  { echo "FAIL runs --sort=-id"; fail=1; }
check runs-filter 0 "$bin" runs --db "$db" --filter seed=2 --json
python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert [x["seed"] for x in r] == [2], r' "$out" ||
  { echo "FAIL runs --filter seed=2"; fail=1; }
check runs-limit 0 "$bin" runs --db "$db" --sort=-best_fitness --limit 1 --json
python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert len(r) == 1, r' "$out" ||
  { echo "FAIL runs --limit 1"; fail=1; }
check runs-bad-sort 2 "$bin" runs --db "$db" --sort best_fitnes
says runs-bad-sort "--sort: no key 'best_fitnes'; did you mean 'best_fitness'?"
check runs-bad-filter 2 "$bin" runs --db "$db" --filter robot
says runs-bad-filter "--filter must be KEY=VALUE, got 'robot'"
check show 0 "$bin" show 1 --db "$db"
grep -q "stop reason: Budget" "$out" || { echo "FAIL show stop reason"; fail=1; }
check show-json 0 "$bin" show 2 --db "$db" --json
grep -q '"genome_vector"' "$out" || { echo "FAIL show --json best genome"; fail=1; }
check export-csv 0 "$bin" export 1 --db "$db" --format csv -o "$work/csv"
# Files already there are kept unless --force; csv is the default format.
check export-again 2 "$bin" export 1 --db "$db" -o "$work/csv"
says export-again "-o: '$work/csv/generations.csv' exists; --force overwrites it"
check export-force 0 "$bin" export 1 --db "$db" -o "$work/csv" --force
check export-old-spelling 0 "$bin" export 1 --db "$db" --output "$work/csv2"
[ -s "$work/csv2/individuals.csv" ] || { echo "FAIL export --output: no individuals.csv"; fail=1; }
# runs rm: nothing without --yes; then the run and its individuals, the other run untouched.
cp "$db" "$work/rm.db"
check runs-rm-no 2 "$bin" runs rm 2 --db "$work/rm.db"
says runs-rm-no "runs rm: removes run 2 ("
[ "$(sqlite3 "$work/rm.db" "SELECT count(*) FROM runs")" = 2 ] || { echo "FAIL runs rm without --yes removed"; fail=1; }
check runs-rm 0 "$bin" runs rm 2 --db "$work/rm.db" --yes
says runs-rm "removed run 2 ("
says runs-rm "and its 25 individuals"
[ "$(sqlite3 "$work/rm.db" "SELECT count(*) FROM runs")" = 1 ] &&
  [ "$(sqlite3 "$work/rm.db" "SELECT count(*) FROM individuals WHERE run_id = 2")" = 0 ] &&
  [ "$(sqlite3 "$work/rm.db" "SELECT count(*) FROM individuals WHERE run_id = 1")" = 25 ] ||
  { echo "FAIL runs rm"; fail=1; }
check runs-rm-gone 2 "$bin" runs rm 2 --db "$work/rm.db" --yes
says runs-rm-gone "run 2 is not in"
# runs tag, and --filter on it.
check runs-tag 0 "$bin" runs tag 1 baseline --db "$work/rm.db"
says runs-tag "run 1 tagged 'baseline'"
check runs-tag-filter 0 "$bin" runs --db "$work/rm.db" --filter tags=baseline --json
python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); assert [x["tags"] for x in r] == [["baseline"]], r' "$out" ||
  { echo "FAIL runs --filter tags=baseline"; fail=1; }
check runs-tag-bad 2 "$bin" runs tag 1 "a b" --db "$work/rm.db"
says runs-tag-bad 'TAG must be 1 to 64 characters without spaces or control characters, got "a b"'
[ "$(wc -l <"$work/csv/individuals.csv")" = 26 ] || { echo "FAIL export individuals.csv"; fail=1; }
[ -s "$work/csv/generations.csv" ] || { echo "FAIL export generations.csv"; fail=1; }
# Every row as wide as the header: per-foot and per-servo lists are columns of their own
# (metrics.servo_limit_share.0 ...), not comma-separated lists inside one field.
python3 - "$work/csv" <<'PY' || { echo "FAIL export csv rows"; fail=1; }
import csv, sys
for name in ("individuals.csv", "generations.csv"):
    rows = list(csv.reader(open(f"{sys.argv[1]}/{name}")))
    bad = [i for i, r in enumerate(rows) if len(r) != len(rows[0])]
    assert not bad, f"{name}: rows {bad[:5]} are not {len(rows[0])} wide"
head = next(csv.reader(open(f"{sys.argv[1]}/individuals.csv")))
for column in ("metrics.servo_limit_share.0", "metrics.servo_limit_share.11",
               "metrics.foot_contact_share.3", "genome.period_s"):
    assert column in head, column
row = next(csv.DictReader(open(f"{sys.argv[1]}/individuals.csv")))
assert 0 <= float(row["metrics.servo_limit_share.0"]) <= 1, row["metrics.servo_limit_share.0"]
PY
check export-json 0 "$bin" export 1 --db "$db" --format json -o "$work/run1.json"
grep -q '"individuals"' "$work/run1.json" || { echo "FAIL export json"; fail=1; }
check export-bad-format 2 "$bin" export 1 --db "$db" --format xls
says export-bad-format "--format must be csv or json, got 'xls'"
check replay 0 "$bin" replay 1 --db "$db"
grep -q "matches" "$out" || { echo "FAIL replay does not say it matches"; fail=1; }
check replay-rank 0 "$bin" replay 2 --db "$db" --rank 5 --json
grep -q '"match": true' "$out" || { echo "FAIL replay --rank"; fail=1; }
# What if: the same individual under other settings, no check. Robust with every range at 1
# is the recorded episode; a supply sagged to 60 % walks it differently.
neutral=(--fitness robust --set fitness.episodes=1 --set 'fitness.friction=[1,1]'
  --set 'fitness.mass=[1,1]' --set 'fitness.gain=[1,1]' --set 'fitness.latency=[0,0]')
check replay-what-if 0 "$bin" replay 1 --db "$db" "${neutral[@]}" --json
python3 - "$out" <<'PY' || { echo "FAIL replay what-if at unit settings"; fail=1; }
import json, sys
j = json.load(open(sys.argv[1]))
assert "match" not in j and j["fitness_name"] == "robust", j.keys()
assert j["fitness"] == j["recorded_fitness"], (j["fitness"], j["recorded_fitness"])
PY
check replay-sagged 0 "$bin" replay 1 --db "$db" "${neutral[@]}" --set 'fitness.torque=[0.6,0.6]' \
  --json
python3 - "$out" <<'PY' || { echo "FAIL replay what-if with a sagged supply"; fail=1; }
import json, sys
j = json.load(open(sys.argv[1]))
assert j["fitness"] != j["recorded_fitness"], j["fitness"]
assert j["metrics"]["peak_torque"] <= 0.6 * 0.196 + 1e-9, j["metrics"]["peak_torque"]
PY
check replay-bad-set 2 "$bin" replay 1 --db "$db" --fitness robust --set 'fitness.torque=[0,1]'
says replay-bad-set "robust: setting 'torque' must be [lo, hi] with 0 < lo <= hi, got [0, 1]"
# A recorded gait for the servos: the quadruped's 50 Hz PWM table (CSV, C header, side file).
check servo-export 0 "$bin" servo export 1 --db "$db" -o "$work/gait.csv" --json
for f in gait.csv gait.csv.h gait.csv.json; do
  [ -s "$work/$f" ] || { echo "FAIL servo-export: no $f"; fail=1; }
done
grep -q '"cycle_rows"' "$out" || { echo "FAIL servo-export: no JSON"; fail=1; }
rows=$(($(wc -l <"$work/gait.csv") - 1))
[ "$rows" = "$(python3 -c "import json; print(json.load(open('$work/gait.csv.json'))['rows'])")" ] ||
  { echo "FAIL servo-export: $rows rows, not the side file's"; fail=1; }
check servo-export-ssc32 0 "$bin" servo export 1 --db "$db" --to ssc32 --cycles 3 -o "$work/gait.ssc32"
grep -q $'^#0P[0-9]*#1P' "$work/gait.ssc32" || { echo "FAIL servo-export-ssc32 lines"; fail=1; }
# servo play --dry-run prints every row of the export (the quadruped's PWM through an SSC-32).
check servo-play-dry 0 "$bin" servo play 1 --db "$db" --dry-run --cycles 3
[ "$(wc -l <"$out")" -eq "$(tr -cd '\r' <"$work/gait.ssc32" | wc -c)" ] ||
  { echo "FAIL servo-play-dry: not one line per row of the export"; fail=1; }
# The whole path: servo play into servo emulate over a pseudo-terminal; every row arrives as a
# command and the quadruped walks on it without falling.
"$bin" servo emulate --robot quadruped --seconds 5 --json >"$work/emu.json" 2>"$work/emu.err" &
emu=$!
for _ in $(seq 1 100); do grep -q "listening on" "$work/emu.err" 2>/dev/null && break; sleep 0.1; done
port=$(sed -n 's/^servo emulate: listening on //p' "$work/emu.err")
check servo-play-emulate 0 "$bin" servo play 1 --db "$db" --port "$port" --cycles 3 --ramp 0.3 --json
cp "$out" "$work/play.json"
wait $emu || { echo "FAIL servo emulate: exit $?"; cat "$work/emu.err"; fail=1; }
python3 - "$work/emu.json" "$work/play.json" <<'PY' || { echo "FAIL servo-play-emulate: $(cat "$work/emu.json")"; fail=1; }
import json, sys
e, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
sys.exit(0 if e["commands"] == p["rows"] and e["bad"] == 0 and not e["fell"] else 1)
PY
# A run learned with a start-up ramp is exported with the same ramp.
"$bin" learn "${tiny[@]}" --set episode.ramp=0.4 --db "$work/ramp.db" --out "$work/ramp" \
  >/dev/null 2>&1
check servo-export-ramp 0 "$bin" servo export 1 --db "$work/ramp.db" -o "$work/ramp.csv" --json
python3 - "$out" <<'PY' || { echo "FAIL servo-export-ramp: not the run's 0.4 s ramp"; fail=1; }
import json, sys
r = json.load(open(sys.argv[1]))
sys.exit(0 if r["ramp_in_rows"] == round(0.4 / r["dt_s"]) else 1)
PY
check video-unwritable 2 "$bin" video 1 --db "$db" -o /sys/kernel/best.mp4
says video-unwritable "evogait: --out: cannot write '/sys/kernel/best.mp4': "
check replay-optimizer-set 2 "$bin" replay 1 --db "$db" --set optimizer.lambda=40
says replay-optimizer-set "replay --set: 'optimizer.lambda' does not apply: a replay scores a recorded individual again"
cp "$db" "$work/tampered.db"
first=$(sqlite3 "$db" "SELECT min(id) FROM individuals WHERE run_id = 1")
sqlite3 "$work/tampered.db" "UPDATE individuals SET fitness = fitness + 1 WHERE id = $first"
check replay-mismatch 1 "$bin" replay 1 --db "$work/tampered.db" --individual "$first"
says replay-mismatch "evogait: replay: individual $first of run 1 scores"
check resume-finished 0 "$bin" resume 1 --db "$db" --json
says resume-finished "run 1 already finished (Budget); nothing to resume"
check init-from 0 "$bin" learn --init-from 1 --db "$db" --fitness robust --budget 12 \
  --set episode.duration=1 --out "$work/c" --json
says init-from "starting from run 1's best"
best=$(sqlite3 "$db" "SELECT genome FROM individuals WHERE run_id = 1 ORDER BY fitness DESC, id LIMIT 1")
init=$(sqlite3 "$db" "SELECT json_extract(config, '$.initial_genome') FROM runs WHERE id = 3")
[ "$best" = "$init" ] || { echo "FAIL init-from genome: $init, want $best"; fail=1; }
[ "$(sqlite3 "$db" "SELECT fitness FROM runs WHERE id = 3")" = robust ] ||
  { echo "FAIL init-from keeps its own --fitness"; fail=1; }
mkdir -p "$work/nodb"
check no-db 0 env -C "$work/nodb" "$bin" learn "${tiny[@]}" --no-db --out "$work/d" --json
[ -e "$work/nodb/evogait.db" ] && { echo "FAIL --no-db created a database"; fail=1; }
grep -q '"run_id"' "$out" && { echo "FAIL --no-db printed a run_id"; fail=1; }
check no-db-and-db 2 "$bin" learn "${tiny[@]}" --no-db --db "$work/none.db" --out "$work/d2"
says no-db-and-db "--db excludes --no-db"
[ -e "$work/none.db" ] || [ -e "$work/d2" ] && { echo "FAIL refused learn left files"; fail=1; }

# SIGTERM (or Ctrl-C) ends a run at its last complete generation: "interrupted", exit 130,
# resumable.
"$bin" learn --budget 600 --set episode.duration=1 --workers 1 --db "$work/int.db" \
  --out "$work/i" >/dev/null 2>"$work/int.err" &
pid=$!
for _ in $(seq 1 100); do
  [ -s "$work/int.db" ] &&
    [ "$(sqlite3 "$work/int.db" "SELECT generations FROM runs" 2>/dev/null)" -ge 1 ] 2>/dev/null &&
    break
  sleep 0.1
done
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || { echo "FAIL interrupted learn: exit $rc, want 130"; cat "$work/int.err"; fail=1; }
[ "$(sqlite3 "$work/int.db" "SELECT status FROM runs")" = interrupted ] ||
  { echo "FAIL interrupted status"; fail=1; }
grep -qF "interrupted; continue with evogait resume 1" "$work/int.err" ||
  { echo "FAIL interrupted hint"; fail=1; }
echo "ok   interrupted"

# ... however long its episodes: 50-minute episodes end at the signal, nothing is written to
# --out, and the run is recorded as interrupted before its first generation.
timeout -s KILL 60 "$bin" learn --set episode.duration=3000 --set episode.stop_on_fall=false \
  --workers 2 --db "$work/long.db" --out "$work/long" >/dev/null 2>"$work/long.err" &
pid=$!
sleep 2
pkill -TERM -P $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || { echo "FAIL long episodes: exit $rc, want 130"; cat "$work/long.err"; fail=1; }
grep -qF "interrupted before its first generation was complete" "$work/long.err" ||
  { echo "FAIL long episodes: no line saying so"; cat "$work/long.err"; fail=1; }
[ -e "$work/long" ] && { echo "FAIL long episodes: --out written"; fail=1; }
[ "$(sqlite3 "$work/long.db" "SELECT status || ' ' || generations FROM runs")" = "interrupted 0" ] ||
  { echo "FAIL long episodes: not recorded as interrupted"; fail=1; }
echo "ok   interrupted-long-episodes"
for cmd in "replay 1" "video 1 -o $work/early.mp4" "learn --init-from 1 --out $work/early"; do
  # shellcheck disable=SC2086
  check "no-individuals-yet:${cmd%% *}" 2 "$bin" $cmd --db "$work/long.db"
  says "no-individuals-yet:${cmd%% *}" \
    "run 1 has no individuals yet (it stopped before its first generation was complete)"
done

# A run name with a newline and a terminal escape: kept as given, shown escaped, one row.
name=$'two\nlines\e[2J\\'
"$bin" learn "${tiny[@]}" --name "$name" --db "$work/names.db" --out "$work/n" >/dev/null 2>&1
check runs-escaped 0 "$bin" runs --db "$work/names.db"
[ "$(wc -l <"$out")" -eq 2 ] || { echo "FAIL runs-escaped: not one row"; cat "$out"; fail=1; }
grep -qF 'two\nlines\x1b[2J\\' "$out" || { echo "FAIL runs-escaped: name not escaped"; cat "$out"; fail=1; }
grep -q $'\e' "$out" && { echo "FAIL runs-escaped: an escape reached the terminal"; fail=1; }
[ "$(sqlite3 "$work/names.db" "SELECT name = CAST(x'74776f0a6c696e65731b5b324a5c' AS TEXT) FROM runs")" = 1 ] ||
  { echo "FAIL runs-escaped: the stored name changed"; fail=1; }

# Bad input: exit 2, one line, nothing changed.
check unknown-run 2 "$bin" show 99 --db "$db"
says unknown-run "evogait: run 99 is not in $db"
check unknown-run-resume 2 "$bin" resume 99 --db "$db"
check bad-run-id 2 "$bin" replay abc --db "$db"
says bad-run-id "run id must be a positive integer, got 'abc'"
check missing-db 2 "$bin" runs --db "$work/nothing.db"
says missing-db "no such run database"
[ -e "$work/nothing.db" ] && { echo "FAIL runs created a database"; fail=1; }
printf 'name,value\nnot,sqlite\n' >"$work/notes.csv"
cp "$work/notes.csv" "$work/notes.orig"
check not-evogait 2 "$bin" learn "${tiny[@]}" --db "$work/notes.csv" --out "$work/e"
says not-evogait "evogait: $work/notes.csv: not an evogait database"
cmp -s "$work/notes.csv" "$work/notes.orig" || { echo "FAIL not-evogait file changed"; fail=1; }
[ -e "$work/e" ] && { echo "FAIL bad database left an output folder"; fail=1; }
cp "$db" "$work/newer.db"
sqlite3 "$work/newer.db" "UPDATE meta SET value = '9' WHERE key = 'schema_version'"
sqlite3 "$work/newer.db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
sum=$(sha256sum <"$work/newer.db")
check newer-schema 2 "$bin" runs --db "$work/newer.db"
says newer-schema "schema version 9 is newer than this evogait's (1); use a newer evogait"
[ "$(sha256sum <"$work/newer.db")" = "$sum" ] || { echo "FAIL newer schema file changed"; fail=1; }
# A damaged database (truncated, page 1 zeroed, a table dropped, a record that is not JSON):
# every command that reads it says so in one line naming the file, exit 2, the file unchanged
# and nothing written.
cp "$db" "$work/base.db"
sqlite3 "$work/base.db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
damage() {  # damage NAME: $work/NAME.db, a copy of base.db damaged so
  cp "$work/base.db" "$work/$1.db"
  case "$1" in
    truncated) truncate -s $(($(stat -c %s "$work/base.db") / 2)) "$work/$1.db" ;;
    page1) dd if=/dev/zero of="$work/$1.db" bs=4096 count=1 conv=notrunc 2>/dev/null ;;
    no-table) sqlite3 "$work/$1.db" "DROP TABLE checkpoints" ;;
    bad-json) sqlite3 "$work/$1.db" "UPDATE runs SET config = 'not json{'" ;;
  esac
}
while IFS='|' read -r kind message; do
  damage "$kind"
  sum=$(sha256sum <"$work/$kind.db")
  for cmd in "show 1" "export 1 --format csv -o $work/d.csv" "replay 1" "report 1 -o $work/d.html" \
    "resume 1 --out $work/d-out"; do
    # shellcheck disable=SC2086
    check "damaged-$kind:${cmd%% *}" 2 "$bin" $cmd --db "$work/$kind.db"
    says "damaged-$kind:${cmd%% *}" "$message"
    [ "$(wc -l <"$err")" -eq 1 ] || { echo "FAIL damaged-$kind:${cmd%% *}: not one line"; fail=1; }
  done
  [ "$(sha256sum <"$work/$kind.db")" = "$sum" ] || { echo "FAIL damaged-$kind: file changed"; fail=1; }
  ls "$work"/d.* "$work/d-out" >/dev/null 2>&1 && { echo "FAIL damaged-$kind: wrote output"; fail=1; }
done <<CASES
truncated|$work/truncated.db: the run database is damaged (database disk image is malformed); check it with sqlite3 $work/truncated.db 'PRAGMA integrity_check'
page1|$work/page1.db: not an evogait database
no-table|$work/no-table.db: the run database lacks its table 'checkpoints' (damaged); check it with sqlite3 $work/no-table.db 'PRAGMA integrity_check'
bad-json|$work/bad-json.db: run 1's stored record does not read back ([json.exception.parse_error.101]
CASES
# A learn into a database with a table missing writes nothing (no new run).
sum=$(sha256sum <"$work/no-table.db")
check damaged-learn 2 "$bin" learn "${tiny[@]}" --db "$work/no-table.db" --out "$work/d-out"
[ "$(sha256sum <"$work/no-table.db")" = "$sum" ] || { echo "FAIL damaged-learn: file changed"; fail=1; }
# A read-only database (as root, through an unprivileged user: root may write anything).
cp "$db" "$work/ro.db"
sqlite3 "$work/ro.db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
chmod 444 "$work/ro.db"
as=()
if [ "$(id -u)" -eq 0 ]; then as=(setpriv --reuid=65534 --regid=65534 --clear-groups); fi
mkdir -p "$work/ro-out" && chmod 777 "$work/ro-out"
sum=$(sha256sum <"$work/ro.db")
check read-only 2 "${as[@]}" "$bin" learn "${tiny[@]}" --db "$work/ro.db" --out "$work/ro-out/x"
says read-only "ro.db: cannot write the run database (read-only)"
check read-only-resume 2 "${as[@]}" "$bin" resume 1 --db "$work/ro.db" --out "$work/ro-out/y"
[ "$(sha256sum <"$work/ro.db")" = "$sum" ] || { echo "FAIL read-only file changed"; fail=1; }
# A full disk (a 300 kB tmpfs, where mounting is allowed): exit 2 with one line, the database
# still whole and its last complete generation resumable, no half-written output folder.
mkdir -p "$work/full"
if mount -t tmpfs -o size=300k tmpfs "$work/full" 2>/dev/null; then
  check disk-full 2 "$bin" learn --budget 600 --set episode.duration=0.3 --workers 1 \
    --db "$work/full/e.db" --out "$work/full-out"
  says disk-full "e.db: disk full (database or disk is full); run 1 is recorded up to generation 1 (evogait resume 1 continues it)"
  [ -e "$work/full-out" ] && { echo "FAIL disk-full left an output folder"; fail=1; }
  [ "$(sqlite3 "$work/full/e.db" 'PRAGMA integrity_check')" = ok ] ||
    { echo "FAIL disk-full database not intact"; fail=1; }
  # The output folder on the full disk: the run, computed and recorded, is not lost: the line
  # says where it is, --json still prints; with --no-db the best individual goes to stdout.
  rm -f "$work/full/"*
  dd if=/dev/zero of="$work/full/fill" bs=1k count=296 2>/dev/null
  check out-full 1 "$bin" learn "${tiny[@]}" --db "$work/of.db" --out "$work/full/out" --json
  says out-full "best.json': No space left on device; the run is recorded as run 1 in $work/of.db"
  grep -q '"run_id": 1' "$out" || { echo "FAIL out-full: no JSON on stdout"; fail=1; }
  check out-full-no-db 1 "$bin" learn "${tiny[@]}" --no-db --out "$work/full/out2"
  says out-full-no-db "the run was not recorded (--no-db): its best individual is on standard output"
  grep -q '"genome_vector"' "$out" || { echo "FAIL out-full-no-db: no best on stdout"; fail=1; }
  umount "$work/full"
else
  echo "skip disk-full (cannot mount a tmpfs here)"
  skipped=1
fi
# ctest shows a run that skipped a part as skipped (SKIP_RETURN_CODE 77), not as passed.
[ "$fail" -eq 0 ] && [ "${skipped:-0}" -eq 1 ] && exit 77
exit $fail
