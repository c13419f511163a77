#!/usr/bin/env bash
# End-to-end checks of the evogait program: help, version, exit codes of bad input.
set -u
bin="$1"
fail=0
check() {  # check NAME EXPECTED_STATUS COMMAND...
  local name="$1" want="$2"; shift 2
  "$@" >/tmp/evogait_cli_out.$$ 2>/tmp/evogait_cli_err.$$
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, want $want"; cat /tmp/evogait_cli_err.$$; fail=1
  else
    echo "ok   $name"
  fi
}
check help 0 "$bin" --help
check version 0 "$bin" --version
grep -q "^evogait [0-9]" /tmp/evogait_cli_out.$$ || { echo "FAIL version text"; fail=1; }
check no-command 2 "$bin"
check unknown-command 2 "$bin" frobnicate
grep -qF "unknown command 'frobnicate'; the commands: learn, resume," /tmp/evogait_cli_err.$$ ||
  { echo "FAIL unknown-command message"; cat /tmp/evogait_cli_err.$$; fail=1; }
# A typo names the word meant, for commands, options and names, in one line.
while IFS='|' read -r args message; do
  # shellcheck disable=SC2086
  check "typo:$args" 2 "$bin" $args
  grep -qF -- "$message" /tmp/evogait_cli_err.$$ && [ "$(wc -l </tmp/evogait_cli_err.$$)" -eq 1 ] ||
    { echo "FAIL typo:$args: stderr is not one line with '$message'"; cat /tmp/evogait_cli_err.$$; fail=1; }
done <<'CASES'
lern|evogait: unknown command 'lern'; did you mean 'learn'?
bench throughpt|evogait: unknown command 'bench throughpt'; did you mean 'bench throughput'?
bench frob|evogait: unknown command 'bench frob'; the commands: optimizers, throughput, getup
learn --bugdet 10|evogait: learn: unknown option '--bugdet'; did you mean '--budget'?
runs --jsno|evogait: runs: unknown option '--jsno'; did you mean '--json'?
learn --robot quadrupd|; did you mean 'quadruped'?
learn --gait oscilator|; did you mean 'oscillator'?
learn --optimizer cmaess|; did you mean 'cmaes'?
learn --fitness distance|; did you mean 'distance-stability'?
learn --task wak|; did you mean 'walk'?
learn --set optimizer.sigm0=1|cmaes: unknown setting 'sigm0'; valid: bounds,
learn --set optimizer.sigm0=1|; did you mean 'sigma0'?
learn --set episod.duration=1|; did you mean 'episode.duration'?
learn --set episode.duratoin=1|; did you mean 'episode.duration'?
CASES
check bench-help 0 "$bin" bench optimizers --help
check bench-bad-part 2 "$bin" bench optimizers nonsense
check bench-bad-runs 2 "$bin" bench optimizers seed000 --runs 0
check bench-bad-optimizer 2 "$bin" bench optimizers functions --optimizers annealing
check bench-bad-dim 2 "$bin" bench optimizers functions --dim 1
check throughput-help 0 "$bin" bench throughput --help
check learn-help 0 "$bin" learn --help
# The commands people start from end their --help with examples that run as written.
help_file=$(mktemp)
for c in learn resume runs show export replay report video sweep table live stand evaluate \
         dashboard "robot check" "robot init" "servo play" "servo emulate" "servo export" \
         "bench optimizers" "bench throughput" "bench getup" "bench hardware" "bench mpi" \
         "bench robustness"; do
  "$bin" $c --help >"$help_file" 2>&1
  grep -q "^Examples:" "$help_file" &&
    grep -q "^  evogait $c\|^  mpirun .*evogait $c\|^  echo .* | evogait $c" "$help_file" ||
    { echo "FAIL $c --help has no examples"; fail=1; }
done
rm -f "$help_file"
out=$(mktemp -d)
cd "$out"  # learn records into ./evogait.db
check learn-bad-robot 2 "$bin" learn --robot hexapod --out "$out/a"
grep -q "unknown robot 'hexapod'" /tmp/evogait_cli_err.$$ || { echo "FAIL learn-bad-robot message"; fail=1; }
check learn-bad-gait 2 "$bin" learn --gait moonwalk --out "$out/a"
check learn-bad-set 2 "$bin" learn --set sigma0=1 --out "$out/a"
check learn-bad-setting 2 "$bin" learn --set optimizer.sigma0=-1 --out "$out/a"
grep -q "cmaes: setting 'sigma0' must be > 0, got -1" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL learn-bad-setting message"; cat /tmp/evogait_cli_err.$$; fail=1; }
touch "$out/afile"
check learn-bad-out 2 "$bin" learn --out "$out/afile/out"
grep -qF -- "--out: cannot create the folder '$out/afile/out': Not a directory" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL learn-bad-out message"; cat /tmp/evogait_cli_err.$$; fail=1; }
check learn-out-unwritable 2 "$bin" learn --out /sys/kernel
grep -qF -- "--out: cannot write into '/sys/kernel': " /tmp/evogait_cli_err.$$ ||
  { echo "FAIL learn-out-unwritable message"; cat /tmp/evogait_cli_err.$$; fail=1; }
# Folders made to probe --out are removed when the run is refused afterwards.
check learn-bad-gait-new-out 2 "$bin" learn --gait moonwalk --out "$out/new/deeper/x"
[ -e "$out/new" ] && { echo "FAIL a refused learn left the probed --out behind"; fail=1; }
rm "$out/afile"
[ -e "$out/a" ] && { echo "FAIL bad input left $out/a behind"; fail=1; }
[ -e "$out/evogait.db" ] && { echo "FAIL bad input left a run database behind"; fail=1; }
# Numbers that would run away are refused before any work, naming the text given (exit 2,
# nothing written).
while IFS='|' read -r args message; do
  # shellcheck disable=SC2086
  check "hostile:$args" 2 "$bin" learn $args --out "$out/a"
  grep -qF -- "$message" /tmp/evogait_cli_err.$$ ||
    { echo "FAIL hostile:$args: stderr lacks '$message'"; cat /tmp/evogait_cli_err.$$; fail=1; }
done <<'CASES'
--budget 99999999999999999999|--budget: must be an integer from -9223372036854775808 to 9223372036854775807, got '99999999999999999999'
--budget 1e3|--budget: must be an integer, got '1e3'
--seed -1|--seed: must be a non-negative integer, got '-1'
--time-limit nan|--time-limit must be a number of seconds >= 0 (0: none), got nan
--time-limit -1|--time-limit must be a number of seconds >= 0 (0: none), got -1
--workers 10000|--workers must be <= 
--set optimizer.lambda=9223372036854775808|cmaes: setting 'lambda' must be an integer up to 9223372036854775807, got 9223372036854775808
--set optimizer.lambda=100000000|optimizer.lambda = 100000000 is more than the budget of 1800 evaluations: not one generation would fit (raise --budget or lower optimizer.lambda)
--optimizer ga --budget 100 --set optimizer.population=1e9|optimizer.population = 1000000000 is more than the budget of 100 evaluations
--set episode.control_dt=1e-9|episode.control_dt = 1e-09 s is shorter than the model's physics step (0.002 s)
--set episode.control_dt=100|episode.control_dt = 100 s is longer than the episode (episode.duration = 5 s)
--set episode.duration=1e12|episode.duration = 1000000000000 s is over episode.max_duration = 3600 s of simulated time
--set episode.max_duration=-1|--set: episode.max_duration must be a number of seconds > 0, got -1
--robot brat --model x.xml|--robot excludes --model
--config /|--config: '/' is not a settings file (a TOML file)
--config nothing.toml|--config: no such file 'nothing.toml'
CASES
check hostile-empty-db 2 "$bin" learn --db "" --out "$out/a"
grep -qF -- "--db: must name a file, got ''" /tmp/evogait_cli_err.$$ || { echo "FAIL hostile-empty-db message"; fail=1; }
check hostile-max-duration-raised 0 "$bin" learn --set episode.max_duration=7200 --set episode.duration=0.2 \
  --budget 12 --workers 1 --no-db --out "$out/raised"
rm -rf "$out/raised"
sed 's|autolimits="true"/>|autolimits="true"/><option timestep="0"/>|' \
  "$(dirname "$0")/../robots/models/menagerie_style_quadruped.xml" > "$out/ts0.xml"
check hostile-timestep-0 2 "$bin" learn --model "$out/ts0.xml" --out "$out/a"
grep -qF "ts0.xml: <option timestep=\"0\"> must be > 0" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL hostile-timestep-0 message"; cat /tmp/evogait_cli_err.$$; fail=1; }
[ -e "$out/a" ] && { echo "FAIL hostile input left $out/a behind"; fail=1; }
[ -e "$out/evogait.db" ] && { echo "FAIL hostile input left a run database behind"; fail=1; }
# A tiny real run: one JSON object on stdout, the three files in --out.
check learn-tiny 0 "$bin" learn --budget 12 --set episode.duration=0.5 --out "$out/run" --json
for key in best_fitness best_speed_mps fell non_foot_contact evaluations wall_s stop_reason; do
  grep -q "\"$key\"" /tmp/evogait_cli_out.$$ || { echo "FAIL learn --json lacks $key"; fail=1; }
done
for f in best.json gait_cycle.csv generations.csv run.json report.html; do
  [ -s "$out/run/$f" ] || { echo "FAIL learn did not write $f"; fail=1; }
done
# --config: the file's settings, with the options given on the command line over them.
printf '[learn]\nbudget = 12\nseed = 3\n[episode]\nduration = 0.5\n' > "$out/c.toml"
check learn-config 0 "$bin" learn --config "$out/c.toml" --seed 4 --out "$out/run2" --json
# Budget 12 stops after generation 0: the start genome and lambda = 12 samples.
grep -q '"evaluations": 13' /tmp/evogait_cli_out.$$ || { echo "FAIL --config budget"; fail=1; }
grep -q '"seed": 4' "$out/run2/best.json" || { echo "FAIL --seed over --config"; fail=1; }
check learn-bad-budget 2 "$bin" learn --budget 0 --out "$out/run3"
# report and video: bad input is one line and exit 2, nothing written.
check report-help 0 "$bin" report --help
check video-help 0 "$bin" video --help
check report-run 0 "$bin" report "$out/run" "$out/run2" -o "$out/r.html" --json
grep -q '"runs": 2' /tmp/evogait_cli_out.$$ || { echo "FAIL report --json runs"; fail=1; }
check report-not-a-run 2 "$bin" report "$out" -o "$out/x.html"
grep -qx "evogait: '$out' has no run.json: not an output folder of evogait learn" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL report-not-a-run message"; cat /tmp/evogait_cli_err.$$; fail=1; }
check report-missing 2 "$bin" report "$out/nope" -o "$out/x.html"
[ -e "$out/x.html" ] && { echo "FAIL bad report input left x.html behind"; fail=1; }
check video-bad-size 2 "$bin" video "$out/run" --size big -o "$out/x.mp4"
grep -qx "evogait: --size: expected WxH (e.g. 640x480), got 'big'" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL video-bad-size message"; cat /tmp/evogait_cli_err.$$; fail=1; }
check video-bad-seconds 2 "$bin" video "$out/run" --seconds -1 -o "$out/x.mp4"
check learn-video-no-ffmpeg 2 env PATH=/nonexistent "$bin" learn --video --budget 12 --out "$out/run4"
[ -e "$out/run4" ] && { echo "FAIL learn --video without ffmpeg left $out/run4 behind"; fail=1; }
# Falls and get-ups.
check getup-help 0 "$bin" bench getup --help
check learn-bad-task 2 "$bin" learn --task dance --out "$out/run4"
grep -q "unknown task 'dance'; valid: walk, getup-front, getup-back, getup-side" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL learn-bad-task message"; cat /tmp/evogait_cli_err.$$; fail=1; }
check learn-getup-tiny 0 "$bin" learn --robot brat --task getup-back --budget 8 --workers 1 \
  --set episode.duration=0.5 --out "$out/run5" --json
grep -q '"fitness": "getup"' /tmp/evogait_cli_out.$$ || { echo "FAIL getup task fitness"; fail=1; }
grep -q '"gait": "keyframes"' /tmp/evogait_cli_out.$$ || { echo "FAIL getup task gait"; fail=1; }
# A robot without get-up motions: the bench names what is missing and how to evolve it.
robots="$(cd "$(dirname "$0")/../../robots" && pwd)"
mkdir -p "$out/bare"
cp "$robots/brat/model.xml" "$out/bare/"
sed '/^\[getup\]/,$d' "$robots/brat/robot.toml" > "$out/bare/robot.toml"
check getup-no-motions 2 "$bin" bench getup --robot "$out/bare/robot.toml" --trials 1
grep -qF "robot 'brat' has no get-up motion [getup.front] in $out/bare/robot.toml; evolve one with \`evogait learn --robot brat --task getup-front\`" \
  /tmp/evogait_cli_err.$$ || { echo "FAIL getup-no-motions message"; cat /tmp/evogait_cli_err.$$; fail=1; }
check getup-bad-trials 2 "$bin" bench getup --robot brat --trials 0
# Deterministic for a seed.
check getup-brat 0 "$bin" bench getup --robot brat --trials 2 --seed 5 --json
cp /tmp/evogait_cli_out.$$ "$out/g1.json"
check getup-brat-again 0 "$bin" bench getup --robot brat --trials 2 --seed 5 --json
cmp -s /tmp/evogait_cli_out.$$ "$out/g1.json" || { echo "FAIL bench getup not deterministic"; fail=1; }
check getup-brat-workers 0 "$bin" bench getup --robot brat --trials 2 --seed 5 --workers 2 --json
cmp -s /tmp/evogait_cli_out.$$ "$out/g1.json" || { echo "FAIL bench getup depends on --workers"; fail=1; }
for key in success_rate median_time_s trials misclassified; do
  grep -q "\"$key\"" "$out/g1.json" || { echo "FAIL bench getup --json lacks $key"; fail=1; }
done
# Models nobody here wrote, as MuJoCo ships them (Debian's libmujoco-samples): a humanoid of 21
# torque motors learns; an arm (held to the world by its shoulder, driven by tendons) is refused.
samples=/usr/share/mujoco/model
check learn-mujoco-humanoid 0 "$bin" learn --model "$samples/humanoid/humanoid.xml" --budget 60 \
  --workers 1 --set episode.duration=1 --no-db --out "$out/humanoid" --json
grep -q '"unstable": 0,' /tmp/evogait_cli_out.$$ ||
  { echo "FAIL learn-mujoco-humanoid: an evaluation was unstable"; fail=1; }
cp /tmp/evogait_cli_out.$$ "$out/humanoid.json"
for text in "robot 'humanoid' from $samples/humanoid/humanoid.xml" "standing  found by stand" \
  "standing pose: found by stand (" "joints    21 servos"; do
  grep -qF -- "$text" /tmp/evogait_cli_err.$$ || { echo "FAIL learn-mujoco-humanoid: stderr lacks '$text'"; fail=1; }
done
check learn-mujoco-arm 2 "$bin" learn --model "$samples/tendon_arm/arm26.xml" --budget 12 \
  --no-db --out "$out/arm"
grep -qF "arm26.xml: body '#1' is held to the world by joint 'shoulder', not a free joint: evogait walks free-floating robots" \
  /tmp/evogait_cli_err.$$ || { echo "FAIL learn-mujoco-arm message"; cat /tmp/evogait_cli_err.$$; fail=1; }
[ -e "$out/arm" ] && { echo "FAIL learn-mujoco-arm wrote $out/arm"; fail=1; }
# robot init: the humanoid as a folder (its standing pose searched as learn searched it) learns
# as the bare model did; bad input leaves nothing behind.
check robot-init-humanoid 0 "$bin" robot init --model "$samples/humanoid/humanoid.xml" -o "$out/hfolder"
grep -qF "from_motors = true" "$out/hfolder/robot.toml" || { echo "FAIL robot-init: no [servo] from_motors"; fail=1; }
grep -qF "# The standing pose: found by \`evogait stand --seed 1\`" "$out/hfolder/robot.toml" ||
  { echo "FAIL robot-init: the pose's source is not said"; fail=1; }
check robot-init-learn 0 "$bin" learn --robot "$out/hfolder" --budget 60 --workers 1 \
  --set episode.duration=1 --no-db --out "$out/hfolder-out" --json
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
[ "$(field "$out/humanoid.json" best_fitness)" = "$(field /tmp/evogait_cli_out.$$ best_fitness)" ] ||
  { echo "FAIL robot-init-learn: the folder learns otherwise than the model"; fail=1; }
# A URDF package elsewhere (numbered joints, fixed unnamed feet, a package:// STL found through
# --mesh-path): the folder gets named feet and a copy of the mesh, and learns as the URDF does.
python3 - "$out/pkgs" <<'PY'
import os, struct, sys
pkg = os.path.join(sys.argv[1], "dog")
os.makedirs(os.path.join(pkg, "meshes")); os.makedirs(os.path.join(pkg, "urdf"))
v = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
faces = [(0,1,3),(0,3,2),(4,6,7),(4,7,5),(0,4,5),(0,5,1),(2,3,7),(2,7,6),(0,2,6),(0,6,4),(1,5,7),(1,7,3)]
with open(os.path.join(pkg, "meshes", "body.stl"), "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(faces)))
    for t in faces:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[k]) for k in t) + b"\0\0")
I = '<inertial><mass value="{}"/><inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial>'
links, joints, n = [], [], 0
for leg, x, y in (("fl", .15, .08), ("fr", .15, -.08), ("rl", -.15, .08), ("rr", -.15, -.08)):
    parent = "body"
    for k, (part, xyz, axis) in enumerate((("hip", f"{x} {y} 0", "1 0 0"), ("thigh", "0 0 0", "0 1 0"), ("shin", "0 0 -0.15", "0 1 0"))):
        links.append(f'<link name="{leg}_{part}">{I.format(0.15, 2e-4, 2e-4, 5e-5)}<collision><origin xyz="0 0 -0.075"/><geometry><cylinder length="0.15" radius="0.012"/></geometry></collision></link>')
        joints.append(f'<joint name="{n}" type="revolute"><parent link="{parent}"/><child link="{leg}_{part}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/><limit lower="-1.2" upper="1.2" effort="6" velocity="10"/></joint>')
        parent, n = f"{leg}_{part}", n + 1
    links.append(f'<link name="{leg}_toe"><inertial><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><sphere radius="0.018"/></geometry></collision><contact><lateral_friction value="1"/></contact></link>')
    joints.append(f'<joint name="{leg}_toe_fixed" type="fixed"><parent link="{parent}"/><child link="{leg}_toe"/><origin xyz="0 0 -0.15"/></joint>')
body = f'<link name="body">{I.format(3, 0.01, 0.03, 0.03)}<collision><geometry><mesh filename="package://dog/meshes/body.stl" scale="0.2 0.1 0.04"/></geometry></collision></link>'
open(os.path.join(sys.argv[1], "dog.urdf"), "w").write('<robot name="dog">\n' + body + "\n" + "\n".join(links + joints) + "\n</robot>\n")
PY
check learn-urdf-package 0 "$bin" learn --model "$out/pkgs/dog.urdf" --mesh-path "$out/pkgs" --budget 20 \
  --workers 1 --set episode.duration=1 --no-db --out "$out/dog" --json
cp /tmp/evogait_cli_out.$$ "$out/dog.json"
grep -qF "ignored 4 <contact>" /tmp/evogait_cli_err.$$ || { echo "FAIL learn-urdf-package: no notice of <contact>"; fail=1; }
check robot-init-urdf 0 "$bin" robot init --model "$out/pkgs/dog.urdf" --mesh-path "$out/pkgs" -o "$out/dogfolder"
[ -f "$out/dogfolder/meshes/body.stl" ] || { echo "FAIL robot-init-urdf: the mesh was not copied"; fail=1; }
grep -qF 'geoms = ["fl_toe", "fr_toe", "rl_toe", "rr_toe"]' "$out/dogfolder/robot.toml" ||
  { echo "FAIL robot-init-urdf: feet not named"; cat "$out/dogfolder/robot.toml"; fail=1; }
check robot-init-urdf-learn 0 "$bin" learn --robot "$out/dogfolder" --budget 20 --workers 1 \
  --set episode.duration=1 --no-db --out "$out/dogfolder-out" --json
[ "$(field "$out/dog.json" best_fitness)" = "$(field /tmp/evogait_cli_out.$$ best_fitness)" ] ||
  { echo "FAIL robot-init-urdf-learn: the folder learns otherwise than the URDF"; fail=1; }
check robot-init-exists 2 "$bin" robot init --model "$samples/humanoid/humanoid.xml" -o "$out/hfolder"
grep -qF "$out/hfolder: already exists; robot init writes a new folder" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL robot-init-exists message"; fail=1; }
check robot-init-arm 2 "$bin" robot init --model "$samples/tendon_arm/arm26.xml" -o "$out/armfolder"
[ -e "$out/armfolder" ] || [ -e "$out/armfolder.evogait-tmp" ] &&
  { echo "FAIL robot-init-arm wrote a folder"; fail=1; }
# The standing-pose search alone: robot.toml's [standing] table, deterministic; bad input named.
quad="$(cd "$(dirname "$0")/../robots/models" && pwd)/menagerie_style_quadruped.xml"
check stand-quad 0 "$bin" stand --model "$quad" --budget 30 --seed 2 -o "$out/pose.toml"
grep -q '^\[standing.pose_deg\]$' "$out/pose.toml" || { echo "FAIL stand-quad: no [standing.pose_deg]"; fail=1; }
grep -q '^FR_calf_joint = ' "$out/pose.toml" || { echo "FAIL stand-quad: no FR_calf_joint"; fail=1; }
check stand-quad-again 0 "$bin" stand --model "$quad" --budget 30 --seed 2 --workers 1
cmp -s /tmp/evogait_cli_out.$$ "$out/pose.toml" || { echo "FAIL stand: not deterministic"; fail=1; }
check stand-check 0 "$bin" stand --robot quadruped --check --hold 1 --json
grep -q '"stands": true' /tmp/evogait_cli_out.$$ || { echo "FAIL stand-check: the quadruped does not stand"; fail=1; }
check stand-nothing 2 "$bin" stand
grep -qF "stand: give --robot or --model" /tmp/evogait_cli_err.$$ || { echo "FAIL stand-nothing message"; fail=1; }
check stand-budget 2 "$bin" stand --model "$quad" --budget 0
grep -qF "stand: budget must be >= 2, got 0" /tmp/evogait_cli_err.$$ || { echo "FAIL stand-budget message"; fail=1; }
# What evogait reads of a robot: the table, its JSON, the warnings a user should read.
sed '/<keyframe>/d' "$quad" > "$out/nokey.xml"
check robot-check-model 0 "$bin" robot check --model "$out/nokey.xml"
for text in "torso     body 'trunk'" "standing  qpos0, torso at 0.344 m" "legs      4" \
  "FR_calf: FR_hip_joint, FR_thigh_joint, FR_calf_joint -> foot 'FR'" \
  "joint 'FR_calf_joint' stands at an end of its range (-51.6 in [-154.7, -51.6])"; do
  grep -qF -- "$text" /tmp/evogait_cli_out.$$ || { echo "FAIL robot-check-model lacks '$text'"; fail=1; }
done
check robot-check-json 0 "$bin" robot check quadruped --json
for key in '"torso": "torso"' '"accelerometer": "torso_accel"' '"standing_source": "robot.toml"'; do
  grep -qF -- "$key" /tmp/evogait_cli_out.$$ || { echo "FAIL robot-check-json lacks $key"; fail=1; }
done
check robot-check-nothing 2 "$bin" robot check
grep -qF "robot check: give ROBOT or --model" /tmp/evogait_cli_err.$$ ||
  { echo "FAIL robot-check-nothing message"; fail=1; }
cd / && rm -rf "$out"
rm -f /tmp/evogait_cli_out.$$ /tmp/evogait_cli_err.$$
exit $fail
