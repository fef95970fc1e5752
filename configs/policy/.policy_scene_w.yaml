# Needs outputs of earlier commands (out/rooms): gamma scene rooms --out out/rooms/train7w --count 20 --seed 7 
# A policy that sees the floor (issue 29, DIMOS's setting): the latent policy of policy_real.yaml
# with DIMOS's 16 x 16 walkability map (1.6 m) in its state, trained in the 20 random rooms of
# seed 7 (neither the evaluation rooms of seed 0 nor the check rooms of seed 1) with navmesh
# waypoints as its goals and DIMOS's collision reward exp(-2 N) (weight 1). Map cells and the
# collision reward count floor as walkable 0.2 m inside the walkable area, as DIMOS's navmesh
# (0.2 m agent radius) does. The shipped models generate the motion; packed in half precision
# as models/default/policy_scene.pt (scripts/train-defaults.sh).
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
reward:               # Eq. 4 and DIMOS's collision term
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 1.0
  weight_vposer: 1.0
  weight_goal: 1.0
  weight_collision: 1.0
rooms:
  scenes: [../../out/rooms/train7w]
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
  num_epochs: 310       # the shipped models/default/policy_scene.pt (training success 0.97-1.00
                        # from epoch 100 on; docs/benchmarks.md); official 500
  save_every: 5
  seed: 0
output_dir: ../../out/train/policy_scene_wide
