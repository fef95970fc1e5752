	# A small procedural set for smoke trainings (about 5 s to write).
body:
  model_dir: ../../models/synthetic
output_dir: ../../out/smoke/synth_amass
subsets:
  SmokeTrain: 8
  SmokeVal: 2
duration: 8
fps: 120
seed: 1
workers: 2
