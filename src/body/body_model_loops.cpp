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
  const std::vector<int>&row = sw.row, &col = sw.col;
  const std::vector<float>& val = sw.val;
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
  for (int64_t n = 0; n < N; ++n) {
    const float* Rn = Rp + n * J * 9;
    const float* Js = jp + (n / per) * J * 3;
    const float* t = tp + 3 * n;
    // World rotation and position of each joint: G_i = G_parent(i) * [R_i | J_i - J_p].
    std::copy(Rn, Rn + 9, Rw.begin());
    std::copy(Js, Js + 3, tw.begin());
    for (int64_t i = 1; i < J; ++i) {
      const int64_t p = parents_[i];
      const float rel[3] = {Js[3 * i] - Js[3 * p], Js[3 * i + 1] - Js[3 * p + 1],
                            Js[3 * i + 2] - Js[3 * p + 2]};
      kernels::mul33(&Rw[9 * p], Rn + 9 * i, &Rw[9 * i]);
      kernels::mul3(&Rw[9 * p], rel, &tw[3 * i]);
      for (int d = 0; d < 3; ++d) tw[3 * i + d] += tw[3 * p + d];
    }
    // Rest-relative transforms x -> Rw (x - J_rest) + tw, and the posed joints.
    for (int64_t i = 0; i < J; ++i) {
      float rj[3];
      kernels::mul3(&Rw[9 * i], Js + 3 * i, rj);
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) A[12 * i + 4 * r + q] = Rw[9 * i + 3 * r + q];
        A[12 * i + 4 * r + 3] = tw[3 * i + r] - rj[r];
        oj[(n * J + i) * 3 + r] = tw[3 * i + r] + t[r];
      }
    }
    // Linear blend skinning of the selected vertices.
    const float* vn = vp + (v_per_pose ? n : n / per) * K * 3;
    for (int64_t k = 0; k < K; ++k) {
      float T[12] = {0};
      for (int e = row[k]; e < row[k + 1]; ++e) {
        const float* a = &A[12 * col[e]];
        for (int q = 0; q < 12; ++q) T[q] += val[e] * a[q];
      }
      const float* x = vn + 3 * k;
      for (int r = 0; r < 3; ++r)
        ov[(n * K + k) * 3 + r] =
            T[4 * r] * x[0] + T[4 * r + 1] * x[1] + T[4 * r + 2] * x[2] + T[4 * r + 3] + t[r];
    }
  }
  return out;
}

}  // namespace gm
