# Needs outputs of earlier commands (out/train): see docs/training.md.
# Table-1 protocol on near goals (1-2 m, 12 primitives), for the quick policy training of
# configs/policy/policy_near.yaml: 48 character-goal pairs, 16 clones each.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
env:
  goal_min: 1.0
  goal_max: 2.0
  goal_thresh: 0.75
  max_depth: 12
  clones: 16
  episodes: 48
seed: 5
output_dir: ../../out/evaluate/control_near
rows:
  - name: random z (no policy)
    latent: gaussian
  - name: policy_near, 4 epochs
    policy: ../../out/train/policy_near/checkpoints/epoch-0004.pt
  - name: policy_near, 12 epochs
    policy: ../../out/train/policy_near/checkpoints/last.pt
  - name: shipped policy (75 epochs, whole area)
    policy: ../../models/default/policy.pt
