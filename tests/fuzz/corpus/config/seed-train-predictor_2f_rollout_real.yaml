# Needs outputs of earlier commands (out/data): see docs/training.md.
# Marker predictor, 2-frame model, rollout fine-tuning (official MPVAE_2frame_v4).
# On the Bandai-Namco datasets 1+2 (scripts/prepare-real.sh), both genders; CC BY-NC 4.0 data.
# Start it from the from-scratch model:
#   gamma train predictor --config configs/train/predictor_2f_rollout_real.yaml \
#       --init-from out/train/real/predictor_2f/checkpoints/last.pt
data:
  train: ../../out/data/prepared_real/train.h5   # reads the 100-frame clips
  val: ../../out/data/prepared_real/val.h5
output_dir: ../../out/train/real/predictor_2f_rollout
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
  # Official 200 (100 constant); each epoch chains 8 windows over 1,786 clips (14 batches).
  # 30 epochs of about 15 s each (docs/training.md).
  num_epochs: 30
  num_epochs_fix: 10
  grad_clip: 0
  save_every: 1
  seed: 0
