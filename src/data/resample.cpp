#include "data/resample.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"

namespace gm {
namespace {

Eigen::Quaterniond toQuat(const float* aa) {
  Eigen::Vector3d v(aa[0], aa[1], aa[2]);
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

void fromQuat(const Eigen::Quaterniond& q, float* aa) {
  Eigen::AngleAxisd a(q.normalized());
  Eigen::Vector3d v = a.axis() * a.angle();
  for (int k = 0; k < 3; ++k) aa[k] = static_cast<float>(v[k]);
}

// Rotation channels [frames*width] with width = 3*joints.
void resampleRotations(const std::vector<float>& in, int64_t width, int64_t i0, double frac,
                       float* out) {
  for (int64_t j = 0; j < width; j += 3) {
    auto q0 = toQuat(&in[i0 * width + j]);
    auto q1 = toQuat(&in[(i0 + 1) * width + j]);
    fromQuat(q0.slerp(frac, q1), out + j);  // Eigen's slerp takes the shorter arc
  }
}

}  // namespace

int64_t resampledFrameCount(int64_t frames, double fps, double target_fps) {
  if (frames <= 0) return 0;
  const double duration = (frames - 1) / fps;
  return static_cast<int64_t>(std::floor(duration * target_fps + 1e-6)) + 1;
}

MotionSequence resampleMotion(const MotionSequence& in, double target_fps) {
  GAMMA_CHECK(in.fps > 0 && target_fps > 0, "resample: rates must be positive");
  MotionSequence out = in;
  const int64_t n = resampledFrameCount(in.frames, in.fps, target_fps);
  out.fps = target_fps;
  out.frames = n;
  out.transl.assign(n * 3, 0.f);
  out.root_orient.assign(n * 3, 0.f);
  out.pose_body.assign(n * 63, 0.f);
  for (int64_t k = 0; k < n; ++k) {
    const double s = k * in.fps / target_fps;  // position in source frames
    int64_t i0 = static_cast<int64_t>(std::floor(s + 1e-6));
    double frac = s - i0;
    if (frac < 1e-6 || i0 >= in.frames - 1) {
      i0 = std::min(i0, in.frames - 1);
      std::copy_n(&in.transl[i0 * 3], 3, &out.transl[k * 3]);
      std::copy_n(&in.root_orient[i0 * 3], 3, &out.root_orient[k * 3]);
      std::copy_n(&in.pose_body[i0 * 63], 63, &out.pose_body[k * 63]);
      continue;
    }
    for (int c = 0; c < 3; ++c)
      out.transl[k * 3 + c] = static_cast<float>((1 - frac) * in.transl[i0 * 3 + c] +
                                                 frac * in.transl[(i0 + 1) * 3 + c]);
    resampleRotations(in.root_orient, 3, i0, frac, &out.root_orient[k * 3]);
    resampleRotations(in.pose_body, 63, i0, frac, &out.pose_body[k * 63]);
  }
  return out;
}

}  // namespace gm
