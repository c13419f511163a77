#!/usr/bin/env bash
# Hostile input, table-driven: every case is a command, the exit status it must give, and a
# fragment of the one line it must print on stderr; and after it the work folder (databases,
# output folders, models, settings) is exactly as before: the same files, byte for byte.
#   hostile_test.sh EVOGAIT_BINARY
set -u
bin="$1"
here="$(cd "$(dirname "$0")" && pwd)"
fail=0
work=$(mktemp -d)
chmod 755 "$work"
trap 'rm -rf "$work"' EXIT
cd "$work"
tiny=(--budget 24 --set episode.duration=0.5 --set episode.settle=0.2 --workers 1)

# What the cases read: a database with a finished run (1) and one stopped before its first
# generation (2), damaged copies, models and settings files that are wrong in one way each.
"$bin" learn "${tiny[@]}" --db run.db --out out >/dev/null 2>&1 || { echo "FAIL setup learn"; exit 1; }
"$bin" learn --set episode.duration=3000 --set episode.stop_on_fall=false --workers 1 \
  --db run.db --out early >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do [ "$(sqlite3 run.db "SELECT count(*) FROM runs" 2>/dev/null)" = 2 ] && break; sleep 0.1; done
sleep 0.3
kill -TERM $pid
wait $pid
sqlite3 run.db "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
cp run.db truncated.db && truncate -s $(($(stat -c %s run.db) / 2)) truncated.db
cp run.db zeroed.db && dd if=/dev/zero of=zeroed.db bs=4096 count=1 conv=notrunc 2>/dev/null
cp run.db no-table.db && sqlite3 no-table.db "DROP TABLE checkpoints"
cp run.db bad-json.db && sqlite3 bad-json.db "UPDATE runs SET config = 'not json{'"
cp run.db newer.db && sqlite3 newer.db "UPDATE meta SET value = '9' WHERE key = 'schema_version'"
printf 'name,value\nnot,sqlite\n' >notes.csv
m="$here/../robots/models/menagerie_style_quadruped.xml"
sed 's|autolimits="true"/>|autolimits="true"/><option timestep="0"/>|' "$m" >timestep0.xml
sed 's|range="-2.7 -0.9"|range="-0.9 -2.7"|' "$m" >inverted.xml
sed 's|mass="5"|mass="-5"|' "$m" >negative-mass.xml
sed 's|</worldbody>|<body name="x"></worldbody>|' "$m" >broken.xml
head -c 1500 "$m" >truncated.xml
: >empty.xml
head -c 3000 "$bin" >binary.xml
sed 's|<worldbody>|<asset><mesh name="m" file="nope.stl"/></asset><worldbody><geom type="mesh" mesh="m"/>|' \
  "$m" >no-mesh.xml
cp /etc/passwd passwd.xml
printf '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint><joint name="k" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>\n' >two-parents.urdf
printf '[learn]\nbudget = "many"\n' >bad-value.toml
printf '[learn]\nbudgett = 10\n' >typo.toml
printf '[learn\nbudget = 10\n' >bad-syntax.toml
mkdir -p robot && cp "$here/../../robots/quadruped/model.xml" robot/ &&
  sed 's|^name = |nmae = |' "$here/../../robots/quadruped/robot.toml" >robot/robot.toml
touch afile
mkdir -p keep && echo kept >keep/notes.txt

snapshot() { find . -type f -print0 | sort -z | xargs -0 sha256sum; }
before=$(snapshot)

while IFS='|' read -r want fragment cmd; do
  [ -z "$want" ] && continue
  case "$want" in \#*) continue ;; esac
  eval "args=($cmd)"
  "$bin" "${args[@]}" >stdout.$$ 2>stderr.$$
  got=$?
  lines=$(wc -l <stderr.$$)
  if [ "$got" -ne "$want" ]; then
    echo "FAIL [$cmd]: exit $got, want $want"; cat stderr.$$; fail=1
  elif [ "$want" -eq 2 ] && [ "$lines" -ne 1 ]; then
    echo "FAIL [$cmd]: $lines lines on stderr, want one"; cat stderr.$$; fail=1
  elif ! grep -qF -- "$fragment" stderr.$$; then
    echo "FAIL [$cmd]: stderr lacks '$fragment'"; cat stderr.$$; fail=1
  else
    echo "ok   [$cmd]"
  fi
  rm -f stdout.$$ stderr.$$
  now=$(snapshot)
  if [ "$now" != "$before" ]; then
    echo "FAIL [$cmd]: the work folder changed:"; diff <(echo "$before") <(echo "$now") | head; fail=1
    before="$now"
  fi
done <<'CASES'
# Numbers that would run away
2|--workers must be <= |learn --workers 10000 --db run.db --out new
2|optimizer.lambda = 100000000 is more than the budget of 1800 evaluations|learn --set optimizer.lambda=100000000 --db run.db --out new
2|shorter than the model's physics step|learn --set episode.control_dt=1e-9 --db run.db --out new
2|is longer than the episode|learn --set episode.control_dt=100 --db run.db --out new
2|is over episode.max_duration = 3600 s|learn --set episode.duration=1e12 --db run.db --out new
2|robot 'aibo' has no servo command step|learn --robot aibo --set episode.quantize=true --db run.db --out new
2|episode.updates must be "parallel" or "sequential"|learn --set episode.updates=staggered --db run.db --out new
2|--seconds must be in (0, 3600] (an hour), got 1000000000|video 1 --seconds 1e9 --db run.db -o new.mp4
2|got '99999999999999999999'|learn --budget 99999999999999999999 --db run.db --out new
2|--seed: must be a non-negative integer, got '-1'|learn --seed -1 --db run.db --out new
2|must be an integer up to 9223372036854775807, got 9223372036854775808|learn --set optimizer.lambda=9223372036854775808 --db run.db --out new
2|--time-limit must be a number of seconds >= 0 (0: none), got nan|learn --time-limit nan --db run.db --out new
2|--time-limit must be a number of seconds >= 0 (0: none), got -1|learn --time-limit -1 --db run.db --out new
2|--target must be a finite fitness, got nan|table 1 --style seed002 --target nan --db run.db
2|timestep0.xml: <option timestep="0"> must be > 0|learn --model timestep0.xml --db run.db --out new
2|argument 3 ('episode.duration=1....') is not UTF-8 text (byte 0xb0 at position 20)|learn --set $'episode.duration=1.\xb01' --db run.db --out new
# Checked before the work
2|--out: cannot write into '/sys/kernel'|learn --out /sys/kernel --db run.db
2|--out: cannot create the folder|learn --out afile/new --db run.db
2|--config: '.' is not a settings file|learn --config . --db run.db --out new
2|--config: '/' is not a settings file|learn --config / --db run.db --out new
2|--db: must name a file, got ''|learn --db '' --out new
2|--robot excludes --model|learn --robot brat --model inverted.xml --db run.db --out new
2|replay --set: 'optimizer.lambda' does not apply|replay 1 --set optimizer.lambda=4 --db run.db
2|--out: cannot write '/sys/kernel/best.mp4': |video 1 --db run.db -o /sys/kernel/best.mp4
# One line, the right status
2|truncated.db: the run database is damaged (database disk image is malformed); check it with sqlite3 truncated.db 'PRAGMA integrity_check'|show 1 --db truncated.db
2|truncated.db: the run database is damaged|resume 1 --db truncated.db --out new
2|zeroed.db: not an evogait database|report 1 --db zeroed.db -o new.html
2|no-table.db: the run database lacks its table 'checkpoints'|learn --db no-table.db --out new
2|no-table.db: the run database lacks its table 'checkpoints'|export 1 --db no-table.db --format csv -o new
2|bad-json.db: run 1's stored record does not read back|replay 1 --db bad-json.db
2|bad-json.db: run 1's stored record does not read back|resume 1 --db bad-json.db --out new
2|inverted.xml: MuJoCo: Error: range[0] should be smaller than range[1] in joint 'FR_calf_joint'|learn --model inverted.xml --db run.db --out new
2|negative-mass.xml: MuJoCo: Error: mass and inertia of moving bodies must be larger than mjMINVAL|learn --model negative-mass.xml --db run.db --out new
2|broken.xml: MuJoCo: XML parse error|robot check --model broken.xml
2|truncated.xml: MuJoCo: XML parse error|robot check --model truncated.xml
2|empty.xml: MuJoCo: XML parse error 13|robot check --model empty.xml
2|binary.xml: MuJoCo: XML parse error|robot check --model binary.xml
2|no-mesh.xml: MuJoCo: Error: could not open STL file 'nope.stl'|learn --model no-mesh.xml --db run.db --out new
2|passwd.xml: MuJoCo: XML parse error|stand --model passwd.xml
2|run 2 has no individuals yet (it stopped before its first generation was complete)|replay 2 --db run.db
2|run 2 has no individuals yet|video 2 --db run.db -o new.mp4
2|run 2 has no individuals yet|learn --init-from 2 --db run.db --out new
2|unknown command 'frobnicate'; the commands: learn,|frobnicate
2|unknown command 'bench frob'; the commands: optimizers, throughput, getup|bench frob
2|unknown command 'lern'; did you mean 'learn'?|lern
2|learn: unknown option '--bugdet'; did you mean '--budget'?|learn --bugdet 10
2|unknown robot 'quadrupd' (built-in: aibo, brat, darwin, quadruped); did you mean 'quadruped'?|learn --robot quadrupd --db run.db --out new
2|unknown robot 'quadrupd' (built-in: aibo, brat, darwin, quadruped); did you mean 'quadruped'?|evaluate --stdio --robot quadrupd
2|evaluate: give --stdio (JSON lines on standard input and output, docs/protocol.md)|evaluate --robot brat
2|fitness.latency: 100 s of latency is longer than the episode (episode.duration = 5 s)|learn --fitness robust --set fitness.latency=[0,100] --db run.db --out new
2|robust: setting 'mass' must be [lo, hi] with 0 < lo <= hi, got [0, 1]|learn --fitness robust --set fitness.mass=[0,1] --db run.db --out new
2|--set: unknown key 'episode.ramps'|evaluate --stdio --set episode.ramps=1
2|robot 'quadruped' drives its servos with pwm ([hardware]), which cannot take --to dynamixel2|servo export 1 --db run.db --to dynamixel2 -o new.bin
2|--rate must be in (0, 1000] Hz, got 0|servo export 1 --db run.db --rate 0 -o new.csv
2|--out: cannot write '/sys/kernel/gait.csv': |servo export 1 --db run.db -o /sys/kernel/gait.csv
2|run 2 has no individuals yet|servo export 2 --db run.db -o new.csv
2|--cycles: must be an integer, got '1.5'|servo export 1 --db run.db --cycles 1.5
2|--port /dev/null: not a serial port (|servo play 1 --db run.db --port /dev/null
2|servo play: give --port DEV or --dry-run|servo play 1 --db run.db
2|--port /nonexistent/tty: cannot open it: No such file or directory|servo play 1 --db run.db --port /nonexistent/tty
2|--baud 12345: not a rate of the serial driver|servo play 1 --db run.db --port /dev/null --baud 12345
2|bench hardware: robot 'aibo' has [hardware] protocol angles: no serial servo line|bench hardware --robot aibo --budget 1
2|--robot: the robot is --run's; give one or the other|bench hardware --run 1 --db run.db --robot brat
2|--seconds must be in [0, 3600], got -1|bench hardware --run 1 --db run.db --seconds -1
2|--worlds must be in [20, 10000], got 5|bench robustness --worlds 5
2|--max-ranks must be >= 2, got 1|bench mpi --max-ranks 1
2|--batch must be >= 1, got 0|bench mpi --batch 0
2|--mpi-no-work-on-root needs --mpi|learn --mpi-no-work-on-root --db run.db --out new
2|--friction must be LO,HI (two numbers), got 1 value(s)|bench robustness --friction 1
2|--nominal-run and --robust-run go together|bench robustness --nominal-run 1 --db run.db
2|--record records the runs the bench learns: not with --robust-run|bench robustness --record --nominal-run 1 --robust-run 1 --db run.db
2|--method must be key=value settings separated by spaces (and refine=N), or none, got 'fitness.race'|bench robustness --method fitness.race
2|robust: setting 'race' must be below episodes (3), got 5|bench robustness --method fitness.race=5
2|run 2 has no individuals yet|bench hardware --run 2 --db run.db
2|--baud: must be an integer, got '1e5'|servo play 1 --db run.db --dry-run --baud 1e5
2|servo emulate: robot 'brat' (ssc32) cannot be driven with dynamixel2|servo emulate --robot brat --to dynamixel2
2|--seconds must be in (0, 3600] (an hour), got 0|servo emulate --robot brat --seconds 0
# Right before: kept so
2|run id must be a positive integer, got 'abc'|replay abc --db run.db
2|run 99 is not in run.db|show 99 --db run.db
2|notes.csv: not an evogait database|learn --db notes.csv --out new
2|newer.db: schema version 9 is newer than this evogait's (1); use a newer evogait|runs --db newer.db
2|no such run database|runs --db nothing.db
2|bad-value.toml: learn.budget must be|learn --config bad-value.toml --db run.db --out new
2|typo.toml: unknown key 'learn.budgett'; valid: budget,|learn --config typo.toml --db run.db --out new
2|bad-syntax.toml:|learn --config bad-syntax.toml --db run.db --out new
2|robot.toml:|learn --robot robot --db run.db --out new
2|two-parents.urdf|robot check --model two-parents.urdf
2|'x7' is neither a run id (7, 3-8) nor an output folder of evogait learn|report x7 --db run.db -o new.html
CASES

# A read-only database (as root, through an unprivileged user: root may write anything).
if [ "$(id -u)" -eq 0 ]; then
  chmod 444 run.db && chmod 777 "$work"
  setpriv --reuid=65534 --regid=65534 --clear-groups "$bin" learn "${tiny[@]}" --db run.db \
    --out new >/dev/null 2>stderr.$$
  rc=$?
  [ $rc -eq 2 ] && grep -qF "run.db: cannot write the run database (read-only)" stderr.$$ &&
    [ "$(wc -l <stderr.$$)" -eq 1 ] || { echo "FAIL read-only: exit $rc"; cat stderr.$$; fail=1; }
  rm -f stderr.$$
  chmod 644 run.db && chmod 755 "$work"
  [ "$(snapshot)" = "$before" ] || { echo "FAIL read-only: the work folder changed"; fail=1; }
fi
exit $fail
