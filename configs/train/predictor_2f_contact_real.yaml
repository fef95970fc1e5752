# Needs outputs of earlier commands (out/data, out/train/real/predictor_2f): docs/training.md.
# Issue 30's prior-contact lever (ours, not the paper's): the stage-1 2-frame predictor of
# predictor_2f_real.yaml fine-tuned 10 epochs with loss.weight_contact, 1 - the Eq. 11
# contact score of the motion decoded from latents of N(0, 4 I), so that the latents a
# policy picks plant a foot:
#   gamma train predictor --config configs/train/predictor_2f_contact_real.yaml \
#     --init-from out/train/real/predictor_2f/checkpoints/last.pt
# About 6 minutes on one core; models/default/predictor_2f_contact.pt is its half copy.
# From scratch the term swamps the young reconstruction (docs/training.md, "Levers tried").
data:
  train: ../../out/data/prepared_real/train.h5
  val: ../../out/data/prepared_real/val.h5
output_dir: ../../out/train/contact/predictor_2f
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
  weight_contact: 0.2
  contact_latent_std: 2.0  # [std-devs] the term's latents (1 measured too: 1-2 more Table-1 steps)
rollout:
  enabled: false
optim:
  learning_rate: 1.0e-4   # a fifth of the first stage's: a converged model, fresh Adam
  batch_size: 64       # [primitives]
  num_epochs: 10
  num_epochs_fix: 5   # constant learning rate, then linear decay
  grad_clip: 0         # 0 = off
  save_every: 2
  seed: 0
