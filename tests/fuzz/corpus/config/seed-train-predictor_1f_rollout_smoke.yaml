# Needs outputs of earlier commands (out/smoke): see docs/training.md.
# Smoke rollout fine-tuning; start with --init-from out/smoke/predictor_1f/checkpoints/last.pt
data:
  train: ../../out/smoke/prepared/train.h5
  val: ../../out/smoke/prepared/val.h5
output_dir: ../../out/smoke/predictor_1f_rollout
model: {t_his: 1, h_dim: 48, z_dim: 8, residual: true}
rollout: {enabled: true, max_rollout: 4}
optim: {learning_rate: 2.0e-3, batch_size: 2, num_epochs: 3, num_epochs_fix: 1, save_every: 3, seed: 1}
