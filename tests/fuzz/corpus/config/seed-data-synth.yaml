	# gamma data synth: procedural locomotion for the synthetic body, AMASS SMPL-X format.
# Paths are relative to this file, or start with ${GAMMA_DATA}.
body:
  model_dir: ../../models/synthetic
markers: ../../models/synthetic/markers_ssm2_67.json
output_dir: ../../out/data/synth_amass     # <output_dir>/<subset>/seq_NNNNN.npz
subsets:                                   # subset folder -> number of sequences
  SynthTrain: 160
  SynthVal: 16
  SynthTest: 16
duration: 20        # [s] 2..600 per sequence
fps: 120            # [Hz] 10..500 (AMASS CMU rate; prepare resamples to 40)
seed: 0
gender: random      # random | male | female | neutral
betas_std: 1.0      # [std-devs] 0..3
speed_min: 0.5      # [m/s]
speed_max: 1.8      # [m/s]
workers: 2          # [threads]
