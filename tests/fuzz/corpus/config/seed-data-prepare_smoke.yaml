
# Needs outputs of earlier commands (out/smoke): see docs/training.md.
body:
  model_dir: ../../models/synthetic
input_dir: ../../out/smoke/synth_amass
output_dir: ../../out/smoke/prepared
splits:
  train: [SmokeTrain]
  val: [SmokeVal]
workers: 2
