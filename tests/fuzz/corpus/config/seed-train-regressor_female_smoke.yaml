# Needs outputs of earlier commands (out/smoke): see docs/training.md.
data:
  train: ../../out/smoke/prepared/train.h5
  val: ../../out/smoke/prepared/val.h5
body:
  model_dir: ../../models/synthetic
gender: female
output_dir: ../../out/smoke/regressor_female
model: {h_dim: 128, n_blocks: 3, n_recur: 3}
optim: {learning_rate: 1.0e-3, batch_size: 8, num_epochs: 40, num_epochs_fix: 30, save_every: 40, seed: 0}
