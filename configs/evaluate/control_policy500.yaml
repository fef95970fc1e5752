# Table 1 (paper 4.2) for the policy trained to the official 500 epochs on the shipped
# models (models/candidates/policy_500.pt, the half-precision copy of `gamma train policy
# --config configs/policy/policy_default_500.yaml --init-from models/default/policy.pt`),
# beside the shipped one (60 epochs): the 100 character-goal pairs of
# control.yaml, 32 clones each, stop at 0.75 m or after 60 primitives. Another seed:
# change `seed:`; DIMOS's threshold: env.goal_thresh 0.2.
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
output_dir: ../../out/evaluate/control_policy500
rows:
  - name: random z (no policy)
    latent: gaussian
  - name: policy (10), 60 epochs (shipped)
    policy: ../../models/default/policy.pt
  - name: policy (10), 500 epochs
    policy: ../../models/candidates/policy_500.pt
  - name: policy (10), 500 epochs + top 1
    policy: ../../models/candidates/policy_500.pt
    keep: 1
  - name: policy (10), 500 epochs + top 4
    policy: ../../models/candidates/policy_500.pt
    keep: 4
