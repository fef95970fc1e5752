# Needs outputs of earlier commands (out/data): see docs/training.md.
# Marker predictor, 1-frame model, from scratch (official MPVAE_1frame_v2).
# On the Bandai-Namco real mocap (scripts/prepare-bandai.sh: 1,214 training primitives).
data:
  train: ../../out/data/prepared_bandai/train.h5
  val: ../../out/data/prepared_bandai/val.h5
output_dir: ../../out/train/bandai/predictor_1f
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
optim:
  learning_rate: 5.0e-4
  batch_size: 64       # [primitives]
  num_epochs: 300
  num_epochs_fix: 60   # constant learning rate, then linear decay
  grad_clip: 0         # 0 = off
  save_every: 30
  seed: 0
