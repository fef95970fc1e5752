# Needs outputs of earlier commands (out/data): see docs/training.md.
# Body regressor, female (official MoshRegressor_v3_female).
# On the Bandai-Namco datasets 1+2 (scripts/prepare-real.sh); CC BY-NC 4.0 data.
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
body:
  model_dir: ../../models/synthetic
gender: female
output_dir: ../../out/train/real/regressor_female
model:
  h_dim: 128
  n_blocks: 10
  n_recur: 3
loss:
  weight_rec: 1.0
  weight_hand: 0.01
  weight_pose: 1.0     # ours: the data's joint rotations, or the left shin turns half round
                       # (docs/benchmarks.md); stage 2 (_ft) goes on without it
optim:
  learning_rate: 3.0e-4
  batch_size: 16       # [primitives of 10 frames]
  # Official 100 (20 constant); about 12,000 primitives of this gender per epoch, so 20
  # epochs are about twice the updates of the shipped procedural regressor's 100.
  num_epochs: 20
  num_epochs_fix: 5
  grad_clip: 0
  save_every: 2
  seed: 0
