modelconfig:
  gender: male
  h_dim: 16
  n_blocks: 3
  n_recur: 3
  body_repr: ssm2_67
  marker_filepath: /home/yzhang/body_models/Mosh_related
  seq_len: 10
  actfun: relu
  use_cont: true
