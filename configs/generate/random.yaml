# Random long-term motion from pose-prior start poses (paper 4.1), no search.
# Models: the shipped defaults (models/default); point them at out/train/... checkpoints
# to generate with models you trained (docs/training.md).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
synthesis:
  reproj_factor: 0.5    # [-] weight of reprojected markers in the next seed
  blend_params: false   # the official first-frame smoothing adds skating here (docs/inference.md)
  use_2frame: true
  floor_anchor: true    # not in the paper: no vertical drift over minutes (docs/inference.md)
search:
  children: 1           # 1 = no search; e.g. 32 with keep 1 for the greedy search
  keep: 1
start:
  source: pose_prior    # or: dataset (static poses of a held-out split)
  # dataset: ../../out/data/prepared_synth/test.h5   # with source: dataset (after data prepare)
  gender: random
  betas_std: 1.0
  spacing: 3.0          # [m]
num_sequences: 4
duration: 10            # [s]
batch: 128              # [bodies] generated together
seed: 0
output_dir: ../../out/generate/random
write: {npz: true, details: true, glb: true}
