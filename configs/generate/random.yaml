# Random long-term motion from pose-prior start poses (paper 4.1), no search.
# Models: the ones `docs/training.md` trains into out/train.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../out/train/predictor_1f_rollout/checkpoints/last.pt
  predictor_2f: ../../out/train/predictor_2f_rollout/checkpoints/last.pt
  regressor_male: ../../out/train/regressor_male/checkpoints/last.pt
  regressor_female: ../../out/train/regressor_female/checkpoints/last.pt
  pose_prior: ../../out/train/poseprior/checkpoints/last.pt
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
  dataset: ../../out/data/prepared_synth/test.h5
  gender: random
  betas_std: 1.0
  spacing: 3.0          # [m]
num_sequences: 4
duration: 10            # [s]
batch: 128              # [bodies] generated together
seed: 0
output_dir: ../../out/generate/random
write: {npz: true, details: true, glb: true}
