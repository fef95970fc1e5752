#pragma once
// BVH motion capture files: parser and forward kinematics. Any hierarchy, per-joint
// channel lists in any order (Bandai-Namco: 6 channels on every joint, rotations ZXY;
// CMU cgspeed: 6 on the root, ZYX elsewhere). The local rotation of a joint is the
// product of its rotation channels in the listed order (R = R_first R_second R_third);
// position channels, where present, replace the joint's OFFSET as its local translation.
// Units and axes are the file's own (retarget.h converts them).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace gm {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;                      // index into BvhClip::joints, -1 for a root
  Eigen::Vector3d offset{0, 0, 0};      // [file units] from the parent, in the parent's frame
  std::vector<BvhChannel> channels;     // in file order
  int channel_start = 0;                // first column of this joint in a motion row
  bool has_end = false;                 // an "End Site" follows
  Eigen::Vector3d end_offset{0, 0, 0};  // [file units] of the End Site
  std::vector<int> children;
};

struct BvhClip {
  std::string source;  // file name, for messages
  std::vector<BvhJoint> joints;
  int num_channels = 0;
  int64_t frames = 0;
  double frame_time = 0;       // [s]
  std::vector<double> motion;  // [frames * num_channels], rotations in degrees

  // 1 / frame_time, snapped to the nearest integer rate when within 0.01 %: files write
  // the frame time rounded (CMU ".0083333", Bandai "0.0333333"), and 119.9995 fps would
  // lose the last frame of an exact 120 -> 40 conversion.
  double fps() const;
  int find(const std::string& name) const;  // -1 when absent
  const double* row(int64_t f) const { return motion.data() + f * num_channels; }
};

// Parses BVH text; IoError names `source`, the line number and what was expected.
BvhClip parseBvh(const std::string& text, const std::string& source);
BvhClip readBvh(const std::string& path);

// World rotations and positions of every joint at one frame (file units and axes).
struct BvhPose {
  std::vector<Eigen::Matrix3d> rot;  // global rotation of each joint's frame
  std::vector<Eigen::Vector3d> pos;  // global position of each joint
};
void bvhForward(const BvhClip& clip, int64_t frame, BvhPose& out);
// The same with every rotation channel zero and positions at the OFFSETs: the rest pose.
void bvhRestPose(const BvhClip& clip, BvhPose& out);

}  // namespace gm
