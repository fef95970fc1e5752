#pragma once
// Per-pose arithmetic shared by the body model's loop paths (body_model_loops.cpp without
// gradients, body_model_grad.cpp with them): 3x3 products, Rodrigues' formula and its
// derivative, skinning weights as sparse rows, one pose's chain and skinning. Internal to
// src/body.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gm::kernels {

// out = a (3x3, row-major) * b (3x3).
inline void mul33(const float* a, const float* b, float* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
}

// out = a (3x3) * v.
inline void mul3(const float* a, const float* v, float* out) {
  for (int r = 0; r < 3; ++r) out[r] = a[3 * r] * v[0] + a[3 * r + 1] * v[1] + a[3 * r + 2] * v[2];
}

// Rodrigues as rot::aaToMatrix writes it: R = I + a K + b K^2, K = [v]x, a = sin(t)/t,
// b = (1 - cos t)/t^2, with the series below t^2 < 1e-6. Also da/dt^2 and db/dt^2.
struct RodriguesCoef {
  float a, b, da, db;
};
inline RodriguesCoef rodriguesCoef(float th2) {
  if (th2 < 1e-6f) return {1.f - th2 / 6.f, 0.5f - th2 / 24.f, -1.f / 6.f, -1.f / 24.f};
  const float t = std::sqrt(th2), s = std::sin(t), c = std::cos(t);
  const float a = s / t, b = (1.f - c) / th2;
  // d(sin t / t)/d(t^2) = (t cos t - sin t) / (2 t^3); d((1 - cos t)/t^2)/d(t^2) =
  // (t sin t - 2 (1 - cos t)) / (2 t^4).
  return {a, b, (t * c - s) / (2.f * th2 * t), (t * s - 2.f * (1.f - c)) / (2.f * th2 * th2)};
}

inline void rodrigues(const float* v, float* R) {
  const float x = v[0], y = v[1], z = v[2], xx = x * x, yy = y * y, zz = z * z;
  const RodriguesCoef k = rodriguesCoef(xx + yy + zz);
  const float bxy = k.b * x * y, bxz = k.b * x * z, byz = k.b * y * z;
  R[0] = 1 - k.b * (yy + zz), R[1] = bxy - k.a * z, R[2] = bxz + k.a * y;
  R[3] = bxy + k.a * z, R[4] = 1 - k.b * (xx + zz), R[5] = byz - k.a * x;
  R[6] = bxz - k.a * y, R[7] = byz + k.a * x, R[8] = 1 - k.b * (xx + yy);
}

// The gradient of a loss with respect to v, given its gradient g (3x3) w.r.t. R(v).
inline void rodriguesBackward(const float* v, const float* g, float* gv) {
  const float x = v[0], y = v[1], z = v[2];
  const RodriguesCoef k = rodriguesCoef(x * x + y * y + z * z);
  // dL/da = <g, K>, dL/db = <g, K^2> with K^2 = v v^T - t^2 I.
  const float ga = -g[1] * z + g[2] * y + g[3] * z - g[5] * x - g[6] * y + g[7] * x;
  const float gb = -g[0] * (y * y + z * z) + (g[1] + g[3]) * x * y + (g[2] + g[6]) * x * z -
                   g[4] * (x * x + z * z) + (g[5] + g[7]) * y * z - g[8] * (x * x + y * y);
  const float gth2 = ga * k.da + gb * k.db;
  gv[0] = k.a * (g[7] - g[5]) +
          k.b * (y * (g[1] + g[3]) + z * (g[2] + g[6]) - 2 * x * (g[4] + g[8])) + 2 * x * gth2;
  gv[1] = k.a * (g[2] - g[6]) +
          k.b * (x * (g[1] + g[3]) + z * (g[5] + g[7]) - 2 * y * (g[0] + g[8])) + 2 * y * gth2;
  gv[2] = k.a * (g[3] - g[1]) +
          k.b * (x * (g[2] + g[6]) + y * (g[5] + g[7]) - 2 * z * (g[0] + g[4])) + 2 * z * gth2;
}

// Skinning weights [K,J] (row-major) as sparse rows: a marker hangs on a few joints.
struct SparseRows {
  std::vector<int> row, col;
  std::vector<float> val;
};
inline SparseRows sparseRows(const float* w, int64_t K, int64_t J) {
  SparseRows s;
  s.row.assign(K + 1, 0);
  for (int64_t k = 0; k < K; ++k) {
    for (int64_t j = 0; j < J; ++j)
      if (w[k * J + j] != 0.f) {
        s.col.push_back(static_cast<int>(j));
        s.val.push_back(w[k * J + j]);
      }
    s.row[k + 1] = static_cast<int>(s.col.size());
  }
  return s;
}

// Rest-relative transforms of joint i: A = [Rw | tw - Rw J].
inline void transformOf(const float* Rw, const float* tw, const float* Js, float* A) {
  float rj[3];
  mul3(Rw, Js, rj);
  for (int r = 0; r < 3; ++r) {
    for (int q = 0; q < 3; ++q) A[4 * r + q] = Rw[3 * r + q];
    A[4 * r + 3] = tw[r] - rj[r];
  }
}

// One pose's chain: world rotations Rw [J,9] and positions tw [J,3] from R [J,9].
inline void chain(const float* R, const float* Js, const std::vector<int64_t>& parents, int64_t J,
                  float* Rw, float* tw) {
  std::copy(R, R + 9, Rw);
  std::copy(Js, Js + 3, tw);
  for (int64_t i = 1; i < J; ++i) {
    const int64_t p = parents[i];
    const float rel[3] = {Js[3 * i] - Js[3 * p], Js[3 * i + 1] - Js[3 * p + 1],
                          Js[3 * i + 2] - Js[3 * p + 2]};
    mul33(Rw + 9 * p, R + 9 * i, Rw + 9 * i);
    mul3(Rw + 9 * p, rel, tw + 3 * i);
    for (int d = 0; d < 3; ++d) tw[3 * i + d] += tw[3 * p + d];
  }
}

// Blend of the transforms at marker k: T = sum_e w_e A_col(e).
inline void blend(const SparseRows& sw, int64_t k, const float* A, float* T) {
  std::fill(T, T + 12, 0.f);
  for (int e = sw.row[k]; e < sw.row[k + 1]; ++e) {
    const float* a = A + 12 * sw.col[e];
    for (int q = 0; q < 12; ++q) T[q] += sw.val[e] * a[q];
  }
}

// One pose forward: the chain (Rw [J,9], tw [J,3]), the transforms A [J,12], the posed
// joints [J,3] (tw + t) and the skinned markers [K,3] from the posed rest markers X [K,3].
inline void posePass(const float* R, const float* Js, const float* t, const float* X,
                     const SparseRows& sw, const std::vector<int64_t>& parents, int64_t J,
                     int64_t K, float* Rw, float* tw, float* A, float* joints, float* verts) {
  chain(R, Js, parents, J, Rw, tw);
  for (int64_t i = 0; i < J; ++i) {
    transformOf(Rw + 9 * i, tw + 3 * i, Js + 3 * i, A + 12 * i);
    for (int r = 0; r < 3; ++r) joints[3 * i + r] = tw[3 * i + r] + t[r];
  }
  for (int64_t k = 0; k < K; ++k) {
    float T[12];
    blend(sw, k, A, T);
    const float* x = X + 3 * k;
    for (int r = 0; r < 3; ++r)
      verts[3 * k + r] =
          T[4 * r] * x[0] + T[4 * r + 1] * x[1] + T[4 * r + 2] * x[2] + T[4 * r + 3] + t[r];
  }
}

}  // namespace gm::kernels
