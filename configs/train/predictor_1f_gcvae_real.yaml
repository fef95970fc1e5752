# Needs outputs of earlier commands (out/data): see docs/training.md.
# g-CVAE baseline of Table 1 on the real mocap, 1-frame model: the marker predictor whose seed
# encoder also reads the Eq. 3 goal features (configs/train/predictor_1f_gcvae.yaml, docs/training.md).
# On the Bandai-Namco datasets 1+2 (scripts/prepare-real.sh), both genders; CC BY-NC 4.0 data.
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
output_dir: ../../out/train/real/predictor_1f_gcvae
model:
  t_his: 1          # [frames] seed length; t_pred = 10 - t_his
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
goal:
  enabled: true
  max_distance: 10   # [m] goals at U(future pelvis distance, 10 m) along its ray
optim:
  learning_rate: 5.0e-4
  batch_size: 64       # [primitives]
  # Official 300 (60 constant); the schedule of the real-mocap defaults (predictor_*_real.yaml),
  # so that the g-CVAE row of Table 1 compares with the shipped predictors (issue 30).
  num_epochs: 40
  num_epochs_fix: 10   # constant learning rate, then linear decay
  grad_clip: 0         # 0 = off
  save_every: 5
  seed: 0
