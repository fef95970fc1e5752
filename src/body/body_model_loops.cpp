// BodyModel::forwardSelected without gradients, as plain loops over each pose: the same
// maths as the tensor path (body_model.cpp), whose ~100 small tensor operations per
// chunk of poses cost more than the arithmetic itself (synthesis evaluates 2,560 poses
// per level). The rotations and pose correctives stay tensor operations (elementwise and
// one matrix product over the whole batch).
#include <ATen/ATen.h>

#include <algorithm>
#include <vector>

#include "body/body_kernels.h"
#include "body/body_model.h"
#include "core/error.h"
#include "core/rotation.h"

namespace gm {

BodyOutput BodyModel::forwardSelectedLoops(const ShapeCache& c, const BodyPose& pose) const {
  const int64_t N = inferBatch(pose), S = c.numBodies(), K = c.weights.size(0);
  const int64_t J = numJoints();
  GAMMA_CHECK(N % S == 0, "body model: pose batch ", N, " is not a multiple of shape batch ", S);
  const int64_t per = N / S;
  auto R = rot::aaToMatrix(fullPose(pose, N)).contiguous();  // [N,55,3,3]
  // Posed rest markers: the pose correctives per pose, else the shaped rest per body.
  at::Tensor v = c.verts_rest.contiguous();
  bool v_per_pose = false;
  if (c.posedirs.defined()) {
    auto feat = (R.narrow(1, 1, J - 1) - at::eye(3, R.options())).reshape({N, -1});
    auto base = v.unsqueeze(1).expand({S, per, K, 3}).reshape({N, K * 3});
    v = at::addmm(base, feat, c.posedirs).reshape({N, K, 3}).contiguous();
    v_per_pose = true;
  }
  // Skinning weights as sparse rows (a marker hangs on a few joints).
  auto W = c.weights.to(at::kFloat).contiguous();
  const kernels::SparseRows sw = kernels::sparseRows(W.data_ptr<float>(), K, J);
  auto Jr = c.joints_rest.to(at::kFloat).contiguous();
  auto tr = pose.transl.defined() ? pose.transl.to(at::kFloat).reshape({N, 3}).contiguous()
                                  : at::zeros({N, 3});
  BodyOutput out;
  out.vertices = at::empty({N, K, 3});
  out.joints = at::empty({N, J, 3});
  const float *Rp = R.data_ptr<float>(), *vp = v.data_ptr<float>(), *jp = Jr.data_ptr<float>(),
              *tp = tr.data_ptr<float>();
  float *ov = out.vertices.data_ptr<float>(), *oj = out.joints.data_ptr<float>();
  std::vector<float> Rw(J * 9), tw(J * 3), A(J * 12);
  for (int64_t n = 0; n < N; ++n)
    kernels::posePass(Rp + n * J * 9, jp + (n / per) * J * 3, tp + 3 * n,
                      vp + (v_per_pose ? n : n / per) * K * 3, sw, parents_, J, K, Rw.data(),
                      tw.data(), A.data(), oj + n * J * 3, ov + n * K * 3);
  return out;
}

}  // namespace gm
