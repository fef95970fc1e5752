#!/usr/bin/env bash
# Copies the trained checkpoints (docs/training.md) into models/default/ in half
# precision, without optimizer state: the models the README's main job ships with.
set -euo pipefail
cd "$(dirname "$0")/.."
G=build/gamma
mkdir -p models/default
$G models half --in out/train/predictor_1f_rollout/checkpoints/last.pt --out models/default/predictor_1f.pt
$G models half --in out/train/predictor_2f_rollout/checkpoints/last.pt --out models/default/predictor_2f.pt
$G models half --in out/train/regressor_male/checkpoints/last.pt --out models/default/regressor_male.pt
$G models half --in out/train/regressor_female/checkpoints/last.pt --out models/default/regressor_female.pt
$G models half --in out/train/poseprior/checkpoints/last.pt --out models/default/pose_prior.pt
$G models half --in out/train/policy/checkpoints/last.pt --out models/default/policy.pt
du -ch models/default/*.pt | tail -1
