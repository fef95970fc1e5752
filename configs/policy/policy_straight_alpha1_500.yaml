# Table 1's policy (1) row on the shipped models (issue 30): policy_real.yaml's recipe
# (PPO as the official trainer, MPVAEPolicy_v0, alpha = 1, 48 episodes x 4 clones per epoch,
# discount 0.5) from scratch on the packed models of models/default (the straight female
# regressor), all of the official 500 epochs. Its best.pt by the convergence rule
# (ppo.patience: 50) would be epoch 78's; docs/benchmarks.md has both. Half copy:
# models/candidates/policy_straight_alpha1_500.pt (configs/evaluate/control.yaml's policy rows).
#   gamma train policy --config configs/policy/policy_straight_alpha1_500.yaml   (--resume continues)
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
synthesis: {reproj_factor: 0.5, blend_params: true, use_2frame: true}
env:
  area: 20            # [m] side of the square; bodies start at its centre
  goal_thresh: 0.75   # [m]
  max_depth: 60       # [primitives]
  clones: 4           # per episode (official 32)
  episodes: 48        # per epoch (official 8)
  betas_std: 1.0
  bonus_range: 10     # [m] L of the Eq. 9 bonus (official goal_disturb_sigma)
reward:               # Eq. 4: r = path + 0.5 ori + contact + vposer + goal
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 1.0
  weight_vposer: 1.0
  weight_goal: 1.0
model: {h_dim: 512, n_blocks: 2, min_logvar: -2.5, max_logvar: 2.5}
ppo:
  discount: 0.5       # official 0.99
  clip: 0.2
  kld_weight: 1.0     # alpha of Eq. 10: the "policy (1)" row of Table 1
  target_kl: 0.02
  stop_at_goal: false       # official: every clone runs all 60 primitives
  advantage_norm: per_step  # official calculate_aes
  passes: 3
  minibatch: 1024
  learning_rate: 3.0e-4
  num_epochs: 500
  save_every: 5
  seed: 0
output_dir: ../../out/train/policy_straight_alpha1_500
