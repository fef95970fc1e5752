modelconfig:
  body_repr: ssm2_67
  h_dim: 16
  z_dim: 8
  t_his: 1
  t_pred: 9
  use_drnn_mlp: true
  hdims_mlp:
  - 24
  - 16
  residual: true
