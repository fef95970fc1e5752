# Needs outputs of earlier commands (out/data): see docs/training.md.
# Pose prior: a VAE over the 63 body-pose numbers (VPoser's role in GAMMA).
data:
  train: ../../out/data/prepared_synth/train.h5
  val: ../../out/data/prepared_synth/val.h5
output_dir: ../../out/train/poseprior
model:
  h_dim: 512
  z_dim: 32
loss:
  weight_kld: 0.005
optim:
  learning_rate: 1.0e-3
  batch_size: 64       # [primitives of 10 frames = 640 poses]
  num_epochs: 100
  num_epochs_fix: 20
  grad_clip: 0
  save_every: 10
  seed: 0
