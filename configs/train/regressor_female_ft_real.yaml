# Needs outputs of earlier commands (out/data): see docs/training.md.
# Body regressor (female), second stage of the real-mocap campaign (issue 15): from the 20-epoch
# regressor_female_real.yaml weights, 40 more epochs at half the learning rate; the validation
# marker error kept falling (male 19.2 -> 13.0 mm; female, after its stage 1 with the pose term,
# 31.8 -> 12.6 mm; docs/training.md).
#   gamma train regressor --config configs/train/regressor_female_ft_real.yaml \
#       --init-from out/train/real/regressor_female/checkpoints/last.pt
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
body:
  model_dir: ../../models/synthetic
gender: female
output_dir: ../../out/train/real/regressor_female_ft
model:
  h_dim: 128
  n_blocks: 10
  n_recur: 3
loss:
  weight_rec: 1.0
  weight_hand: 0.01
optim:
  learning_rate: 1.5e-4
  batch_size: 16       # [primitives of 10 frames]
  num_epochs: 40
  num_epochs_fix: 5
  grad_clip: 0
  save_every: 2
  seed: 0
