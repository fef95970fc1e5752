
# Needs outputs of earlier commands (out/data): see docs/training.md.
# gamma data prepare on the Bandai-Namco clips imported by scripts/prepare-bandai.sh
# (real mocap retargeted onto the synthetic male body; split by style: proud = test,
# sad = validation, the other eight styles = training).
body:
  model_dir: ../../models/synthetic
markers: ../../models/synthetic/markers_ssm2_67.json
input_dir: ../../out/data/bandai_amass
output_dir: ../../out/data/prepared_bandai   # train.h5, val.h5, test.h5
splits:
  train: [BandaiTrain]
  val: [BandaiVal]
  test: [BandaiTest]
fps: 40                # [Hz] target rate (the clips are 30 fps)
primitive_frames: 10   # [frames] per primitive
clip_primitives: 10    # [count] primitives per rollout clip (100 frames)
max_sequences: 0       # [count] per split, 0 = all
workers: 2             # [threads]
