# Needs outputs of earlier commands (out/train/contact/predictor_2f): docs/training.md.
# Issue 30's shipped row (scripts/train-defaults.sh, stage 8): policy_contact25_c2.yaml's
# policy continued 50 epochs with the arrive reward (reward.weight_arrive, ours: pay for
# coming to rest near the goal), on the 2-frame predictor fine-tuned with the prior-contact
# term, with the floor anchor and no blending:
#   gamma train policy --config THIS --init-from out/train/policy_contact25_c2/checkpoints/last.pt
# Its half copy starts policy_contact25_rest05.yaml (models/candidates/
# policy_contact25_arrive.pt is the one of the chain of before, docs/benchmarks.md).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../out/train/contact/predictor_2f/checkpoints/last.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
synthesis: {reproj_factor: 0.5, blend_params: false, use_2frame: true, floor_anchor: true}
env:
  area: 20            # [m] side of the square; bodies start at its centre
  goal_thresh: 0.75   # [m]
  max_depth: 60       # [primitives]
  clones: 4           # per episode (official 32)
  episodes: 48        # per epoch (official 8)
  betas_std: 1.0
  bonus_range: 10     # [m] L of the Eq. 9 bonus (official goal_disturb_sigma)
reward:               # Eq. 4: r = path + 0.5 ori + contact + vposer + goal, + progress
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 2.0   # twice the paper's: the fast latents slide with 1
  weight_vposer: 1.0
  weight_goal: 1.0
  weight_progress: 2.0  # 1 m/s closing earns 0.8, 2.5 m/s the whole 2
  progress_speed: 2.5
  weight_arrive: 2.0    # exp(-v / 0.3 m/s) within 1 m of the goal: slow down there
  arrive_radius: 1.0
  arrive_speed: 0.3
model: {h_dim: 512, n_blocks: 2, min_logvar: -2.5, max_logvar: 2.5}
ppo:
  discount: 0.5       # official 0.99
  clip: 0.2
  kld_weight: 10.0    # alpha of Eq. 10
  target_kl: 0.02
  stop_at_goal: false       # official: every clone runs all 60 primitives
  advantage_norm: per_step  # official calculate_aes
  passes: 3
  minibatch: 1024
  learning_rate: 3.0e-4
  num_epochs: 50
  save_every: 5
  seed: 0
output_dir: ../../out/train/policy_contact25_arrive
