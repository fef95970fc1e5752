# Needs outputs of earlier commands (out/smoke): see docs/training.md.
# Smoke training (seconds) on configs/data/prepare_smoke.yaml; the tests use these values.
data:
  train: ../../out/smoke/prepared/train.h5
  val: ../../out/smoke/prepared/val.h5
output_dir: ../../out/smoke/predictor_2f
model: {t_his: 2, h_dim: 48, z_dim: 8, residual: true}
optim: {learning_rate: 2.0e-3, batch_size: 16, num_epochs: 6, num_epochs_fix: 3, save_every: 3, seed: 1}
