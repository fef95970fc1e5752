# Needs outputs of earlier commands (out/smoke): see docs/training.md.
data:
  train: ../../out/smoke/prepared/train.h5
  val: ../../out/smoke/prepared/val.h5
output_dir: ../../out/smoke/poseprior
model: {h_dim: 64, z_dim: 8}
optim: {learning_rate: 1.0e-3, batch_size: 8, num_epochs: 6, num_epochs_fix: 3, save_every: 6, seed: 0}
