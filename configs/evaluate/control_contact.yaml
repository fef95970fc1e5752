# Table 1 (issue 30) for the progress policies on the 2-frame predictor fine-tuned with the
# prior-contact term (configs/train/predictor_2f_contact_real.yaml), with the floor anchor and
# no blending, as they were trained. The candidates are half-precision copies (`gamma models
# half`) of that predictor and of the policies of configs/policy/policy_contact16.yaml (1.6
# m/s, 100 epochs from models/candidates/policy_500.pt) and policy_contact25.yaml (2.5 m/s,
# 100 more); docs/benchmarks.md. The shipped 100 pairs (seed 0; `seed: 1` for the second set).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f_contact.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
synthesis: {reproj_factor: 0.5, blend_params: false, use_2frame: true, floor_anchor: true}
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
output_dir: ../../out/evaluate/control_contact
rows:
  - name: policy (10) + progress 1.6 m/s, contact-term predictor
    policy: ../../models/candidates/policy_contact16.pt
  - name: ... top 1
    policy: ../../models/candidates/policy_contact16.pt
    keep: 1
  - name: ... top 4
    policy: ../../models/candidates/policy_contact16.pt
    keep: 4
  - name: policy (10) + progress 2.5 m/s, contact-term predictor
    policy: ../../models/candidates/policy_contact25.pt
  - name: ... top 1
    policy: ../../models/candidates/policy_contact25.pt
    keep: 1
  - name: ... top 4
    policy: ../../models/candidates/policy_contact25.pt
    keep: 4
  - name: policy (10) + progress 2.5 m/s, contact reward 2, contact-term predictor
    policy: ../../models/candidates/policy_contact25_c2.pt
  - name: ... top 1
    policy: ../../models/candidates/policy_contact25_c2.pt
    keep: 1
  - name: ... top 4
    policy: ../../models/candidates/policy_contact25_c2.pt
    keep: 4
  - name: policy (10) + progress 2.5 m/s, contact reward 2, arrive reward 2, contact-term predictor
    policy: ../../models/candidates/policy_contact25_arrive.pt
  - name: ... top 1
    policy: ../../models/candidates/policy_contact25_arrive.pt
    keep: 1
  - name: ... top 4
    policy: ../../models/candidates/policy_contact25_arrive.pt
    keep: 4
  - name: policy (10) + progress 2.5 m/s, contact reward 2, arrive, rest over 0.75 m, contact-term predictor, + top 1
    policy: ../../models/candidates/policy_contact25_rest.pt
    keep: 1
  - name: ... rest over 0.5 m, contact reward 3 (the shipped row), + top 1
    policy: ../../models/default/policy_contact25_rest05_c3.pt
    keep: 1
