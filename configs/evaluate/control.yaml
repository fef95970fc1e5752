# Table 1 (paper 4.2): 100 fixed character-goal pairs, 32 clones each, stop when one
# clone reaches the goal (0.75 m) or after 60 primitives.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../out/train/predictor_1f_rollout/checkpoints/last.pt
  predictor_2f: ../../out/train/predictor_2f_rollout/checkpoints/last.pt
  regressor_male: ../../out/train/regressor_male/checkpoints/last.pt
  regressor_female: ../../out/train/regressor_female/checkpoints/last.pt
  pose_prior: ../../out/train/poseprior/checkpoints/last.pt
env:
  area: 20
  goal_thresh: 0.75
  max_depth: 60
  clones: 32
  episodes: 100       # character-goal pairs
search:               # cost of the top-K rows: contact (floor, skating) and goal distance
  weight_floor: 1.0
  weight_skate: 1.0
  weight_goal: 0.05
  weight_facing: 0.1
batch_episodes: 10
seed: 0
output_dir: ../../out/evaluate/control
rows:
  - name: random z (no policy)
    latent: gaussian
  - name: policy (10)
    policy: ../../out/train/policy/checkpoints/last.pt
  - name: policy (1)
    policy: ../../out/train/policy_alpha1/checkpoints/last.pt
  - name: policy (10) + top 1
    policy: ../../out/train/policy/checkpoints/last.pt
    keep: 1
  - name: policy (10) + top 4
    policy: ../../out/train/policy/checkpoints/last.pt
    keep: 4
