modelconfig:
  gender: female
  h_dim: 12
  n_blocks: 2
  n_recur: 3
  body_repr: ssm2_67
  marker_filepath: /home/yzhang/body_models/Mosh_related
  seq_len: 10
  actfun: relu
  use_cont: true
