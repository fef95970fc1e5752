modelconfig:
  body_repr: ssm2_67
  h_dim: 12
  z_dim: 8
  t_his: 2
  t_pred: 8
  use_drnn_mlp: true
  hdims_mlp:
  - 20
  - 12
  residual: true
