# Table 1 (paper 4.2): 100 fixed character-goal pairs, 32 clones each, stop when one
# clone reaches the goal (0.75 m) or after 60 primitives.
body:
  model_dir: ../../models/synthetic
models:                 # the shipped defaults (docs/training.md)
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
  # The paper's rows on the shipped models. g-CVAE: the goal-conditioned marker predictors
  # (configs/train/predictor_{1f,2f}_gcvae_real.yaml; docs/training.md) with
  # z ~ N(0, I), no policy.
  - name: random z (no policy)
    latent: gaussian
  - name: g-CVAE
    latent: gaussian
    predictor_1f: ../../models/candidates/predictor_1f_gcvae.pt
    predictor_2f: ../../models/candidates/predictor_2f_gcvae.pt
  # Policies (1) and (10): PPO on the packed models, the official 500 epochs each
  # (scripts/train-defaults.sh, stage 9; configs/policy/policy_straight_alpha1_500.yaml and
  # policy_straight_500.yaml). The populations keep models/default/policy.pt (60 epochs).
  - name: policy (1)
    policy: ../../models/candidates/policy_straight_alpha1_500.pt
  - name: policy (10)
    policy: ../../models/candidates/policy_straight_500.pt
  - name: policy (10) + top 1
    policy: ../../models/candidates/policy_straight_500.pt
    keep: 1
  - name: policy (10) + top 4
    policy: ../../models/candidates/policy_straight_500.pt
    keep: 4
  # Ours (issue 30): the progress policy (10) with the arrive and rest rewards and the contact
  # reward three times the paper's, on the 2-frame predictor fine-tuned with the prior-contact
  # term, both trained with the floor anchor (scripts/train-defaults.sh, stage 8;
  # docs/benchmarks.md, "The row that beats every paper row at once").
  - name: policy (10) + progress + arrive + rest + contact 3, contact-term predictor, + top 1
    predictor_2f: ../../models/default/predictor_2f_contact.pt
    policy: ../../models/default/policy_contact25_rest05_c3.pt
    keep: 1
    synthesis: {floor_anchor: true}
