# gamma body demo: a row of random bodies as one OBJ (Y-up, metres).
# Paths are relative to this file, or start with ${GAMMA_DATA}.
body:
  model_dir: ../../models/synthetic   # folder with SMPLX_{MALE,FEMALE,NEUTRAL}.npz
  num_betas: 10                       # [count] 1..300
  num_pca_comps: 12                   # [count per hand] 1..45
  flat_hand_mean: false
markers: ../../models/synthetic/markers_ssm2_67.json
num_bodies: 6          # [count] 1..100
seed: 1                # [-] >= 0
gender: random         # random | male | female | neutral
betas_std: 1.0         # [std-devs] 0..3
pose_std: 0.12         # [rad] 0..1
spacing: 1.6           # [m] 0.1..10
output: ../../out/body_demo/bodies.obj
