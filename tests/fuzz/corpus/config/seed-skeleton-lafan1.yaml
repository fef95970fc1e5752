# A skeleton map for `gamma data import-bvh --skeleton configs/skeletons/lafan1.yaml`:
# the Ubisoft LAFAN1 BVH skeleton (cm, Y-up). Copy this file for another skeleton: each key
# is an SMPL-X body joint, each value the BVH joint whose rotation drives it. pelvis, the
# hips, knees and ankles are required; unmapped joints follow their neighbours (an unmapped
# spine2 between mapped spine1 and spine3 takes half of the bend).
name: lafan1
unit: 0.01          # [m per file unit]
up_axis: y          # y | z
skip_frames: 0      # [frames] leading frames to drop
joints:
  pelvis: Hips
  left_hip: LeftUpLeg
  right_hip: RightUpLeg
  spine1: Spine
  left_knee: LeftLeg
  right_knee: RightLeg
  spine2: Spine1
  left_ankle: LeftFoot
  right_ankle: RightFoot
  spine3: Spine2
  left_foot: LeftToe
  right_foot: RightToe
  neck: Neck
  left_collar: LeftShoulder
  right_collar: RightShoulder
  head: Head
  left_shoulder: LeftArm
  right_shoulder: RightArm
  left_elbow: LeftForeArm
  right_elbow: RightForeArm
  left_wrist: LeftHand
  right_wrist: RightHand
