# Issue 30's shipped row (scripts/train-defaults.sh, stage 8): policy_contact25_rest05.yaml's
# policy (the rest term graded over 0.5 m) continued 50 epochs with the contact reward three
# times the paper's weight, on the 2-frame predictor fine-tuned with the prior-contact term,
# with the floor anchor and no blending:
#   gamma train policy --config THIS --init-from ../../out/train/policy_contact25_rest05/half.pt
# (the half copy of that run's last.pt, `gamma models half`); models/default/
# policy_contact25_rest05_c3.pt is this run's half copy; Table 1 in
# configs/evaluate/control.yaml, its last row (docs/benchmarks.md).
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f_contact.pt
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
  weight_contact: 3.0   # three times the paper's: contact 0.97 on both pair sets
  weight_vposer: 1.0
  weight_goal: 1.0
  weight_progress: 2.0  # 1 m/s closing earns 0.8, 2.5 m/s the whole 2
  progress_speed: 2.5
  weight_arrive: 2.0    # exp(-v / 0.3 m/s) within 1 m of the goal: slow down there
  arrive_radius: 1.0
  arrive_speed: 0.3
  rest_radius: 0.5      # from within 0.5 m: rest pays, travel does not,
  rest_graded: true     # and more the nearer the goal (1 - d / 0.5)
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
output_dir: ../../out/train/policy_contact25_rest05_c3
