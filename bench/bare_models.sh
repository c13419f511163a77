#!/usr/bin/env bash
# The figures of learning on models as their makers publish them, beside their targets: the
# default `evogait learn --model FILE` (1,800 evaluations) on the Menagerie-style quadruped with
# position servos and with torque motors (best_speed_mps >= 0.25, fell false, non_foot_contact
# <= 0.05, under 300 s of wall time on 2 cores), and `evogait stand` on the quadruped without its
# keyframe and on MuJoCo's humanoid (Debian's libmujoco-samples): under 20 s, standing; then the
# humanoid's found pose (as `robot init` writes it) held for 5 s (`stand --check`).
# usage: bench/bare_models.sh EVOGAIT_BINARY [SEED=1]
set -u
bin="$1"
seed="${2:-1}"
here="$(cd "$(dirname "$0")" && pwd)"
quad="$here/../tests/robots/models/menagerie_style_quadruped.xml"
humanoid=/usr/share/mujoco/model/humanoid/humanoid.xml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's|<position class="quad"|<motor gear="12" ctrlrange="-1 1"|g' "$quad" > "$work/motor_quad.xml"
sed '/<keyframe>/d' "$quad" > "$work/nokey_quad.xml"

field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

echo "model | best_speed_mps (>= 0.25) | fell (false) | non_foot_contact (<= 0.05) | wall_s (< 300)"
for model in "$quad" "$work/motor_quad.xml"; do
  "$bin" learn --model "$model" --seed "$seed" --no-db --out "$work/out" --json \
    > "$work/learn.json" 2> "$work/learn.err" || { echo "FAIL learn $model"; cat "$work/learn.err"; exit 1; }
  echo "$(basename "$model") | $(field "$work/learn.json" best_speed_mps) | \
$(field "$work/learn.json" fell) | $(field "$work/learn.json" non_foot_contact) | \
$(field "$work/learn.json" wall_s)"
done

echo
echo "model | stands (true) | time_up_s | max_tilt_deg | evaluations | wall_s (< 20)"
for model in "$work/nokey_quad.xml" "$humanoid"; do
  "$bin" stand --model "$model" --seed "$seed" --json > "$work/stand.json" 2> /dev/null
  echo "$(basename "$model") | $(field "$work/stand.json" stands) | \
$(field "$work/stand.json" time_up_s) | $(field "$work/stand.json" max_tilt_deg) | \
$(field "$work/stand.json" evaluations) | $(field "$work/stand.json" wall_s)"
done

echo
echo "humanoid robot folder (robot init) | stands 5 s (true) | max_tilt_deg | torso_height_m"
"$bin" robot init --model "$humanoid" --seed "$seed" -o "$work/humanoid" 2> /dev/null ||
  { echo "FAIL robot init $humanoid"; exit 1; }
"$bin" stand --robot "$work/humanoid" --check --hold 5 --json > "$work/check.json" 2> /dev/null
echo "found pose, 5 s hold | $(field "$work/check.json" stands) | \
$(field "$work/check.json" max_tilt_deg) | $(field "$work/check.json" torso_height_m)"
