#!/usr/bin/env bash
# Copies the trained checkpoints (docs/training.md) into models/default/ in half
# precision, without optimizer state: the models the README's main job ships with.
# TRAIN_DIR picks the training folder (default out/train; the real-mocap campaign of
# scripts/train-defaults.sh uses out/train/real). Each file is written to a temporary name
# and renamed, so an interrupted pack leaves whole files.
set -euo pipefail
cd "$(dirname "$0")/.."
G=build/gamma
T=${TRAIN_DIR:-out/train}
D=${DEST:-models/default}  # another folder to stage a pack for evaluation first
mkdir -p "$D"
$G models half --in $T/predictor_1f_rollout/checkpoints/last.pt --out "$D"/predictor_1f.pt
$G models half --in $T/predictor_2f_rollout/checkpoints/last.pt --out "$D"/predictor_2f.pt
# Regressors: the fine-tuned second stage when the campaign ran it (real mocap), else the
# first (the procedural recipe has one stage).
for g in male female; do
  r=$T/regressor_$g
  [ -f "${r}_ft/checkpoints/last.pt" ] && r=${r}_ft
  echo "pack: regressor_$g from $r"
  $G models half --in "$r"/checkpoints/last.pt --out "$D"/regressor_$g.pt
done
$G models half --in $T/poseprior/checkpoints/last.pt --out "$D"/pose_prior.pt
$G models half --in $T/policy/checkpoints/last.pt --out "$D"/policy.pt
du -ch "$D"/*.pt | tail -1
