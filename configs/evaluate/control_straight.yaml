# Table 1's policy rows with policies trained on the shipped models themselves (the straight
# female regressor; issue 30): policy (10) and policy (1) through the official 500 epochs
# (configs/policy/policy_straight_500.yaml, policy_straight_alpha1_500.yaml; the candidates
# are their half copies), with the top-1 and top-4 searches, on the shipped 100 pairs (seed
# 0; `seed: 1` for the second set). docs/benchmarks.md, "The policies trained again on the
# straight regressor". The random-z and g-CVAE rows: control_policy500.yaml, control_gcvae.yaml.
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
output_dir: ../../out/evaluate/control_straight
rows:
  - name: policy (10), 500 epochs, straight regressor
    policy: ../../models/candidates/policy_straight_500.pt
  - name: policy (1), 500 epochs, straight regressor
    policy: ../../models/candidates/policy_straight_alpha1_500.pt
  - name: policy (10), 500 epochs, straight regressor + top 1
    policy: ../../models/candidates/policy_straight_500.pt
    keep: 1
  - name: policy (10), 500 epochs, straight regressor + top 4
    policy: ../../models/candidates/policy_straight_500.pt
    keep: 4
