# Table 1's g-CVAE row on the real-mocap data (issue 30): the goal-conditioned marker
# predictors with z ~ N(0, I), no policy (random z on the shipped predictors: control.yaml);
# the shipped 100 character-goal pairs (seed 0; `seed: 1` for the second set), 32 clones each,
# stop at 0.75 m or after 60 primitives.
# The predictors: `gamma train predictor --config configs/train/predictor_{1f,2f}_gcvae_real.yaml`
# (about 20 minutes each on one core, the two side by side), then `gamma models half`.
body:
  model_dir: ../../models/synthetic
models:                 # the shipped defaults (docs/training.md)
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
env:
  area: 20
  goal_thresh: 0.75
  max_depth: 60
  clones: 32
  episodes: 100       # character-goal pairs
search:               # cost of the top-K rows: contact (floor, skating) and goal distance
  weight_floor: 1.0
  weight_skate: 1.0
  weight_goal: 0.05
  weight_facing: 0.1
batch_episodes: 10
seed: 0
output_dir: ../../out/evaluate/control_gcvae
rows:
  - name: g-CVAE
    latent: gaussian
    predictor_1f: ../../models/candidates/predictor_1f_gcvae.pt   # half-precision copies of
    predictor_2f: ../../models/candidates/predictor_2f_gcvae.pt   # out/train/real/*_gcvae
