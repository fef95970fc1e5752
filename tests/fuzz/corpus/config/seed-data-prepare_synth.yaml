
# Needs outputs of earlier commands (out/data): see docs/training.md.
# gamma data prepare on the procedural sequences of configs/data/synth.yaml.
body:
  model_dir: ../../models/synthetic
markers: ../../models/synthetic/markers_ssm2_67.json
input_dir: ../../out/data/synth_amass
output_dir: ../../out/data/prepared_synth   # train.h5, val.h5, test.h5
splits:
  train: [SynthTrain]
  val: [SynthVal]
  test: [SynthTest]
fps: 40                # [Hz] target rate
primitive_frames: 10   # [frames] per primitive
clip_primitives: 10    # [count] primitives per rollout clip (100 frames)
max_sequences: 0       # [count] per split, 0 = all
workers: 2             # [threads]
