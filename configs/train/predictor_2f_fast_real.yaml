# Needs outputs of earlier commands (out/data): scripts/prepare-real.sh (docs/training.md).
# Issue 30's rebalancing lever: predictor_2f_real.yaml with every training primitive whose pelvis
# moves at least 1.8 m/s over its window drawn 3 times per epoch (the runs are rare among the
# generated windows: p90 1.64 against 2.50 m/s real). Measured: no faster than without it
# (docs/training.md, "Levers tried").
# Marker predictor, 2-frame model, from scratch (official MPVAE_2frame_v2).
# On the Bandai-Namco datasets 1+2 (scripts/prepare-real.sh), both genders; CC BY-NC 4.0 data.
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
  fast_speed: 1.8     # [m/s] rows at least this fast ...
  fast_repeat: 3      # ... drawn this many times per epoch
output_dir: ../../out/train/fast/predictor_2f
model:
  t_his: 2          # [frames] seed length; t_pred = 10 - t_his
  h_dim: 256
  z_dim: 128
  residual: true
loss:
  weight_rec: 1.0
  weight_td: 3.0
  weight_kld: 1.0
  robust_kld: true
rollout:
  enabled: false
optim:
  learning_rate: 5.0e-4
  batch_size: 64       # [primitives]
  # Official 300 (60 constant). About 23,000 primitives per epoch here, 18x the Bandai-1
  # example: 40 epochs are 2.6x the updates of that example's 300 and fit a session on
  # 2 cores (docs/training.md, "The real-mocap defaults").
  num_epochs: 40
  num_epochs_fix: 10   # constant learning rate, then linear decay
  grad_clip: 0         # 0 = off
  save_every: 5
  seed: 0
