# Table 1 (issue 30) for the policy with the progress reward (reward.weight_progress, ours:
# it pays for the closing speed on the goal) beside the 500-epoch policy it continued from.
# Both in half precision in models/candidates (`gamma models half` of the checkpoints of
# configs/policy/policy_default_500.yaml and configs/policy/policy_progress.yaml, the latter
# continued from the former: --init-from out/train/policy_default_500/checkpoints/last.pt);
# the shipped 100 pairs (seed 0; `seed: 1` for the second set). Add `env: {goal_thresh:
# 0.2}` for DIMOS's threshold.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
env:
  area: 20
  goal_thresh: 0.75
  max_depth: 60
  clones: 32
  episodes: 100
search:
  weight_floor: 1.0
  weight_skate: 1.0
  weight_goal: 0.05
  weight_facing: 0.1
batch_episodes: 10
seed: 0
output_dir: ../../out/evaluate/control_progress_half
rows:
  - name: policy (10), 500 epochs
    policy: ../../models/candidates/policy_500.pt
  - name: policy (10) + progress
    policy: ../../models/default/policy_progress.pt
  - name: policy (10) + progress, top 1
    policy: ../../models/default/policy_progress.pt
    keep: 1
  - name: policy (10) + progress, top 4
    policy: ../../models/default/policy_progress.pt
    keep: 4
