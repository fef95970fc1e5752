# Needs outputs of earlier commands (out/rooms): gamma scene rooms --out out/rooms/train7 --count 20 --seed 7 --passage-width 0
# The policy that sees the floor (policy_scene.yaml) with the progress reward (ours, not the
# paper's or DIMOS's: reward.weight_progress pays for the distance closed on the next waypoint
# per second; issue 29 asks for 0.9 m/s along the path). Continued from the shipped one:
#   gamma train policy --config THIS --init-from models/default/policy_scene.pt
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
  goal_thresh: 0.2    # [m] DIMOS's success
  max_depth: 60       # [primitives]
  clones: 4           # per episode (official 32)
  episodes: 48        # per epoch (official 8)
  betas_std: 1.0
  bonus_range: 10     # [m] L of the Eq. 9 bonus (official goal_disturb_sigma)
reward:               # Eq. 4, DIMOS's collision term and the progress term
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 1.0
  weight_vposer: 1.0
  weight_goal: 1.0
  weight_collision: 1.0
  weight_progress: 2.0  # 1 m/s closing earns 0.8, 2.5 m/s the whole 2
  progress_speed: 2.5
rooms:
  scenes: [../../out/rooms/train7]
  min_path: 1.0         # [m]
  waypoint_thresh: 0.5  # [m]
  agent_radius: 0.2     # [m] DIMOS's navmesh bake
model: {h_dim: 512, n_blocks: 2, min_logvar: -2.5, max_logvar: 2.5, map_cells: 16, map_extent: 1.6, map_margin: 0.2}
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
output_dir: ../../out/train/policy_scene_progress
