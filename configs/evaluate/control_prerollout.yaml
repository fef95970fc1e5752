# Table 1 (issue 30) for policies with the progress reward on the 2-frame predictor before
# rollout fine-tuning (stage 1 of configs/train/predictor_2f_real.yaml, 40 epochs), with the
# floor anchor and no blending, as they were trained. The candidates are half-precision
# copies (`gamma models half`) of out/train/real/predictor_2f/checkpoints/last.pt and of
# out/train/policy_pre16 (configs/policy/policy_progress.yaml with those models, full at
# 1.6 m/s, 100 epochs --init-from models/candidates/policy_500.pt); docs/benchmarks.md.
# The shipped 100 pairs (seed 0; `seed: 1` for the second set).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/candidates/predictor_2f_prerollout.pt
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
output_dir: ../../out/evaluate/control_prerollout
rows:
  - name: policy (10) + progress 1.6 m/s, pre-rollout predictor
    policy: ../../models/candidates/policy_pre16.pt
  - name: ... top 1
    policy: ../../models/candidates/policy_pre16.pt
    keep: 1
  - name: ... top 4
    policy: ../../models/candidates/policy_pre16.pt
    keep: 4
