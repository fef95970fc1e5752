#!/bin/sh
# The training campaign of the shipped default models on real mocap (issue 15): every
# stage in order, two side by side (one core each), then the half-precision pack into
# models/default/. Safe to kill at any moment and to start again: a finished stage (its
# marker in out/campaign/done/) is skipped, an interrupted one resumes from its last
# checkpoint (checkpoints are written atomically, so at most the running epoch is lost).
#
#   scripts/prepare-real.sh          # once: import + prepare (out/data/prepared_real)
#   scripts/train-defaults.sh        # the campaign; log in out/campaign/campaign.log
#
# Stage pairs (each pair runs side by side; the next pair starts when both are done):
#   1. predictor_1f        | predictor_2f         (the motion itself matters most: first)
#   2. regressor_male      | regressor_female
#   2b. regressor_male_ft  | regressor_female_ft  (40 more epochs at half the rate, from 2)
#   3. predictor_1f_rollout | predictor_2f_rollout (from stage 1's weights)
#   4. poseprior
#   5. policy              (PPO on the frozen models of 1-4; models/default/policy.pt)
#   6. policy_scene        (after the pack: the policy that sees the floor, PPO in 20 random
#                           rooms on the packed models; packed as models/default/policy_scene.pt)
#   7. policy_500, policy_progress (the packed policy on to 500 epochs, then 150 with the
#                           progress reward; packed as models/default/policy_progress.pt, which
#                           draws a quarter of the populations' search children)
#   8. predictor_2f_contact, policy_contact16, policy_contact25, policy_contact25_c2,
#                           policy_contact25_arrive, policy_contact25_rest05, _rest05_c3
#                           (Table 1's fastest row, issue 30: stage 1's 2-frame predictor
#                           fine-tuned with the prior-contact term, then the half copy of stage
#                           9's 500-epoch policy (10) trained on it with the progress reward,
#                           1.6 m/s, 2.5 m/s, the contact reward doubled, the arrive reward, the
#                           rest term over 0.5 m, the contact reward tripled (stage 9 therefore
#                           runs before these policies); packed as
#                           models/default/predictor_2f_contact.pt and
#                           policy_contact25_rest05_c3.pt)
#   9. policy_straight_500 | policy_straight_alpha1_500 (Table 1's policy (10) and policy (1)
#                           on the packed models, 500 epochs each; models/candidates/; run
#                           after stage 8's predictor, before its policies)
# Stages 5 and 7 give other files than the shipped policy.pt and policy_progress.pt, which
# were trained with the female regressor of before (it turned the left shin;
# docs/training.md): retrained on the straight one, the populations' policies measured worse
# in the demo rooms (docs/benchmarks.md), so those files stay as shipped.
# The other stages run the configs and starting points their shipped files were trained with.
# STOP_AFTER=N trains at most N epochs per stage in this run (then exits; run again to
# continue). NO_PACK=1 skips the final pack. Needs build/gamma.
set -eu
cd "$(dirname "$0")/.."
G=build/gamma
# One BLAS thread per trainer: two trainers side by side, each with OpenBLAS's own pool of
# two threads, spent two thirds of the CPU in the kernel (measured: 96-118 s per predictor
# epoch, against 53-62 s with one BLAS thread each).
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
C=out/campaign
R=out/train/real
mkdir -p "$C/done"
# One campaign at a time: the lock is held while this script or any trainer it started lives
# (they inherit the descriptor), so a restart after killing only the parent waits its turn.
exec 9> "$C/lock"
flock -n 9 || { echo "train-defaults: another campaign still runs (lock $C/lock)" >&2; exit 1; }
LOG=$C/campaign.log
say() { echo "$(date '+%F %T') $*" | tee -a "$LOG"; }
[ -x $G ] || { echo "train-defaults: build/gamma not found (build first)" >&2; exit 1; }
[ -f out/data/prepared_real/train.h5 ] ||
  { echo "train-defaults: out/data/prepared_real/train.h5 missing (run scripts/prepare-real.sh)" >&2; exit 1; }

# stage NAME KIND CONFIG OUTDIR [INIT_FROM]: runs one stage to its end (or STOP_AFTER).
stage() {
  name=$1 kind=$2 cfg=$3 dir=$4 init=${5:-}
  if [ -f "$C/done/$name" ]; then say "$name: finished earlier, skipped"; return 0; fi
  set -- train "$kind" --config "$cfg" --threads 1
  if [ -f "$dir/checkpoints/last.pt" ]; then
    set -- "$@" --resume
    say "$name: resuming from $dir/checkpoints/last.pt"
  elif [ -n "$init" ]; then
    set -- "$@" --init-from "$init"
    say "$name: starting from $init"
  else
    say "$name: starting"
  fi
  [ -n "${STOP_AFTER:-}" ] && set -- "$@" --stop-after "$STOP_AFTER"
  if $G "$@" >> "$C/$name.log" 2>&1; then
    if [ -z "${STOP_AFTER:-}" ]; then touch "$C/done/$name"; say "$name: finished"; else
      say "$name: stopped after ${STOP_AFTER} epochs (run again to continue)"; fi
  else
    say "$name: FAILED (see $C/$name.log)"
    return 1
  fi
}
pair() {  # runs two stage commands (strings of arguments to `stage`) side by side
  # shellcheck disable=SC2086
  (stage $1) & a=$!
  # shellcheck disable=SC2086
  (stage $2) & b=$!
  st=0
  wait $a || st=1
  wait $b || st=1
  return $st
}

say "campaign: start (STOP_AFTER=${STOP_AFTER:-none})"
pair "predictor_1f predictor configs/train/predictor_1f_real.yaml $R/predictor_1f" \
     "predictor_2f predictor configs/train/predictor_2f_real.yaml $R/predictor_2f"
pair "regressor_male regressor configs/train/regressor_male_real.yaml $R/regressor_male" \
     "regressor_female regressor configs/train/regressor_female_real.yaml $R/regressor_female"
pair "regressor_male_ft regressor configs/train/regressor_male_ft_real.yaml $R/regressor_male_ft $R/regressor_male/checkpoints/last.pt" \
     "regressor_female_ft regressor configs/train/regressor_female_ft_real.yaml $R/regressor_female_ft $R/regressor_female/checkpoints/last.pt"
pair "predictor_1f_rollout predictor configs/train/predictor_1f_rollout_real.yaml $R/predictor_1f_rollout $R/predictor_1f/checkpoints/last.pt" \
     "predictor_2f_rollout predictor configs/train/predictor_2f_rollout_real.yaml $R/predictor_2f_rollout $R/predictor_2f/checkpoints/last.pt"
stage poseprior poseprior configs/train/poseprior_real.yaml $R/poseprior
stage policy policy configs/policy/policy_real.yaml $R/policy
if [ -n "${STOP_AFTER:-}" ] || [ -n "${NO_PACK:-}" ]; then
  say "campaign: not packing (STOP_AFTER or NO_PACK set)"
  exit 0
fi
TRAIN_DIR=$R scripts/pack-default-models.sh >> "$LOG" 2>&1
say "campaign: packed models/default from $R"
[ -f out/rooms/train7/rooms.json ] ||
  $G scene rooms --out out/rooms/train7 --count 20 --seed 7 --passage-width 0 >> "$LOG" 2>&1
stage policy_scene policy configs/policy/policy_scene.yaml out/train/policy_scene_margin
$G models half --in out/train/policy_scene_margin/checkpoints/last.pt \
  --out models/default/policy_scene.pt >> "$LOG" 2>&1
say "campaign: packed models/default/policy_scene.pt"
stage policy_500 policy configs/policy/policy_default_500.yaml out/train/policy_default_500 \
  models/default/policy.pt
stage policy_progress policy configs/policy/policy_progress.yaml out/train/policy_progress \
  out/train/policy_default_500/checkpoints/last.pt
$G models half --in out/train/policy_progress/checkpoints/last.pt \
  --out models/default/policy_progress.pt >> "$LOG" 2>&1
say "campaign: packed models/default/policy_progress.pt"
stage predictor_2f_contact predictor configs/train/predictor_2f_contact_real.yaml \
  out/train/contact/predictor_2f $R/predictor_2f/checkpoints/last.pt
# Stage 9: Table 1's policy (10) and policy (1) rows on the packed models themselves (the
# straight female regressor), the official 500 epochs each, side by side; packed as the
# candidates of configs/evaluate/control.yaml's policy rows. Stage 8's policy chain starts
# from the policy (10) one's half copy.
pair "policy_straight_500 policy configs/policy/policy_straight_500.yaml out/train/policy_straight_500" \
     "policy_straight_alpha1_500 policy configs/policy/policy_straight_alpha1_500.yaml out/train/policy_straight_alpha1_500"
for p in policy_straight_500 policy_straight_alpha1_500; do
  $G models half --in out/train/$p/checkpoints/last.pt --out models/candidates/$p.pt >> "$LOG" 2>&1
done
say "campaign: packed models/candidates/policy_straight_500.pt and policy_straight_alpha1_500.pt"
stage policy_contact16 policy configs/policy/policy_contact16.yaml out/train/policy_contact16 \
  models/candidates/policy_straight_500.pt
stage policy_contact25 policy configs/policy/policy_contact25.yaml out/train/policy_contact25 \
  out/train/policy_contact16/checkpoints/last.pt
stage policy_contact25_c2 policy configs/policy/policy_contact25_c2.yaml \
  out/train/policy_contact25_c2 out/train/policy_contact25/checkpoints/last.pt
$G models half --in out/train/contact/predictor_2f/checkpoints/last.pt \
  --out models/default/predictor_2f_contact.pt >> "$LOG" 2>&1
stage policy_contact25_arrive policy configs/policy/policy_contact25_arrive.yaml \
  out/train/policy_contact25_arrive out/train/policy_contact25_c2/checkpoints/last.pt
$G models half --in out/train/policy_contact25_arrive/checkpoints/last.pt \
  --out out/train/policy_contact25_arrive/half.pt >> "$LOG" 2>&1
# The rest run starts from that half copy, on the packed contact-term predictor (over 0.5 m),
# then the contact reward 3 (the shipped row) from the half copy of the 0.5 m run. (The
# candidates models/candidates/policy_contact25_arrive.pt and policy_contact25_rest.pt, the
# latter over 0.75 m with configs/policy/policy_contact25_rest.yaml, are the chain of before,
# trained from stage 7's 500-epoch policy with the female regressor of before.)
stage policy_contact25_rest05 policy configs/policy/policy_contact25_rest05.yaml \
  out/train/policy_contact25_rest05 out/train/policy_contact25_arrive/half.pt
$G models half --in out/train/policy_contact25_rest05/checkpoints/last.pt \
  --out out/train/policy_contact25_rest05/half.pt >> "$LOG" 2>&1
stage policy_contact25_rest05_c3 policy configs/policy/policy_contact25_rest05_c3.yaml \
  out/train/policy_contact25_rest05_c3 out/train/policy_contact25_rest05/half.pt
$G models half --in out/train/policy_contact25_rest05_c3/checkpoints/last.pt \
  --out models/default/policy_contact25_rest05_c3.pt >> "$LOG" 2>&1
say "campaign: packed models/default/predictor_2f_contact.pt and policy_contact25_rest05_c3.pt"
