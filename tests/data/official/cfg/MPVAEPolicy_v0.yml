modelconfig:
  h_dim: 16
  z_dim: 8
  n_blocks: 2
  n_recur: -1
  body_repr: ssm2_67_condi_marker
  actfun: lrelu
  is_stochastic: true
  min_logvar: -2.5
  max_logvar: 2.5
  reproj_factor: 0.5
