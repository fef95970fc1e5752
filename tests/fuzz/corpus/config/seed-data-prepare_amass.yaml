
# gamma data prepare on a user's AMASS download (SMPL+H G or SMPL-X N), with GAMMA's subsets.
# Set GAMMA_DATA to the folder holding smplx/ (SMPLX_*.npz) and AMASS/ (subset folders).
body:
  model_dir: ${GAMMA_DATA}/smplx
markers: ../markers/ssm2_67_smplx.json
input_dir: ${GAMMA_DATA}/AMASS
output_dir: ${GAMMA_DATA}/prepared_amass
splits:
  train: [CMU, MPI_HDM05, BMLmovi, KIT, Eyes_Japan_Dataset]
  test: [ACCAD, HumanEva]
fps: 40
primitive_frames: 10
clip_primitives: 10
max_sequences: 0
workers: 2
