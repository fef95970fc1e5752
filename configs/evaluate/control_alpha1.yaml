# Table 1's "policy (1)" row (issue 30): the policy trained with alpha = 1 on the shipped models
# (configs/policy/policy_default_alpha1.yaml; its checkpoint of epoch 340, the last before its
# training collapsed, docs/benchmarks.md; the candidate is its half copy) beside the shipped
# policy (10), on the shipped 100 pairs (seed 0; `seed: 1` for the second set).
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
output_dir: ../../out/evaluate/control_alpha1
rows:
  - name: policy (10), 60 epochs (shipped)
    policy: ../../models/default/policy.pt
  - name: policy (1), 340 epochs
    policy: ../../models/candidates/policy_alpha1_340.pt
