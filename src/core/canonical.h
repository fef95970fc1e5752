#pragma once
// GAMMA's canonical frames (paper 3.1, official baseops.CanonicalCoordinateExtractor):
// origin at the pelvis, x = horizontal left-hip -> right-hip direction, z = world up,
// y = z cross x (forward). A frame is stored as its local -> world transform:
// world = R * local + t.
#include <ATen/core/Tensor.h>

namespace gm {

struct RigidTransform {
  at::Tensor R;  // [B,3,3] rotation, columns are the frame axes in world coordinates
  at::Tensor t;  // [B,1,3] origin in world coordinates

  static RigidTransform identity(int64_t batch, const at::TensorOptions& opts);
  // Points [B,N,3] from this frame to world, and back.
  at::Tensor toWorld(const at::Tensor& local) const;
  at::Tensor toLocal(const at::Tensor& world) const;
  // (this o child): maps child-local coordinates to this frame's world.
  RigidTransform compose(const RigidTransform& child) const;
  RigidTransform inverse() const;
};

// The canonical frame of joints [B,J,3] (SMPL-X order: 0 pelvis, 1 left hip, 2 right hip).
RigidTransform canonicalFrame(const at::Tensor& joints);

// Re-expresses GAMMA 93-layout parameters [B,...,93] given in the old coordinates
// in the frame `frame` (whose transform is given in the old coordinates):
// global orient <- R^T R_glob, transl <- R^T (transl + d - t) - d, where d [B,3] is the
// pelvis position of the body at zero translation and orientation (SMPL-X rotates about
// the pelvis, not about the translation origin).
at::Tensor reexpressParams(const at::Tensor& params93, const RigidTransform& frame,
                           const at::Tensor& pelvis_offset);

}  // namespace gm
