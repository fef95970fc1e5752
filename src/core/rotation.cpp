#include "core/rotation.h"

#include <ATen/ATen.h>

namespace gm::rot {
namespace {

// Threshold below which Taylor series replace sin(t)/t style ratios.
constexpr double kSmall = 1e-6;

}  // namespace

at::Tensor aaToMatrix(const at::Tensor& aa) {
  // R = I + a K + b K^2 with K = [v]x, a = sin(t)/t, b = (1 - cos t)/t^2, written out per
  // element (K^2 = v v^T - t^2 I): no tiny batched matmuls, which dominated the body model.
  auto x = aa.select(-1, 0), y = aa.select(-1, 1), z = aa.select(-1, 2);
  auto xx = x * x, yy = y * y, zz = z * z;
  auto th2 = xx + yy + zz;
  auto small = th2 < kSmall;
  auto th2s = at::where(small, at::ones_like(th2), th2);
  auto th = th2s.sqrt();
  auto a = at::where(small, 1.0 - th2 / 6.0, th.sin() / th);
  auto b = at::where(small, 0.5 - th2 / 24.0, (1.0 - th.cos()) / th2s);
  auto bxy = b * x * y, bxz = b * x * z, byz = b * y * z;
  auto ax = a * x, ay = a * y, az = a * z;
  auto R = at::stack({1 - b * (yy + zz), bxy - az, bxz + ay,  //
                      bxy + az, 1 - b * (xx + zz), byz - ax,  //
                      bxz - ay, byz + ax, 1 - b * (xx + yy)},
                     -1);
  auto sizes = aa.sizes().vec();
  sizes.back() = 3;
  sizes.push_back(3);
  return R.reshape(sizes);
}

at::Tensor quatToMatrix(const at::Tensor& qin) {
  auto q = qin / qin.norm(2, -1, true);
  auto w = q.select(-1, 0), x = q.select(-1, 1), y = q.select(-1, 2), z = q.select(-1, 3);
  auto r0 = at::stack({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)}, -1);
  auto r1 = at::stack({2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)}, -1);
  auto r2 = at::stack({2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}, -1);
  return at::stack({r0, r1, r2}, -2);
}

at::Tensor matrixToQuat(const at::Tensor& R) {
  // Shepperd's method: of the four algebraically equal formulas, use the one with
  // the largest pivot, so that no branch divides by a small number.
  auto r = [&](int i, int j) { return R.select(-2, i).select(-1, j); };
  auto t0 = 1 + r(0, 0) + r(1, 1) + r(2, 2);
  auto t1 = 1 + r(0, 0) - r(1, 1) - r(2, 2);
  auto t2 = 1 - r(0, 0) + r(1, 1) - r(2, 2);
  auto t3 = 1 - r(0, 0) - r(1, 1) + r(2, 2);
  auto c0 = at::stack({t0, r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)}, -1);
  auto c1 = at::stack({r(2, 1) - r(1, 2), t1, r(0, 1) + r(1, 0), r(0, 2) + r(2, 0)}, -1);
  auto c2 = at::stack({r(0, 2) - r(2, 0), r(0, 1) + r(1, 0), t2, r(1, 2) + r(2, 1)}, -1);
  auto c3 = at::stack({r(1, 0) - r(0, 1), r(0, 2) + r(2, 0), r(1, 2) + r(2, 1), t3}, -1);
  auto ts = at::stack({t0, t1, t2, t3}, -1);      // [...,4]
  auto cands = at::stack({c0, c1, c2, c3}, -2);   // [...,4(cand),4]
  auto scale = 0.5 / ts.clamp_min(1e-12).sqrt();  // [...,4]
  cands = cands * scale.unsqueeze(-1);
  auto best = ts.argmax(-1, true);  // [...,1]
  auto idx = best.unsqueeze(-1).expand_as(cands.narrow(-2, 0, 1));
  auto q = cands.gather(-2, idx).squeeze(-2);
  q = q / q.norm(2, -1, true);
  return at::where(q.narrow(-1, 0, 1) < 0, -q, q);
}

at::Tensor quatToAa(const at::Tensor& qin) {
  auto q = at::where(qin.narrow(-1, 0, 1) < 0, -qin, qin);
  q = q / q.norm(2, -1, true);
  auto w = q.narrow(-1, 0, 1);
  auto v = q.narrow(-1, 1, 3);
  auto s2 = (v * v).sum(-1, true);
  auto small = s2 < kSmall * kSmall;
  auto s = at::where(small, at::ones_like(s2), s2).sqrt();
  auto angle = 2 * at::atan2(s, w);
  // angle/s -> 2/w as s -> 0 (w -> 1); second-order term keeps gradients smooth. The
  // unused branch must stay finite too (w = 0 at half turns), or its zero-weighted
  // gradient becomes 0 * inf = NaN.
  auto ws = at::where(small, w, at::ones_like(w));
  auto ratio = at::where(small, 2.0 / ws * (1.0 - s2 / (3.0 * ws * ws)), angle / s);
  return v * ratio;
}

at::Tensor matrixToAa(const at::Tensor& R) {
  return quatToAa(matrixToQuat(R));
}

at::Tensor aaToQuat(const at::Tensor& aa) {
  auto th2 = (aa * aa).sum(-1, true);
  auto small = th2 < kSmall;
  auto th = at::where(small, at::ones_like(th2), th2).sqrt();
  auto k = at::where(small, 0.5 - th2 / 48.0, (th / 2).sin() / th);
  auto w = at::where(small, 1.0 - th2 / 8.0, (th / 2).cos());
  return at::cat({w, aa * k}, -1);
}

at::Tensor quatMul(const at::Tensor& a, const at::Tensor& b) {
  auto aw = a.select(-1, 0), ax = a.select(-1, 1), ay = a.select(-1, 2), az = a.select(-1, 3);
  auto bw = b.select(-1, 0), bx = b.select(-1, 1), by = b.select(-1, 2), bz = b.select(-1, 3);
  return at::stack({aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                    aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw},
                   -1);
}

at::Tensor matrixToCont6d(const at::Tensor& R) {
  auto sizes = R.sizes().vec();
  sizes.pop_back();
  sizes.back() = 6;
  return R.narrow(-1, 0, 2).contiguous().reshape(sizes);
}

at::Tensor cont6dToMatrix(const at::Tensor& x) {
  auto sizes = x.sizes().vec();
  sizes.back() = 3;
  sizes.push_back(2);
  auto m = x.reshape(sizes);
  auto a1 = m.select(-1, 0), a2 = m.select(-1, 1);
  auto b1 = a1 / a1.norm(2, -1, true).clamp_min(1e-12);
  auto d = (b1 * a2).sum(-1, true);
  auto u2 = a2 - d * b1;
  auto b2 = u2 / u2.norm(2, -1, true).clamp_min(1e-12);
  auto b3 = at::cross(b1, b2, -1);
  return at::stack({b1, b2, b3}, -1);
}

at::Tensor slerp(const at::Tensor& q0, const at::Tensor& q1in, const at::Tensor& t) {
  auto dot = (q0 * q1in).sum(-1, true);
  auto q1 = at::where(dot < 0, -q1in, q1in);
  dot = dot.abs().clamp_max(1.0);
  auto near = dot > 0.9995;  // nearly parallel: normalised lerp is accurate and stable
  auto omega = at::where(near, at::ones_like(dot), dot.acos());
  auto so = omega.sin();
  auto w0 = at::where(near, 1 - t, ((1 - t) * omega).sin() / so);
  auto w1 = at::where(near, t, (t * omega).sin() / so);
  auto q = w0 * q0 + w1 * q1;
  return q / q.norm(2, -1, true);
}

}  // namespace gm::rot
