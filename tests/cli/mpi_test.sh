#!/usr/bin/env bash
# End-to-end checks of --mpi under OpenMPI's mpirun (oversubscribed: more ranks than cores):
# the same individuals, bit for bit, as threads for every layout of ranks and threads; learn
# --json is one object; a rank that hangs is named and the job aborted, a rank that dies takes
# the job down, and in both cases resume continues bit-identically; a sweep spreads its runs
# over the ranks; bad input (no launcher, bad arguments, an unwritable database, ranks that see
# different mesh files) is one line and exit status 2.
# usage: tests/cli/mpi_test.sh EVOGAIT_BINARY
set -u
bin="$1"
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out="$work/out" err="$work/err"
source "$(dirname "$0")/check_lib.sh"
# As root, OpenMPI refuses to start without these (see docs/cluster.md).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Unbound, as ranks of several threads must be (docs/cluster.md).
mpirun=(mpirun --oversubscribe --bind-to none --quiet)
tiny=(--budget 36 --set episode.duration=1 --set episode.settle=0.2 --seed 3)
strip() { grep -v -e '"wall_s"' -e '"run_id"' "$1"; }
# same DB_A DB_B: every individual of run 1 of A equals run 1's of B (genome, fitness, metrics).
same() {
  local n m
  n=$(sqlite3 "$1" "SELECT count(*) FROM individuals")
  m=$(sqlite3 "$1" "ATTACH '$2' AS r; SELECT count(*) FROM individuals a JOIN r.individuals b
    ON a.generation = b.generation AND a.idx = b.idx WHERE a.genome = b.genome AND
    a.fitness = b.fitness AND a.metrics = b.metrics AND a.normalized = b.normalized")
  [ "$n" -gt 0 ] && [ "$n" = "$m" ] &&
    [ "$n" = "$(sqlite3 "$2" "SELECT count(*) FROM individuals")" ]
}

# The reference: one process, two threads.
"$bin" learn "${tiny[@]}" --workers 2 --db "$work/ref.db" --out "$work/ref" --json \
  >"$work/ref.json" 2>/dev/null || { echo "FAIL reference run"; exit 1; }

# Every layout gives the same run.
layout() {  # layout NAME NP MORE-ARGS...
  local name="$1" np="$2"; shift 2
  check "layout-$name" 0 "${mpirun[@]}" -np "$np" "$bin" learn "${tiny[@]}" --mpi "$@" \
    --db "$work/$name.db" --out "$work/$name" --json
  python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$out" ||
    { echo "FAIL layout-$name: standard output is not one JSON object"; fail=1; }
  cp "$out" "$work/$name.json"
  same "$work/ref.db" "$work/$name.db" ||
    { echo "FAIL layout-$name: individuals differ from threads"; fail=1; }
  diff <(strip "$work/ref.json") <(strip "$work/$name.json") >/dev/null ||
    { echo "FAIL layout-$name: the summary differs from threads"; fail=1; }
}
layout 1x2 1 --workers 2
layout 2x1 2 --workers 1
layout 3x1 3 --workers 1
layout 2x2-root-idle 2 --workers 2 --mpi-no-work-on-root
grep -q "mpi: 3 ranks x 1 threads" "$work/3x1.json" 2>/dev/null && {
  echo "FAIL the mpi line went to standard output"; fail=1; }

# A longer run for the faults: killed part-way, then resumed.
long=(--budget 360 --set episode.duration=2 --set episode.settle=0.2 --seed 5 --workers 1)
"$bin" learn "${long[@]}" --db "$work/long-ref.db" --out "$work/long-ref" --json \
  >"$work/long-ref.json" 2>/dev/null || { echo "FAIL long reference run"; exit 1; }
# wait_generations DB N: until the run has N generations recorded (at most 60 s).
wait_generations() {
  for _ in $(seq 1 600); do
    local g
    g=$(sqlite3 "$1" "SELECT count(*) FROM generations" 2>/dev/null || echo 0)
    [ "${g:-0}" -ge "$2" ] && return 0
    sleep 0.1
  done
  return 1
}
# rank_pid N DB: the process of rank N of the job writing $work/DB.db.
rank_pid() {
  for p in $(pgrep -f "evogait [a-z]* .*--db $work/$2.db"); do
    [ "$(tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -x "OMPI_COMM_WORLD_RANK=$1")" ] &&
      { echo "$p"; return; }
  done
}

# A rank that hangs (stopped by SIGSTOP): rank 0 names it and aborts the job.
"${mpirun[@]}" -np 2 "$bin" learn "${long[@]}" --mpi --mpi-timeout 2 --db "$work/hang.db" \
  --out "$work/hang" >"$work/hang.out" 2>"$work/hang.err" &
job=$!
if wait_generations "$work/hang.db" 2; then
  kill -STOP "$(rank_pid 1 hang)"
fi
wait $job
rc=$?
[ $rc -ne 0 ] || { echo "FAIL hang: the job exited 0"; fail=1; }
grep -q "mpi: rank 1 sent nothing for 2 s while evaluating generation" "$work/hang.err" ||
  { echo "FAIL hang: rank 0 did not name the rank"; cat "$work/hang.err"; fail=1; }
pkill -KILL -f "evogait learn .*--db $work/hang.db" 2>/dev/null
check hang-resume 0 "$bin" resume 1 --db "$work/hang.db" --out "$work/hang" --json
same "$work/long-ref.db" "$work/hang.db" || { echo "FAIL hang: resumed run differs"; fail=1; }
[ $fail -eq 0 ] && echo "ok   hang-named-and-resumed"

# A rank that dies (SIGKILL): the job goes down; resume under MPI continues it.
"${mpirun[@]}" -np 2 "$bin" learn "${long[@]}" --mpi --db "$work/die.db" --out "$work/die" \
  >/dev/null 2>&1 &
job=$!
if wait_generations "$work/die.db" 2; then
  kill -KILL "$(rank_pid 1 die)"
fi
wait $job
rc=$?
[ $rc -ne 0 ] || { echo "FAIL die: the job exited 0"; fail=1; }
[ "$(sqlite3 "$work/die.db" "PRAGMA integrity_check")" = ok ] || { echo "FAIL die: integrity"; fail=1; }
check die-resume 0 "${mpirun[@]}" -np 3 "$bin" resume 1 --mpi --db "$work/die.db" \
  --out "$work/die" --json
same "$work/long-ref.db" "$work/die.db" || { echo "FAIL die: resumed run differs"; fail=1; }
diff <(strip "$work/long-ref.json") <(strip "$out") >/dev/null ||
  { echo "FAIL die: resumed summary differs"; fail=1; }

# A sweep spreads its runs over the ranks: the same runs, in the same order, as one process.
grid=(--grid sigma0=0.05,0.1 --repeats 2 --budget 36 --set episode.duration=1
      --set episode.settle=0.2 --workers 1)
"$bin" sweep "${grid[@]}" --db "$work/sweep-ref.db" --json >"$work/sweep-ref.json" 2>/dev/null ||
  { echo "FAIL reference sweep"; fail=1; }
check sweep-mpi 0 "${mpirun[@]}" -np 3 "$bin" sweep "${grid[@]}" --mpi --db "$work/sweep.db" --json
diff <(strip "$work/sweep-ref.json") <(strip "$out") >/dev/null ||
  { echo "FAIL sweep-mpi: --json differs from one process"; fail=1; }
[ "$(sqlite3 "$work/sweep.db" "SELECT group_concat(name, '|') FROM runs ORDER BY id")" = \
  "$(sqlite3 "$work/sweep-ref.db" "SELECT group_concat(name, '|') FROM runs ORDER BY id")" ] ||
  { echo "FAIL sweep-mpi: runs not in the grid's order"; fail=1; }
m=$(sqlite3 "$work/sweep.db" "ATTACH '$work/sweep-ref.db' AS r; SELECT count(*) FROM individuals a
  JOIN r.individuals b ON a.run_id = b.run_id AND a.generation = b.generation AND a.idx = b.idx
  WHERE a.genome = b.genome AND a.fitness = b.fitness AND a.metrics = b.metrics")
[ "$m" = "$(sqlite3 "$work/sweep-ref.db" "SELECT count(*) FROM individuals")" ] ||
  { echo "FAIL sweep-mpi: individuals differ"; fail=1; }
check sweep-table 0 "$bin" table --sweep 1 --style seed002 --db "$work/sweep.db"
check sweep-one-rank 2 "${mpirun[@]}" -np 1 "$bin" sweep "${grid[@]}" --mpi --db "$work/x.db"
says sweep-one-rank "--mpi: a sweep needs at least 2 ranks"
[ -e "$work/x.db" ] && { echo "FAIL sweep-one-rank left a database"; fail=1; }

# A sweep whose rank dies part-way: the job goes down, sweep --resume (here without MPI)
# finishes it with the same runs.
long_grid=(--grid sigma0=0.05,0.1 --repeats 2 --budget 120 --set episode.duration=1
           --set episode.settle=0.2 --workers 1)
"$bin" sweep "${long_grid[@]}" --db "$work/lsweep-ref.db" >/dev/null 2>&1 ||
  { echo "FAIL long reference sweep"; fail=1; }
"${mpirun[@]}" -np 3 "$bin" sweep "${long_grid[@]}" --mpi --db "$work/lsweep.db" >/dev/null 2>&1 &
job=$!
if wait_generations "$work/lsweep.db" 3; then
  kill -KILL "$(rank_pid 2 lsweep)"
fi
wait $job
[ $? -ne 0 ] || { echo "FAIL sweep-die: the job exited 0"; fail=1; }
check sweep-die-resume 0 "$bin" sweep --resume 1 --db "$work/lsweep.db"
m=$(sqlite3 "$work/lsweep.db" "ATTACH '$work/lsweep-ref.db' AS r; SELECT count(*) FROM
  individuals a JOIN r.individuals b ON a.run_id = b.run_id AND a.generation = b.generation AND
  a.idx = b.idx WHERE a.genome = b.genome AND a.fitness = b.fitness AND a.metrics = b.metrics")
[ "$m" = "$(sqlite3 "$work/lsweep-ref.db" "SELECT count(*) FROM individuals")" ] &&
  [ "$m" = "$(sqlite3 "$work/lsweep.db" "SELECT count(*) FROM individuals")" ] ||
  { echo "FAIL sweep-die: the resumed sweep differs"; fail=1; }

# The Slurm script's launch line, with mpirun in srun's place.
check slurm-script 0 env EVOGAIT="$bin" EVOGAIT_LAUNCH="${mpirun[*]} -np 3" \
  EVOGAIT_ROBOT=quadruped EVOGAIT_GRID=sigma0=0.05,0.1 EVOGAIT_REPEATS=1 EVOGAIT_BUDGET=24 \
  EVOGAIT_DB="$work/slurm.db" bash "$(dirname "$0")/../../scripts/slurm/sweep.sbatch"
[ "$(sqlite3 "$work/slurm.db" "SELECT count(*) FROM runs WHERE status = 'finished'")" = 2 ] ||
  { echo "FAIL slurm-script: not 2 finished runs"; fail=1; }

# Bad input: one line from rank 0, exit status 2, every rank gone.
check no-launcher 2 "$bin" learn "${tiny[@]}" --mpi --no-db --out "$work/x"
says no-launcher "--mpi: this evogait was not started by an MPI launcher"
check bad-argument 2 "${mpirun[@]}" -np 2 "$bin" learn --mpi --budget -3 --no-db --out "$work/x"
[ "$(grep -c '^evogait:' "$err")" = 1 ] || { echo "FAIL bad-argument: not one line"; cat "$err"; fail=1; }
says bad-argument "--budget must be >= 1, got -3"
check bad-db 2 "${mpirun[@]}" -np 2 "$bin" learn "${tiny[@]}" --mpi --db "$work/no/such/x.db" \
  --out "$work/x"
says bad-db "$work/no/such/x.db: cannot create the run database"
[ "$(grep -c '^evogait:' "$err")" = 1 ] || { echo "FAIL bad-db: not one line"; cat "$err"; fail=1; }
check no-root-work-alone 2 "${mpirun[@]}" -np 1 "$bin" learn "${tiny[@]}" --mpi \
  --mpi-no-work-on-root --no-db --out "$work/x"
says no-root-work-alone "--mpi-no-work-on-root: with one rank nobody would evaluate"
check bad-timeout 2 "${mpirun[@]}" -np 2 "$bin" learn "${tiny[@]}" --mpi --mpi-timeout 0 \
  --no-db --out "$work/x"
says bad-timeout "--mpi-timeout must be > 0 s, got 0"
check race-refused 2 "${mpirun[@]}" -np 2 "$bin" learn "${tiny[@]}" --mpi --fitness robust \
  --set fitness.race=1 --no-db --out "$work/x"
says race-refused "--mpi: fitness.race races a generation's episodes in one process"
check curriculum-refused 2 "${mpirun[@]}" -np 2 "$bin" learn "${tiny[@]}" --mpi \
  --fitness robust --set fitness.curriculum=1 --no-db --out "$work/x"
says curriculum-refused "--mpi: fitness.curriculum widens the ranges in one process"

# mpirun binds each of two ranks to one core by default: a rank of two threads there is warned.
if [ "$(nproc)" -ge 2 ]; then
  check bound-warning 0 mpirun --quiet -np 2 "$bin" learn "${tiny[@]}" --workers 2 --mpi --no-db \
    --out "$work/x"
  says bound-warning "mpi: warning: rank 1 runs 2 threads on 1 core it is bound to: start mpirun with --bind-to none"
fi

# Ranks that see different mesh files at the model's path (each node its own disk: here rank 1
# in a mount namespace of its own, where the model's assets folder is another one).
mkdir -p "$work/a/assets" "$work/b/assets" "$work/c"
cat >"$work/a/bot.xml" <<'EOF'
<mujoco model="meshbot">
  <compiler angle="radian" meshdir="assets" autolimits="true"/>
  <asset><mesh name="body" file="box.obj"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="torso" pos="0 0 0.3">
      <freejoint/>
      <geom type="mesh" mesh="body" mass="1"/>
      <body name="l" pos="0.05 0.06 -0.02"><joint name="lh" axis="0 1 0" range="-1 1"/>
        <geom name="lf" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.1"/></body>
      <body name="r" pos="0.05 -0.06 -0.02"><joint name="rh" axis="0 1 0" range="-1 1"/>
        <geom name="rf" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.1"/></body>
      <body name="b" pos="-0.05 0 -0.02"><joint name="bh" axis="0 1 0" range="-1 1"/>
        <geom name="bf" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.1"/></body>
    </body>
  </worldbody>
  <actuator>
    <position joint="lh" kp="5" forcerange="-2 2"/>
    <position joint="rh" kp="5" forcerange="-2 2"/>
    <position joint="bh" kp="5" forcerange="-2 2"/>
  </actuator>
</mujoco>
EOF
box() {  # box HALF_HEIGHT: an OBJ box 0.1 x 0.1 x 2 HALF_HEIGHT
  local h="$1"
  printf 'v -0.05 -0.05 -%s\nv 0.05 -0.05 -%s\nv 0.05 0.05 -%s\nv -0.05 0.05 -%s\n' "$h" "$h" "$h" "$h"
  printf 'v -0.05 -0.05 %s\nv 0.05 -0.05 %s\nv 0.05 0.05 %s\nv -0.05 0.05 %s\n' "$h" "$h" "$h" "$h"
  printf 'f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n'
  printf 'f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n'
}
box 0.02 >"$work/a/assets/box.obj"
box 0.04 >"$work/b/assets/box.obj"
mesh=(learn --model "$work/a/bot.xml" --no-stand --budget 8 --set episode.duration=0.5 --mpi
      --no-db)
# Rank 1 of an MPMD line in a mount namespace of its own: in_ns DIR TARGET COMMAND... runs
# COMMAND where TARGET holds DIR's files.
# shellcheck disable=SC2016  # $0, $1 and $@ are the inner shell's
in_ns=(unshare -m sh -c 'mount --bind "$0" "$1" && shift && exec "$@"')
if unshare -m true 2>/dev/null; then
  check meshes-differ 2 "${mpirun[@]}" -np 1 "$bin" "${mesh[@]}" --out "$work/x" \
    : -np 1 "${in_ns[@]}" "$work/b/assets" "$work/a/assets" "$bin" "${mesh[@]}" --out "$work/x"
  says meshes-differ "--mpi: rank 1 rebuilt a different robot or task from rank 0's files"
  check meshes-missing 2 "${mpirun[@]}" -np 1 "$bin" "${mesh[@]}" --out "$work/x" \
    : -np 1 "${in_ns[@]}" "$work/c" "$work/a/assets" "$bin" "${mesh[@]}" --out "$work/x"
  says meshes-missing "--mpi: rank 1 could not load the run"
else
  echo "skip meshes-differ, meshes-missing: no mount namespace here (unshare -m, as root)"
fi
# From any working folder, every rank reads the files the model's folder gives.
check meshes-same 0 "${mpirun[@]}" -np 1 -wdir "$work/a" "$bin" "${mesh[@]}" --out "$work/x" \
  : -np 1 -wdir "$work/c" "$bin" "${mesh[@]}" --out "$work/x"

exit $fail
