// BodyModel::forwardSelected with gradients, for float bodies whose shape needs none (the
// regressor's trainer): the marker path as one autograd node whose forward and backward
// are plain loops per pose. The tensor path (body_model.cpp) records ~230 small operations
// forward and as many backward, a fixed cost per step that does not shrink with the batch
// (so it would dominate a training step split across ranks). Same maths: Rodrigues, pose
// correctives (one matrix product per direction over the batch), the joint chain, linear blend
// skinning.
#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>

#include <algorithm>
#include <vector>

#include "body/body_kernels.h"
#include "body/body_model.h"
#include "core/error.h"

namespace gm {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// The sizes of one call: N poses of S bodies (per = N / S each), K markers, J joints.
struct Shape {
  int64_t N, S, K, J, per;
};
Shape shapeOf(const at::Tensor& aa, const at::Tensor& joints_rest, const at::Tensor& weights) {
  Shape s{aa.size(0), joints_rest.size(0), weights.size(0), aa.size(1), 0};
  s.per = s.N / s.S;
  return s;
}

// Backward of one pose through skinning and the chain: gV [K,3] and gJo [J,3] (or null)
// -> gR [J,9], g_t [3], and gX [K,3] (the posed rest markers; null when constant).
struct PoseGrad {
  const float *R, *Rw, *tw, *Js, *X, *gV, *gJo;
  float *gR, *gt, *gX;
};
void backwardPose(const PoseGrad& p, const kernels::SparseRows& sw,
                  const std::vector<int64_t>& parents, int64_t K, int64_t J, std::vector<float>& A,
                  std::vector<float>& gA, std::vector<float>& gRw, std::vector<float>& gtw) {
  for (int64_t i = 0; i < J; ++i)
    kernels::transformOf(p.Rw + 9 * i, p.tw + 3 * i, p.Js + 3 * i, &A[12 * i]);
  std::fill(gA.begin(), gA.end(), 0.f);
  std::fill(p.gt, p.gt + 3, 0.f);
  for (int64_t k = 0; k < K; ++k) {
    const float* g = p.gV + 3 * k;
    const float* x = p.X + 3 * k;
    float gT[12];
    for (int r = 0; r < 3; ++r) {
      for (int q = 0; q < 3; ++q) gT[4 * r + q] = g[r] * x[q];
      gT[4 * r + 3] = g[r];
      p.gt[r] += g[r];
    }
    for (int e = sw.row[k]; e < sw.row[k + 1]; ++e) {
      float* a = &gA[12 * sw.col[e]];
      for (int q = 0; q < 12; ++q) a[q] += sw.val[e] * gT[q];
    }
    if (p.gX) {
      float T[12];
      kernels::blend(sw, k, A.data(), T);
      for (int q = 0; q < 3; ++q) p.gX[3 * k + q] = T[q] * g[0] + T[4 + q] * g[1] + T[8 + q] * g[2];
    }
  }
  // A = [Rw | tw - Rw J]; the posed joints are tw + t.
  for (int64_t i = 0; i < J; ++i)
    for (int r = 0; r < 3; ++r) {
      const float g3 = gA[12 * i + 4 * r + 3];
      for (int q = 0; q < 3; ++q)
        gRw[9 * i + 3 * r + q] = gA[12 * i + 4 * r + q] - g3 * p.Js[3 * i + q];
      gtw[3 * i + r] = g3 + (p.gJo ? p.gJo[3 * i + r] : 0.f);
      if (p.gJo) p.gt[r] += p.gJo[3 * i + r];
    }
  // The chain in reverse: children (larger indices) before their parents.
  for (int64_t i = J - 1; i >= 1; --i) {
    const int64_t q = parents[i];
    const float *Ri = p.R + 9 * i, *Rp = p.Rw + 9 * q, *g = &gRw[9 * i], *gt = &gtw[3 * i];
    const float rel[3] = {p.Js[3 * i] - p.Js[3 * q], p.Js[3 * i + 1] - p.Js[3 * q + 1],
                          p.Js[3 * i + 2] - p.Js[3 * q + 2]};
    float* gp = &gRw[9 * q];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        // Rw_i = Rw_p R_i: dRw_p += g R_i^T, dR_i = Rw_p^T g; tw_i = Rw_p rel + tw_p.
        gp[3 * r + c] += g[3 * r] * Ri[3 * c] + g[3 * r + 1] * Ri[3 * c + 1] +
                         g[3 * r + 2] * Ri[3 * c + 2] + gt[r] * rel[c];
        p.gR[9 * i + 3 * r + c] = Rp[r] * g[c] + Rp[3 + r] * g[3 + c] + Rp[6 + r] * g[6 + c];
      }
    for (int d = 0; d < 3; ++d) gtw[3 * q + d] += gt[d];
  }
  std::copy(&gRw[0], &gRw[9], p.gR);  // Rw_0 = R_0
}

class MarkerPath : public torch::autograd::Function<MarkerPath> {
 public:
  // aa [N,J,3] joint rotations, t [N,3] translation -> {vertices [N,K,3], joints [N,J,3]}.
  static variable_list forward(AutogradContext* ctx, const at::Tensor& aa_in,
                               const at::Tensor& t_in, const ShapeCache* c,
                               const std::vector<int64_t>* parents) {
    const at::Tensor aa = aa_in.contiguous(), t = t_in.contiguous();
    const Shape s = shapeOf(aa, c->joints_rest, c->weights);
    auto R = at::empty({s.N, s.J, 9});
    {
      const float* a = aa.data_ptr<float>();
      float* r = R.data_ptr<float>();
      for (int64_t i = 0; i < s.N * s.J; ++i) kernels::rodrigues(a + 3 * i, r + 9 * i);
    }
    // Posed rest markers: the pose correctives per pose, else the shaped rest per body.
    at::Tensor X = c->verts_rest.contiguous();
    if (c->posedirs.defined()) {
      auto feat = (R.narrow(1, 1, s.J - 1) - at::eye(3).reshape({1, 1, 9})).reshape({s.N, -1});
      auto base = X.unsqueeze(1).expand({s.S, s.per, s.K, 3}).reshape({s.N, s.K * 3});
      X = at::addmm(base, feat, c->posedirs).reshape({s.N, s.K, 3}).contiguous();
    }
    const bool x_per_pose = c->posedirs.defined();
    auto W = c->weights.contiguous();
    const kernels::SparseRows sw = kernels::sparseRows(W.data_ptr<float>(), s.K, s.J);
    auto Jr = c->joints_rest.contiguous();
    auto Rw = at::empty({s.N, s.J, 9}), tw = at::empty({s.N, s.J, 3});
    auto V = at::empty({s.N, s.K, 3}), Jo = at::empty({s.N, s.J, 3});
    std::vector<float> A(s.J * 12);
    for (int64_t n = 0; n < s.N; ++n)
      kernels::posePass(R.data_ptr<float>() + n * s.J * 9,
                        Jr.data_ptr<float>() + (n / s.per) * s.J * 3, t.data_ptr<float>() + 3 * n,
                        X.data_ptr<float>() + (x_per_pose ? n : n / s.per) * s.K * 3, sw, *parents,
                        s.J, s.K, Rw.data_ptr<float>() + n * s.J * 9,
                        tw.data_ptr<float>() + n * s.J * 3, A.data(),
                        Jo.data_ptr<float>() + n * s.J * 3, V.data_ptr<float>() + n * s.K * 3);
    ctx->save_for_backward({aa, R, Rw, tw, X, Jr, W});
    ctx->saved_data["posedirs"] = c->posedirs.defined() ? c->posedirs : at::Tensor();
    ctx->saved_data["parents"] = at::tensor(*parents, at::kLong);
    ctx->saved_data["per"] = s.per;
    return {V, Jo};
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const at::Tensor &aa = saved[0], &R = saved[1], &Rw = saved[2], &tw = saved[3], &X = saved[4],
                     &Jr = saved[5], &W = saved[6];
    const at::Tensor posedirs = ctx->saved_data["posedirs"].toTensor();
    const at::Tensor pt = ctx->saved_data["parents"].toTensor();
    const std::vector<int64_t> parents(pt.data_ptr<int64_t>(), pt.data_ptr<int64_t>() + pt.numel());
    const int64_t N = aa.size(0), J = aa.size(1), K = W.size(0),
                  per = ctx->saved_data["per"].toInt();
    const at::Tensor gV = grads[0].defined() ? grads[0].contiguous() : at::zeros({N, K, 3});
    const at::Tensor gJo = grads[1].defined() ? grads[1].contiguous() : at::Tensor();
    const bool x_per_pose = posedirs.defined();
    const kernels::SparseRows sw = kernels::sparseRows(W.data_ptr<float>(), K, J);
    auto gR = at::empty({N, J, 9}), gt = at::empty({N, 3});
    at::Tensor gX = x_per_pose ? at::empty({N, K, 3}) : at::Tensor();
    std::vector<float> A(J * 12), gA(J * 12), gRw(J * 9), gtw(J * 3);
    for (int64_t n = 0; n < N; ++n) {
      PoseGrad p;
      p.R = R.data_ptr<float>() + n * J * 9;
      p.Rw = Rw.data_ptr<float>() + n * J * 9;
      p.tw = tw.data_ptr<float>() + n * J * 3;
      p.Js = Jr.data_ptr<float>() + (n / per) * J * 3;
      p.X = X.data_ptr<float>() + (x_per_pose ? n : n / per) * K * 3;
      p.gV = gV.data_ptr<float>() + n * K * 3;
      p.gJo = gJo.defined() ? gJo.data_ptr<float>() + n * J * 3 : nullptr;
      p.gR = gR.data_ptr<float>() + n * J * 9;
      p.gt = gt.data_ptr<float>() + 3 * n;
      p.gX = x_per_pose ? gX.data_ptr<float>() + n * K * 3 : nullptr;
      backwardPose(p, sw, parents, K, J, A, gA, gRw, gtw);
    }
    if (x_per_pose)  // X = rest + (R - I) posedirs over joints 1..J-1
      gR.narrow(1, 1, J - 1)
          .add_(at::mm(gX.reshape({N, K * 3}), posedirs.t()).reshape({N, J - 1, 9}));
    auto gaa = at::empty({N, J, 3});
    const float *a = aa.data_ptr<float>(), *g = gR.data_ptr<float>();
    float* ga = gaa.data_ptr<float>();
    for (int64_t i = 0; i < N * J; ++i)
      kernels::rodriguesBackward(a + 3 * i, g + 9 * i, ga + 3 * i);
    return {gaa, gt, at::Tensor(), at::Tensor()};
  }
};

}  // namespace

bool BodyModel::fusedGradApplies(const ShapeCache& c) const {
  return v_template_.scalar_type() == at::kFloat && !c.joints_rest.requires_grad() &&
         !c.verts_rest.requires_grad() && !(c.posedirs.defined() && c.posedirs.requires_grad()) &&
         c.joints_rest.scalar_type() == at::kFloat && c.verts_rest.scalar_type() == at::kFloat;
}

BodyOutput BodyModel::forwardSelectedFused(const ShapeCache& c, const BodyPose& pose) const {
  const int64_t N = inferBatch(pose), S = c.numBodies();
  GAMMA_CHECK(N % S == 0, "body model: pose batch ", N, " is not a multiple of shape batch ", S);
  auto aa = fullPose(pose, N).to(at::kFloat);  // [N,55,3], differentiable
  auto t = pose.transl.defined() ? pose.transl.to(at::kFloat).reshape({N, 3}) : at::zeros({N, 3});
  auto out = MarkerPath::apply(aa, t, &c, &parents_);
  return {out[0], out[1]};
}

}  // namespace gm
