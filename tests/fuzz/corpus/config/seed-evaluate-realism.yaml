# Needs outputs of earlier commands (out/data, out/train): see docs/training.md.
# Motion realism (paper 4.1, Fig. 3 top): 10 s of random motion from static poses of
# the held-out test split, per variant, scored with the contact score of Eq. 11 per
# primitive, next to the held-out real data through the same code.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../out/train/predictor_1f/checkpoints/last.pt
  predictor_2f: ../../out/train/predictor_2f/checkpoints/last.pt
  regressor_male: ../../out/train/regressor_male/checkpoints/last.pt
  regressor_female: ../../out/train/regressor_female/checkpoints/last.pt
  pose_prior: ../../out/train/poseprior/checkpoints/last.pt
start:
  source: dataset
  dataset: ../../out/data/prepared_synth/test.h5
  gender: random
num_sequences: 100      # per variant (the paper: 100 static poses per test set)
duration: 10            # [s]
batch: 100
seed: 0
real_data: ../../out/data/prepared_synth/test.h5
real_primitives: 2000
contact_markers: all    # all 67 markers, as the official code and Eq. 11; or: feet
output_dir: ../../out/evaluate/realism
variants:
  - name: ours-1f
    use_2frame: false
  - name: ours-2f
  - name: ours-reproj-2f        # seed = reprojected markers only
    reproj_factor: 1.0
  - name: ours-2f-noblend       # no first-frame parameter smoothing
    blend_params: false
  - name: ours-ro-1f
    predictor_1f: ../../out/train/predictor_1f_rollout/checkpoints/last.pt
    use_2frame: false
  - name: ours-ro-2f
    predictor_1f: ../../out/train/predictor_1f_rollout/checkpoints/last.pt
    predictor_2f: ../../out/train/predictor_2f_rollout/checkpoints/last.pt
