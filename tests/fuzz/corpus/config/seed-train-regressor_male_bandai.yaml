# Needs outputs of earlier commands (out/data): see docs/training.md.
# Body regressor, male (official MoshRegressor_v3_male).
# On the Bandai-Namco real mocap (scripts/prepare-bandai.sh: 1,214 training primitives).
data:
  train: ../../out/data/prepared_bandai/train.h5
  val: ../../out/data/prepared_bandai/val.h5
body:
  model_dir: ../../models/synthetic
gender: male
output_dir: ../../out/train/bandai/regressor_male
model:
  h_dim: 128
  n_blocks: 10
  n_recur: 3
loss:
  weight_rec: 1.0
  weight_hand: 0.01
optim:
  learning_rate: 3.0e-4
  batch_size: 16       # [primitives of 10 frames]
  num_epochs: 100
  num_epochs_fix: 20
  grad_clip: 0
  save_every: 10
  seed: 0
