# Needs outputs of earlier commands (out/data): see docs/training.md.
# Pose prior: a VAE over the 63 body-pose numbers (VPoser's role in GAMMA).
# On the Bandai-Namco datasets 1+2 (scripts/prepare-real.sh); CC BY-NC 4.0 data.
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
output_dir: ../../out/train/real/poseprior
model:
  h_dim: 512
  z_dim: 32
loss:
  weight_kld: 0.005
optim:
  learning_rate: 1.0e-3
  batch_size: 64       # [primitives of 10 frames = 640 poses]
  # Official VPoser schedule does not apply (it is our stand-in); 20 epochs of about
  # 230,000 poses each.
  num_epochs: 20
  num_epochs_fix: 5
  grad_clip: 0
  save_every: 5
  seed: 0
