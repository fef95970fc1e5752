# Needs outputs of earlier commands (out/train): see docs/training.md.
# As policy.yaml with alpha = 1 (Table 1, "policy (1)"): 20 x 20 m area,
# 8 episodes x 32 clones per epoch, at most 60 primitives.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../out/train/predictor_1f_rollout/checkpoints/last.pt
  predictor_2f: ../../out/train/predictor_2f_rollout/checkpoints/last.pt
  regressor_male: ../../out/train/regressor_male/checkpoints/last.pt
  regressor_female: ../../out/train/regressor_female/checkpoints/last.pt
  pose_prior: ../../out/train/poseprior/checkpoints/last.pt
synthesis: {reproj_factor: 0.5, blend_params: true, use_2frame: true}
env:
  area: 20            # [m] side of the square; bodies start at its centre
  goal_thresh: 0.75   # [m]
  max_depth: 60       # [primitives]
  clones: 32
  episodes: 8         # per epoch
  betas_std: 1.0
reward:               # Eq. 4: r = path + 0.5 ori + contact + vposer + goal
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 1.0
  weight_vposer: 1.0
  weight_goal: 1.0
model: {h_dim: 512, n_blocks: 2, min_logvar: -2.5, max_logvar: 2.5}
ppo:
  discount: 0.99
  clip: 0.2
  kld_weight: 1.0     # alpha of Eq. 10 (the "policy (1)" row of Table 1)
  target_kl: 0.02
  passes: 3
  minibatch: 1024
  learning_rate: 3.0e-4
  num_epochs: 500
  save_every: 25
  seed: 0
output_dir: ../../out/train/policy_alpha1
