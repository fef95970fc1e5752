# A quick check that policy training works on a set of models (about 30 s on 2 cores):
# near goals (1-2 m in any direction), a 3 s horizon (12 primitives), many episodes of
# few clones and a short discount, so the steering is learnt in 12 epochs. The test
# Shipped.ShortPolicyTrainingRaisesNearGoalSuccess trains with this file (its body and
# output folder replaced): change it and that test's measured margin changes too.
body:
  model_dir: ../../models/synthetic
models:
  predictor_1f: ../../models/default/predictor_1f.pt
  predictor_2f: ../../models/default/predictor_2f.pt
  regressor_male: ../../models/default/regressor_male.pt
  regressor_female: ../../models/default/regressor_female.pt
  pose_prior: ../../models/default/pose_prior.pt
env:
  goal_min: 1.0       # [m]
  goal_max: 2.0       # [m]
  goal_thresh: 0.75   # [m]
  max_depth: 12       # [primitives]
  clones: 4
  episodes: 48        # per epoch: diverse goal directions matter more than clones
reward:               # the goal-seeking terms only
  weight_path: 1.0
  weight_ori: 0.5
  weight_contact: 0.0
  weight_vposer: 0.0
  weight_goal: 1.0
model: {h_dim: 64, n_blocks: 1}
ppo:
  discount: 0.5
  passes: 4
  minibatch: 256
  kld_weight: 0.1
  target_kl: 0.05
  learning_rate: 1.0e-3
  num_epochs: 12
  save_every: 4
  seed: 3
output_dir: ../../out/train/policy_near
