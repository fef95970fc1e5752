// Rotation helpers on Eigen matrices (data import and generation; the tensor ones are in
// core/rotation.h).
#pragma once

#include <Eigen/Geometry>

namespace gm {

// Axis-angle vector (axis times angle in radians) of a rotation matrix.
inline Eigen::Vector3d rotationToAa(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd a(R);
  return a.axis() * a.angle();
}

}  // namespace gm
