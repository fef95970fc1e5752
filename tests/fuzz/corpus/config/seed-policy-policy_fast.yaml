# Goal-reaching latent policy, the faster recipe (docs/benchmarks.md, Table 1): the
# official network, rewards, area and 60-primitive episodes, but 48 episodes x 4 clones per
# epoch instead of 8 x 32 (more goal directions per update) and discount 0.5 instead of
# 0.99 (measured to learn faster; likely because the critic sees no time-to-go).
# Trains on the shipped models; alpha = 10.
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
  clones: 4           # per episode
  episodes: 48        # per epoch
  betas_std: 1.0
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
  kld_weight: 10.0    # alpha of Eq. 10
  target_kl: 0.02
  passes: 3
  minibatch: 1024
  learning_rate: 3.0e-4
  num_epochs: 100
  save_every: 10
  seed: 0
output_dir: ../../out/train/policy_fast
