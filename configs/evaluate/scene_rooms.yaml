# Needs outputs of earlier commands (out/rooms): gamma scene rooms --out out/rooms/seed0 --seed 0
# (rooms with 0.8 m passages, the default since 2026-12-22; the rooms before: --passage-width 0)
# `gamma evaluate scene`, DIMOS's single-body protocol: 100 start-goal pairs in each random
# furnished room of `gamma scene rooms --out out/rooms/seed0 --seed 0` (five rooms), one body
# per pair that sees no other, success within 0.2 m; the shipped policy that sees the floor
# (models/default/policy_scene.pt, configs/policy/policy_scene.yaml) alone and with the
# scene-aware search. Shipped models, synthetic body. Other rooms: change `scenes:`; the blind
# policy beside it: configs/evaluate/scene_rooms_map.yaml.
protocol: single
scenes: [../../out/rooms/seed0]   # OBJs, or folders of them (each NAME.nav.bin beside is used)
pairs_per_scene: 100
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
policy: ../../models/default/policy_scene.pt
synthesis: {reproj_factor: 0.5, blend_params: false, use_2frame: true, floor_anchor: true,
            workers: 2}       # the candidates split over 2 threads, by body
search:                 # tree search: 8 children of each of the 2 kept nodes per primitive
  children: 8           # (a beam of 2 gets past dead ends at walls that greedy search stalls in)
  keep: 2
  weight_floor: 1.0     # [1/m] lowest marker away from the floor (0.05 m slack)
  weight_skate: 1.0     # [s/m] slowest marker moving (0.075 m/s slack)
  weight_goal: 1.0      # [1/m] distance to the current waypoint
  weight_facing: 0.5    # facing away from the waypoint
  goal_near: 0.3        # [m] within this of the goal ...
  weight_goal_near: 5   # [1/m] ... the goal term pulls this much harder (a step onto the goal)
  contact_markers: feet # floor and skate terms on the foot markers, per frame (docs/inference.md)
scene:
  bake:                 # DIMOS plans on navmeshes of agent radius 0.2 m (`gamma scene rooms` bakes the same)
    cell_size: 0.05     # [m]
    cell_height: 0.02   # [m]
    agent_radius: 0.2   # [m]
    agent_height: 1.8   # [m]
    max_climb: 0.2      # [m]
    max_slope: 45       # [deg]
  measure_radius: 0.05  # [m] DIMOS judges the feet on its tight navmesh (agent radius 0.05)
min_path: 1             # [m] random start-goal pairs at least this far apart
max_seconds: 20         # [s] time limit of a pair
waypoint_thresh: 0.5    # [m] advance to the next waypoint within this
goal_thresh: 0.2        # [m] DIMOS's success: pelvis this close to the goal (horizontal)
stop_thresh: 0.03       # [m] then it walks on until this close (DIMOS's early stop: 0.05)
lookahead: true         # head for the farthest waypoint in a straight walkable line
avoid:                  # scene terms of the search (docs/inference.md)
  enabled: true
  map_cell: 0.025           # [m] obstacle / walkable grid (0.05 let markers 3 cm into chairs)
  penetration_slack: 0.02   # [m] a marker deeper inside an obstacle rejects its candidate
  walkable_slack: 0.05      # [m] a foot marker farther off the walkable area rejects
  weight_off_navmesh: 10    # [1/m] pelvis ending a primitive off the navmesh
  clearance: 0.35           # [m] marker distance to obstacles wanted ...
  weight_clearance: 20      # [1/m] ... cost per metre nearer
  clearance_fade: 1.0       # [m] ... fading out this near the goal (goals beside furniture)
  resample: 1               # re-draws before a body whose candidates are all rejected stands
  stuck_slack: 0.005        # [m] per primitive stood so, the slacks grow by this for it ...
  stuck_slack_max: 0.03     # [m] ... up to this
  limb_radius: 0            # [m] capsules along the limbs judged too (0: markers only)
  arm_clearance: 0          # [m] arms swung away from obstacles before the body fit (0: off)
  redraw_stuck: true        # re-draw a body every primitive it stands (their figures' rule)
  pelvis_slack: 0           # [m] the pelvis off the navmesh a cost only (their figures' rule)
  plan_radius: 0.35         # [m] paths planned for a wider body where the room leaves room
  start_fit: 10             # start poses with an arm in the furniture drawn again, at most,
  start_clearance: 0.1      # [m] ... and those with a marker nearer than this to it
batch: 100
seed: 0
output_dir: ../../out/evaluate/single_rooms
write: {npz: false, details: false, glb: false}
variants:
  - name: policy            # the policy's sample alone: no search, no scene terms
    search: {children: 1, keep: 1}
    avoid: {enabled: false}
  - name: policy_search     # with the scene-aware tree search of the keys above
