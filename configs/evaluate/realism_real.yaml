# Needs outputs of earlier commands (out/data): see docs/training.md.
# Issue 15: realism of the shipped default models (models/default, trained on real mocap by
# scripts/train-defaults.sh) against the held-out real test styles of scripts/prepare-real.sh
# (dataset-2 masculine, dataset-1 proud and masculinity; both genders, varied shapes):
# contact (Eq. 11, foot markers), skating ratio, jerk, the pelvis-speed distribution per
# 10-frame window and run persistence (running windows followed by another, run_speed),
# real vs generated from the test clips' static poses. For the figures of other models,
# point `models:` at them (docs/benchmarks.md lists both).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
start:
  source: dataset
  dataset: ../../out/data/prepared_real/test.h5
  gender: random
num_sequences: 64       # per variant
duration: 10            # [s]
batch: 64
seed: 0
real_data: ../../out/data/prepared_real/test.h5
real_primitives: 6090   # all of the test split
contact_markers: feet   # Eq. 11 on the six foot markers (all 67 saturates, docs/benchmarks.md)
output_dir: ../../out/evaluate/realism_real
variants:
  - name: default-2f        # 1-frame model for the first primitive, then 2-frame; no search
  - name: default-2f-blend  # with the official first-frame parameter smoothing
    blend_params: true
  - name: default-2f-feet16 # greedy search, 16 candidates per primitive, foot-marker cost
    search: {children: 16, contact_markers: feet}
