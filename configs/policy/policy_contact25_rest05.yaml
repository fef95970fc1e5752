# A step of issue 30's shipped row (scripts/train-defaults.sh, stage 8): the arrive policy
# (policy_contact25_arrive.yaml, the half copy of its run) continued 100 epochs with the rest
# term (reward.rest_radius, ours) graded over 0.5 m: a primitive that starts within 0.5 m of
# the goal earns exp(-v / arrive_speed), scaled by 1 - d / 0.5, in place of the path and
# progress terms (policy_contact25_rest.yaml: the same over 0.75 m). Then
# policy_contact25_rest05_c3.yaml.
#   gamma train policy --config THIS --init-from ../../out/train/policy_contact25_arrive/half.pt
# (the half copy of that run's last.pt, `gamma models half`; the chain of before, with the
# female regressor of before, started from models/candidates/policy_contact25_arrive.pt)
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
  weight_contact: 2.0   # twice the paper's: the fast latents slide with 1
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
  num_epochs: 100
  save_every: 5
  seed: 0
output_dir: ../../out/train/policy_contact25_rest05
