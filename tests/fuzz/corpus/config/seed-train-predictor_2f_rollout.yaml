# Needs outputs of earlier commands (out/data): see docs/training.md.
# Marker predictor, 2-frame model, rollout fine-tuning (official MPVAE_2frame_v4).
# Start it from the from-scratch model:
#   gamma train predictor --config configs/train/predictor_2f_rollout.yaml \
#       --init-from out/train/predictor_2f/checkpoints/last.pt
data:
  train: ../../out/data/prepared_synth/train.h5   # reads the 100-frame clips
  val: ../../out/data/prepared_synth/val.h5
output_dir: ../../out/train/predictor_2f_rollout
model:
  t_his: 2
  h_dim: 256
  z_dim: 128
  residual: true
loss:
  weight_rec: 1.0
  weight_td: 3.0
  weight_kld: 1.0
  robust_kld: true
rollout:
  enabled: true
  max_rollout: 8       # [primitives] chained per clip
optim:
  learning_rate: 5.0e-4
  batch_size: 128      # [clips]
  num_epochs: 200
  num_epochs_fix: 100
  grad_clip: 0
  save_every: 100
  seed: 0
