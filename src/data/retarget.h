#pragma once
// Retargeting BVH skeleton motion onto the SMPL-X body tree (22 body joints), so that
// mocap without an AMASS licence becomes AMASS-format SMPL-X sequences that
// `gamma data prepare` reads unchanged.
//
// Method (global-rotation transfer with a constant per-joint correction):
//   G_tgt_j(t) = W * G_src_s(j)(t) * C_j
// W turns the file's axes into Z-up metres. C_j relates the source joint's frame to the
// target joint's rest frame; it is estimated from the clip itself, so any skeleton works
// whatever its zero pose (the Bandai zero pose is not a T-pose, its bones lie along
// local X): per frame, the target joint is posed by position IK (pelvis and chest from
// two-vector frames: spine direction and the hip or shoulder line; limbs by the swing
// that points the target bone at the observed source bone), and C_j is the weighted
// quaternion mean of G_src^-1 * G_ik over the frames. Bone directions then match the
// source exactly where the source bone is rigid in its joint's frame, and the source's
// own twists are kept. The root translation is scaled by the ratio of leg lengths.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "data/bvh.h"
#include "data/data_config.h"
#include "data/motion.h"

namespace gm {

class BodyModel;

// pelvis, left_hip, ..., right_wrist: the SMPL-X body joints 0..21.
const std::vector<std::string>& smplxBodyJointNames();

// "bandai" or "cmu" (built in), otherwise a path to a skeleton map YAML file.
SkeletonMapConfig skeletonMap(const std::string& name_or_file);

struct RetargetOptions {
  Gender gender = Gender::Neutral;  // written into the npz; `model` must be this body
  bool fit_betas = false;           // fit the shape coefficients to the source bone lengths
  std::vector<float> betas;         // the target shape when not fitted (empty = mean shape)
  double fps = 0;                   // [Hz] resample to this rate; 0 keeps the source rate
  bool align_floor = true;          // shift so the body's lowest vertex is at z = 0 (robustly)
};

struct RetargetReport {
  int64_t source_frames = 0, frames = 0;  // after skip_frames / after resampling
  double source_fps = 0, fps = 0;
  double source_leg = 0, target_leg = 0;  // [m] hip-knee + knee-ankle, mean of both sides
  double root_scale = 1;                  // target_leg / source_leg
  double floor_shift = 0;                 // [m] added to the height by align_floor
  double bone_angle_mean = 0;             // [deg] target vs source bone directions
  double bone_angle_max = 0;              // [deg]
  double bone_length_rms = 0;             // [m] target vs root_scale * source bone lengths
  std::vector<float> betas;
};

struct Retargeted {
  MotionSequence seq;
  RetargetReport report;
};

// `model` is the target body (its betas are zero unless fit_betas). Throws IoError
// naming the clip and joint when the map does not fit the file.
Retargeted retargetBvh(const BvhClip& clip, const SkeletonMapConfig& map, const BodyModel& model,
                       const RetargetOptions& opts);

// The vertices that can be a locomotion body's lowest point: those skinned mostly (weight
// >= 0.5) to the knees, ankles and feet. The floor search runs on them only.
std::vector<int64_t> floorVertexIds(const BodyModel& model);

// Per-frame lowest height of the body over `ids` (all vertices when empty), [frames].
std::vector<double> lowestVertexHeights(const BodyModel& model, const MotionSequence& s,
                                        const std::vector<int64_t>& ids = {});

// A compared bone: target joint -> target child, and the source joints driving them.
struct MappedBone {
  int joint, child;
  int src_joint, src_child;
};
std::vector<MappedBone> mappedBones(const BvhClip& clip, const SkeletonMapConfig& map);

// Source joint positions at one frame in the target world: Z-up metres (unit and axes of
// the map applied, not the leg-length scale).
std::vector<Eigen::Vector3d> sourceJointsWorld(const BvhClip& clip, const SkeletonMapConfig& map,
                                               int64_t frame);

}  // namespace gm
