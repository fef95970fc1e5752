# `gamma evaluate scene` in the open hall with columns and benches (`gamma scene demo
# --scene hall`): 10 bodies, paths >= 3 m, 40 s, seeds 0-4, led by the crowd with the
# scene-aware search.
# Shipped models, synthetic body.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
policy: ../../models/default/policy.pt
fast_policy: ../../models/default/policy_progress.pt   # a quarter of the search's children
fast_share: 0.25        # from the policy trained to close on its goal fast (docs/inference.md)
synthesis: {reproj_factor: 0.5, blend_params: false, use_2frame: true, floor_anchor: true,
            workers: 2}       # the candidates split over 2 threads, by body
search:                 # tree search: 8 children of each of the 2 kept nodes per primitive
  children: 8           # (a beam of 2 gets past dead ends at walls that greedy search stalls in)
  keep: 2
  weight_floor: 1.0     # [1/m] lowest marker away from the floor (0.05 m slack)
  weight_skate: 1.0     # [s/m] slowest marker moving (0.075 m/s slack)
  weight_goal: 1.0      # [1/m] distance to the current waypoint
  weight_facing: 0.5    # facing away from the waypoint
  contact_markers: feet # floor and skate terms on the foot markers, per frame (docs/inference.md)
scene:
  mesh: ../scenes/hall.obj   # written by `gamma scene demo --scene hall`
  navmesh: ../../out/populate/hall_r30.navmesh   # baked once, then loaded
  bake:
    cell_size: 0.05     # [m]
    cell_height: 0.02   # [m]
    agent_radius: 0.3   # [m] clearance of the paths from walls (a body with swinging arms needs it)
    agent_height: 1.8   # [m]
    max_climb: 0.2      # [m]
    max_slope: 45       # [deg]
num_bodies: 10
min_path: 3             # [m] random start-goal pairs at least this far apart
max_seconds: 40         # [s] of motion per body at most
waypoint_thresh: 0.75   # [m] advance to the next waypoint within this
goal_thresh: 0.5        # [m] pelvis this close to the goal: reached; the body then stands
lookahead: true         # head for the farthest waypoint in a straight walkable line
crowd:                  # the crowd that leads the bodies (docs/inference.md)
  enabled: true             # on: every body follows its agent's cooperative plan (off: its navmesh waypoints)
  radius_margin: 0.08       # [m] added to half of avoid.min_separation: each agent's disc
  margin_grow: 1.5          # [s] the discs start at the separation and grow to full size this far into the plan
  plan_trail: 0.7           # each reservation at time t covers the plan from 0.7 t on (bodies lag their plans)
  max_speed: 1.2            # [m/s] fastest planned walk
  max_acceleration: 3.0     # [m/s^2]
  avoidance_quality: -1     # DetourCrowd's own avoidance on top of the plan: off
  separation_weight: 0      # DetourCrowd's separation: off
  lead: 0.6                 # [m] the policy's and search's goal, this far along the plan
  weight_track: 10          # [1/m] search cost from where the plan is at the primitive's end
  stand_speed: 0.15         # [m/s] a slower plan makes the body wait standing
  substep: 0.05             # [s] crowd update step
  plan_cell: 0.1            # [m] grid of the cooperative space-time plan
  plan_window: 6            # [s] planned ahead, again every primitive
  plan_edge: 0.2            # [m] planned steps this near the navmesh's edge cost more
  give_way: true            # a body at its goal steps aside for one held back behind it
  stuck_after: 10           # [primitives] a body stood this long: the others plan round where it stands
avoid:                  # scene terms of the search (docs/inference.md)
  enabled: true
  map_cell: 0.025           # [m] obstacle / walkable grid (5 cm: box faces known to 2.5 cm)
  penetration_slack: 0.02   # [m] a marker deeper inside an obstacle rejects its candidate
  walkable_slack: 0.05      # [m] a foot marker farther off the walkable area rejects
  weight_off_navmesh: 10    # [1/m] pelvis ending a primitive off the navmesh
  clearance: 0.35           # [m] marker distance to obstacles wanted ...
  weight_clearance: 20      # [1/m] ... cost per metre nearer
  min_separation: 0.6       # [m] pelvis-to-pelvis distance kept between bodies
  resample: 3               # re-draws before a body whose candidates are all rejected stands
  redraw_stuck: false       # ... but not again while it stands so (one draw a primitive)
  limb_radius: 0.03         # [m] capsules along the limbs between markers are judged too
  arm_clearance: 0.08       # [m] arms nearer to an obstacle are swung away before the body fit
  pelvis_slack: 0.1         # [m] a pelvis farther off the navmesh (than now) rejects its candidate
  start_fit: 10             # start poses with a vertex in an obstacle drawn again, at most
batch: 64
seed: 0
output_dir: ../../out/evaluate/scene_hall
write: {npz: false, details: false, glb: true}
seeds: [0, 1, 2, 3, 4]  # one population per seed, rows per seed and in total
variants:               # the same plans, led two ways
  - name: crowd         # the keys above: a DetourCrowd crowd with a cooperative plan leads
  - name: waypoints     # each body follows its navmesh waypoints (the default before 2026-12-23)
    crowd: {enabled: false}
    avoid: {limb_radius: 0, resample: 1, arm_clearance: 0, pelvis_slack: 0}
    fast_share: 0       # every child from the policy, as before
