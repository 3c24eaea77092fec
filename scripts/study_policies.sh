#!/bin/sh
# The phi_c policy study of docs/results.md ("phi_c policies under random pushes"): under the push
# process of configs/mfpt_mild.json, the MFPT on the same 400 evaluation realisations
# (configs/study/eval.json, seed 2; and configs/study/eval_long.json, the same up to 200 steps) of
#   phi_c_normal;
#   the best constant phi_c (phi_c_normal = c at every step, the gait's own, reached by
#     continuation), c picked by the largest MFPT over a grid on the 200 training realisations
#     (configs/mfpt_mild.json, seed 1);
#   the table policy fitted by reinit policy fit to a force x phi_c x phase survival map
#     (configs/study/map_table.json);
#   the linear policy whose gains reinit optimize tuned on the training realisations
#     (configs/study/tune_linear.json);
#   a table over the push's impulse whose three values reinit optimize tuned on the training
#     realisations (configs/study/tune_table.json);
# each also on the training set, and the basin stability of each under one random push
# (configs/study/basin.json), with the figures and a summary table (paired comparisons).
#
#   scripts/study_policies.sh [OUT_DIR]        (default OUT_DIR: study)
#   env: REINIT (default build/release/reinit), THREADS (default 1)
#
# About 30 minutes on one core, most of it the two tunings. Every output goes to OUT_DIR. A
# step whose output is there and newer than its config and the binary is skipped (each output
# is a deterministic function of its config and the build): delete OUT_DIR to run it all again.
set -eu
cd "$(dirname "$0")/.."
R=${REINIT:-build/release/reinit}
OUT=${1:-study}
J=${THREADS:-1}
PY=/usr/bin/python3
tools() { "$PY" scripts/study_tools.py "$@"; }
log() { echo "study: $*" >&2; }
fresh() {  # fresh OUTPUT INPUT: OUTPUT exists and is newer than INPUT and the binary
  [ -s "$1" ] && [ "$1" -nt "$2" ] && [ "$1" -nt "$R" ]
}
mfpt() {  # mfpt CONFIG OUTPUT: unless OUTPUT is fresh
  if fresh "$2" "$1"; then log "have $2"; else "$R" mfpt "$1" -j "$J" -o "$2"; fi
}
mkdir -p "$OUT"

# the evaluation sets of a policy: CFG_NAME, then the phi_c_policy file (or "" and extra settings)
evaluate() {
  name=$1
  shift
  for set in eval eval_long; do
    tools set "configs/study/$set.json" "$OUT/cfg_${set}_$name.json" "$@"
    mfpt "$OUT/cfg_${set}_$name.json" "$OUT/${set}_$name.json"
  done
}

log "phi_c_normal"
evaluate normal
mfpt configs/mfpt_mild.json "$OUT/train_normal.json"

log "constant phi_c on the training realisations"
reports=""
for c in -0.2 -0.175 -0.15 -0.125 -0.1125 -0.1 -0.0875 -0.075 -0.0625 -0.05 -0.025 0.0 0.05 0.1; do
  tools set configs/mfpt_mild.json "$OUT/cfg_train_const_$c.json" model.posture.phi_c_normal="$c" snapshot.continuation=true
  if fresh "$OUT/train_const_$c.json" "$OUT/cfg_train_const_$c.json" || "$R" mfpt "$OUT/cfg_train_const_$c.json" -j "$J" -o "$OUT/train_const_$c.json"; then
    reports="$reports $OUT/train_const_$c.json"
  else
    log "phi_c = $c: no report (no steady gait to start from)"
  fi
done
# shellcheck disable=SC2086
best=$(tools best $reports)
c_best=$("$PY" -c "import json,sys; print(json.load(open(sys.argv[1]))['config']['scenario']['model']['posture']['phi_c_normal'])" "$best")
log "best constant phi_c on the training realisations: $c_best ($best)"
evaluate const model.posture.phi_c_normal="$c_best" snapshot.continuation=true

log "table policy fitted to a survival map"
fresh "$OUT/map_table.json" configs/study/map_table.json || "$R" sweep configs/study/map_table.json -j "$J" -o "$OUT/map_table.json"
"$R" policy fit "$OUT/map_table.json" -o "$OUT/policy_table.json"
evaluate table phi_c_policy="@$OUT/policy_table.json"
tools set configs/mfpt_mild.json "$OUT/cfg_train_table.json" phi_c_policy="@$OUT/policy_table.json"
mfpt "$OUT/cfg_train_table.json" "$OUT/train_table.json"

for p in linear tuned; do
  tune=configs/study/tune_linear.json
  [ "$p" = tuned ] && tune=configs/study/tune_table.json
  log "$p policy tuned on the training realisations ($tune)"
  fresh "$OUT/tune_$p.json" "$tune" || "$R" optimize "$tune" -j "$J" -o "$OUT/tune_$p.json" --scenario "$OUT/cfg_train_$p.json"
  tools take "$OUT/tune_$p.json" policy "$OUT/policy_$p.json"
  tools set configs/mfpt_mild.json "$OUT/cfg_train_$p.json" phi_c_policy="@$OUT/policy_$p.json"
  mfpt "$OUT/cfg_train_$p.json" "$OUT/train_$p.json"
  evaluate "$p" phi_c_policy="@$OUT/policy_$p.json"
done

log "basin stability under one random push"
tools set configs/study/basin.json "$OUT/cfg_basin_normal.json"
tools set configs/study/basin.json "$OUT/cfg_basin_const.json" base.model.posture.phi_c_normal="$c_best" base.snapshot.continuation=true
for p in table linear tuned; do
  tools set configs/study/basin.json "$OUT/cfg_basin_$p.json" base.phi_c_policy="@$OUT/policy_$p.json"
done
for p in normal const table linear tuned; do
  fresh "$OUT/basin_$p.json" "$OUT/cfg_basin_$p.json" || "$R" sweep "$OUT/cfg_basin_$p.json" -j "$J" -o "$OUT/basin_$p.json"
done

log "figures and summary"
labels="phi_c_normal constant_$c_best table_fit linear table_tuned"
for set in eval eval_long; do
  # shellcheck disable=SC2086
  "$PY" scripts/plot_km.py "$OUT/${set}_normal.json" "$OUT/${set}_const.json" "$OUT/${set}_table.json" \
    "$OUT/${set}_linear.json" "$OUT/${set}_tuned.json" --labels $labels -o "$OUT/km_$set.png" --also svg
done
# shellcheck disable=SC2086
"$PY" scripts/plot_basin_bars.py "$OUT/basin_normal.json" "$OUT/basin_const.json" "$OUT/basin_table.json" \
  "$OUT/basin_linear.json" "$OUT/basin_tuned.json" --labels $labels -o "$OUT/basin.png" --also svg
{
  for set in eval eval_long train; do
    echo "## $set realisations"
    basin=""
    [ "$set" = eval ] && basin="--basin phi_c_normal=$OUT/basin_normal.json constant_$c_best=$OUT/basin_const.json table_fit=$OUT/basin_table.json linear=$OUT/basin_linear.json table_tuned=$OUT/basin_tuned.json"
    const="$OUT/${set}_const.json"
    [ "$set" = train ] && const=$best
    # shellcheck disable=SC2086
    tools summary --reference phi_c_normal --mfpt phi_c_normal="$OUT/${set}_normal.json" "constant_$c_best=$const" \
      table_fit="$OUT/${set}_table.json" linear="$OUT/${set}_linear.json" table_tuned="$OUT/${set}_tuned.json" $basin
    echo
  done
  echo "## constant phi_c on the training realisations"
  # shellcheck disable=SC2046
  tools summary --reference -0.1 --mfpt $(for r in $reports; do echo "$(basename "$r" .json | sed 's/train_const_//')=$r"; done)
} > "$OUT/summary.md"
cat "$OUT/summary.md"
