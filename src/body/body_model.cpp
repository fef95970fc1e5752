#include "body/body_model.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cctype>
#include <sstream>

#include "core/error.h"
#include "core/layout.h"
#include "core/npy.h"
#include "core/rotation.h"
#include "core/tensor_io.h"

namespace gm {
namespace {

constexpr int64_t kJoints = 55;
constexpr int64_t kHandDofs = 45;

std::string shapeStr(const std::vector<int64_t>& s) {
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < s.size(); ++i) os << (i ? ", " : "") << s[i];
  os << (s.size() == 1 ? ",)" : ")");
  return os.str();
}

// Loads `key` and checks its shape; -1 in `expect` matches any size.
NpyArray need(const NpzReader& r, const std::string& key, const std::vector<int64_t>& expect,
              const std::string& meaning) {
  if (!r.has(key))
    throw IoError(r.path() + ": key '" + key + "' is missing (expected " + meaning + " " +
                  shapeStr(expect) + "); is this an SMPL-X model file?");
  NpyArray a = r.get(key);
  bool ok = a.ndim() == static_cast<int>(expect.size());
  for (size_t i = 0; ok && i < expect.size(); ++i) ok = expect[i] < 0 || expect[i] == a.shape[i];
  if (!ok)
    throw IoError(r.path() + ": key '" + key + "': expected " + meaning + " of shape " +
                  shapeStr(expect) + " (-1 = any), got " + shapeStr(a.shape));
  if (a.dtype == DType::Unicode || a.dtype == DType::Bytes)
    throw IoError(r.path() + ": key '" + key + "': expected numbers, got strings");
  return a;
}

at::Tensor orZeros(const at::Tensor& t, int64_t batch, int64_t width, const at::TensorOptions& o) {
  if (t.defined()) return t.to(o.dtype()).reshape({batch, width});
  return at::zeros({batch, width}, o);
}

// Expands per-body tensors [S,...] to a body-major pose batch of N.
at::Tensor expandToPoses(const at::Tensor& t, int64_t n) {
  const int64_t s = t.size(0);
  if (s == n) return t;
  GAMMA_CHECK(n % s == 0, "body model: pose batch ", n, " is not a multiple of shape batch ", s);
  std::vector<int64_t> sizes = t.sizes().vec();
  std::vector<int64_t> exp = sizes;
  exp.insert(exp.begin() + 1, n / s);
  sizes[0] = n;
  return t.unsqueeze(1).expand(exp).reshape(sizes);
}

}  // namespace

Gender parseGender(const std::string& s) {
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(), ::tolower);
  if (l == "male") return Gender::Male;
  if (l == "female") return Gender::Female;
  if (l == "neutral") return Gender::Neutral;
  throw CheckError("unknown gender '" + s + "' (expected male, female or neutral)");
}

const char* genderName(Gender g) {
  switch (g) {
    case Gender::Male:
      return "male";
    case Gender::Female:
      return "female";
    default:
      return "neutral";
  }
}

std::string bodyModelFileName(Gender g) {
  switch (g) {
    case Gender::Male:
      return "SMPLX_MALE.npz";
    case Gender::Female:
      return "SMPLX_FEMALE.npz";
    default:
      return "SMPLX_NEUTRAL.npz";
  }
}

BodyPose BodyPose::fromParams93(const at::Tensor& p) {
  GAMMA_CHECK(p.dim() == 2 && p.size(1) == kBodyParams, "fromParams93: expected [B,93], got ",
              p.sizes());
  BodyPose b;
  b.transl = p.narrow(1, 0, 3);
  b.global_orient = p.narrow(1, 3, 3);
  b.body_pose = p.narrow(1, 6, 63);
  b.left_hand = p.narrow(1, 69, 12);
  b.right_hand = p.narrow(1, 81, 12);
  return b;
}

BodyModel BodyModel::load(const std::string& path, const BodyModelOptions& opts) {
  NpzReader r(path);
  BodyModel m;
  m.opts_ = opts;
  m.source_ = path;
  const auto dt = opts.dtype;
  auto vt = need(r, "v_template", {-1, 3}, "template vertices");
  const int64_t V = vt.shape[0];
  m.v_template_ = npyToTensor(vt, dt);
  m.faces_ = npyToTensor(need(r, "f", {-1, 3}, "triangle faces"), at::kLong);
  if (m.faces_.numel() &&
      (m.faces_.min().item<int64_t>() < 0 || m.faces_.max().item<int64_t>() >= V))
    throw IoError(path + ": key 'f': face indices outside [0, " + std::to_string(V) + ")");

  // Shape space: v1.1 files hold 300 shape + 100 expression components, v1.0 files
  // 10 + 10 (smplx then starts expressions at 10); anything else is shape only.
  auto sd = npyToTensor(need(r, "shapedirs", {V, 3, -1}, "shape blendshapes"), dt);
  const int64_t S = sd.size(2);
  int64_t shape_dim = S, expr_start = S;
  if (S >= 310) {
    shape_dim = 300;
    expr_start = 300;
  } else if (S == 20) {
    shape_dim = 10;
    expr_start = 10;
  }
  if (opts.num_betas > shape_dim)
    throw IoError(path + ": key 'shapedirs': num_betas " + std::to_string(opts.num_betas) +
                  " requested but the file has only " + std::to_string(shape_dim) +
                  " shape components");
  m.shapedirs_ = sd.narrow(2, 0, opts.num_betas).contiguous();
  m.num_expr_ = static_cast<int>(std::min<int64_t>(S - expr_start, 10));
  if (m.num_expr_ > 0) m.exprdirs_ = sd.narrow(2, expr_start, m.num_expr_).contiguous();

  // posedirs: (V,3,486) in the npz; smplx reshapes to (V*3,486) and transposes.
  const int64_t P = (kJoints - 1) * 9;
  auto pd = r.get("posedirs");
  if (pd.ndim() == 3 && pd.shape[0] == V && pd.shape[1] == 3 && pd.shape[2] == P) {
    m.posedirs_ = npyToTensor(pd, dt).reshape({V * 3, P}).t().contiguous();
  } else if (pd.ndim() == 2 && pd.shape[0] == P && pd.shape[1] == V * 3) {
    m.posedirs_ = npyToTensor(pd, dt);
  } else {
    throw IoError(path + ": key 'posedirs': expected pose blendshapes of shape " +
                  shapeStr({V, 3, P}) + ", got " + shapeStr(pd.shape));
  }
  m.j_regressor_ = npyToTensor(need(r, "J_regressor", {kJoints, V}, "joint regressor"), dt);
  m.weights_ = npyToTensor(need(r, "weights", {V, kJoints}, "skinning weights"), dt);
  auto kt = need(r, "kintree_table", {2, kJoints}, "kinematic tree").toInt64s();
  m.parents_.assign(kt.begin(), kt.begin() + kJoints);
  m.parents_[0] = -1;  // files store -1 or 2^32-1 for the root
  for (int64_t i = 1; i < kJoints; ++i)
    if (m.parents_[i] < 0 || m.parents_[i] >= i)
      throw IoError(path + ": key 'kintree_table': joint " + std::to_string(i) + " has parent " +
                    std::to_string(m.parents_[i]) + "; expected a parent listed before it");

  if (opts.num_pca_comps < 1 || opts.num_pca_comps > kHandDofs)
    throw CheckError("body model: num_pca_comps must be in [1, 45]");
  m.hand_comp_l_ =
      npyToTensor(need(r, "hands_componentsl", {kHandDofs, kHandDofs}, "left-hand PCA components"),
                  dt)
          .narrow(0, 0, opts.num_pca_comps)
          .contiguous();
  m.hand_comp_r_ =
      npyToTensor(need(r, "hands_componentsr", {kHandDofs, kHandDofs}, "right-hand PCA components"),
                  dt)
          .narrow(0, 0, opts.num_pca_comps)
          .contiguous();
  m.hand_mean_l_ = npyToTensor(need(r, "hands_meanl", {kHandDofs}, "left-hand mean pose"), dt);
  m.hand_mean_r_ = npyToTensor(need(r, "hands_meanr", {kHandDofs}, "right-hand mean pose"), dt);
  if (opts.flat_hand_mean) {
    m.hand_mean_l_.zero_();
    m.hand_mean_r_.zero_();
  }

  std::vector<int64_t> par(m.parents_.begin(), m.parents_.end());
  par[0] = 0;  // the root's "bone" is its position; rigidChain overwrites it
  m.parent_index_ = at::tensor(par, at::kLong);

  // Joints grouped by depth, so the chain runs as ~11 batched steps instead of 54.
  std::vector<int> depth(kJoints, 0);
  int max_depth = 0;
  for (int64_t i = 1; i < kJoints; ++i) {
    depth[i] = depth[m.parents_[i]] + 1;
    max_depth = std::max(max_depth, depth[i]);
  }
  for (int d = 1; d <= max_depth; ++d) {
    std::vector<int64_t> js, ps;
    for (int64_t i = 1; i < kJoints; ++i)
      if (depth[i] == d) {
        js.push_back(i);
        ps.push_back(m.parents_[i]);
      }
    m.level_joints_.push_back(at::tensor(js, at::kLong));
    m.level_parents_.push_back(at::tensor(ps, at::kLong));
  }
  return m;
}

int64_t BodyModel::inferBatch(const BodyPose& p) const {
  for (const at::Tensor* t : {&p.transl, &p.global_orient, &p.body_pose, &p.left_hand,
                              &p.right_hand, &p.jaw, &p.left_eye, &p.right_eye})
    if (t->defined()) return t->size(0);
  throw CheckError("body model: a pose needs at least one defined tensor");
}

at::Tensor BodyModel::fullPose(const BodyPose& p, int64_t B) const {
  auto o = v_template_.options();
  const int64_t P = opts_.num_pca_comps;
  auto lh = at::matmul(orZeros(p.left_hand, B, P, o), hand_comp_l_) + hand_mean_l_;
  auto rh = at::matmul(orZeros(p.right_hand, B, P, o), hand_comp_r_) + hand_mean_r_;
  return at::cat({orZeros(p.global_orient, B, 3, o), orZeros(p.body_pose, B, 63, o),
                  orZeros(p.jaw, B, 3, o), orZeros(p.left_eye, B, 3, o),
                  orZeros(p.right_eye, B, 3, o), lh, rh},
                 1)
      .reshape({B, kJoints, 3});
}

void BodyModel::checkShape(const BodyShape& shape) const {
  GAMMA_CHECK(
      shape.betas.defined() && shape.betas.dim() == 2 && shape.betas.size(1) == opts_.num_betas,
      "body model: betas must be [B,", opts_.num_betas, "], got ",
      shape.betas.defined() ? shape.betas.sizes() : at::IntArrayRef{});
}

at::Tensor BodyModel::shapedVertices(const BodyShape& shape, const at::Tensor* ids) const {
  checkShape(shape);
  auto vt = ids ? v_template_.index_select(0, *ids) : v_template_;
  auto sd = ids ? shapedirs_.index_select(0, *ids) : shapedirs_;
  auto betas = shape.betas.to(vt.scalar_type());
  auto v = vt.unsqueeze(0) + at::einsum("bl,vcl->bvc", {betas, sd});
  if (shape.expression.defined() && num_expr_ > 0) {
    auto ed = ids ? exprdirs_.index_select(0, *ids) : exprdirs_;
    auto e = shape.expression.to(vt.scalar_type()).narrow(1, 0, num_expr_);
    v = v + at::einsum("bl,vcl->bvc", {e, ed});
  }
  return v;
}

at::Tensor BodyModel::restJoints(const BodyShape& shape) const {
  // Joints are regressed from the full shaped mesh: J_regressor is dense in general.
  return at::einsum("jv,bvc->bjc", {j_regressor_, shapedVertices(shape, nullptr)});
}

at::Tensor BodyModel::pelvisOffset(const BodyShape& shape) const {
  return restJoints(shape).select(1, 0);
}

BodyModel::Chain BodyModel::rigidChain(const at::Tensor& R, const at::Tensor& J) const {
  const int64_t N = R.size(0);
  auto rel = J - J.index_select(1, parent_index_);  // bone vectors in the rest pose
  rel.select(1, 0).copy_(J.select(1, 0));
  // World rotation and position of each joint: G_i = G_parent(i) * [R_i | rel_i].
  auto Rw = at::empty_like(R);
  auto tw = at::empty_like(J);
  Rw.select(1, 0).copy_(R.select(1, 0));
  tw.select(1, 0).copy_(rel.select(1, 0));
  for (size_t l = 0; l < level_joints_.size(); ++l) {
    const auto& js = level_joints_[l];
    const auto& ps = level_parents_[l];
    auto Rp = Rw.index_select(1, ps);
    Rw.index_copy_(1, js, at::matmul(Rp, R.index_select(1, js)));
    auto t =
        at::matmul(Rp, rel.index_select(1, js).unsqueeze(-1)).squeeze(-1) + tw.index_select(1, ps);
    tw.index_copy_(1, js, t);
  }
  // Rest-relative transform: x -> Rw (x - J_rest) + tw.
  auto At = tw - at::matmul(Rw, J.unsqueeze(-1)).squeeze(-1);
  auto A = at::cat({Rw, At.unsqueeze(-1)}, -1).reshape({N, kJoints, 12});
  return {tw, A};
}

at::Tensor BodyModel::skin(const at::Tensor& A, const at::Tensor& W,
                           const at::Tensor& v_posed) const {
  const int64_t N = A.size(0), K = W.size(0);
  auto T = at::matmul(W, A).reshape({N, K, 3, 4});  // [N,K,3,4]
  auto Rb = T.narrow(-1, 0, 3);
  auto tb = T.select(-1, 3);
  return at::matmul(Rb, v_posed.unsqueeze(-1)).squeeze(-1) + tb;
}

namespace {
BodyPose slicePose(const BodyPose& p, int64_t start, int64_t len) {
  BodyPose o;
  auto cut = [&](const at::Tensor& t) { return t.defined() ? t.narrow(0, start, len) : t; };
  o.transl = cut(p.transl);
  o.global_orient = cut(p.global_orient);
  o.body_pose = cut(p.body_pose);
  o.left_hand = cut(p.left_hand);
  o.right_hand = cut(p.right_hand);
  o.jaw = cut(p.jaw);
  o.left_eye = cut(p.left_eye);
  o.right_eye = cut(p.right_eye);
  return o;
}
}  // namespace

BodyOutput BodyModel::forward(const BodyShape& shape, const BodyPose& pose) const {
  const int64_t N = inferBatch(pose);
  auto v_rest = shapedVertices(shape, nullptr);  // [S,V,3]
  auto J_rest = at::einsum("jv,bvc->bjc", {j_regressor_, v_rest});
  auto v_all = expandToPoses(v_rest, N);
  auto J_all = expandToPoses(J_rest, N);
  // Frames are processed in chunks whose intermediates ([n,V,12]) stay around 16 MB:
  // large fresh buffers are mmapped and page-faulted on every call, which made one
  // batch-320 call several times slower than the same work in chunks.
  const int64_t chunk = std::max<int64_t>(1, 350000 / std::max<int64_t>(1, numVertices()));
  std::vector<at::Tensor> verts, joints;
  for (int64_t s0 = 0; s0 < N; s0 += chunk) {
    const int64_t n = std::min(chunk, N - s0);
    BodyPose p = slicePose(pose, s0, n);
    auto R = rot::aaToMatrix(fullPose(p, n));
    auto eye = at::eye(3, R.options());
    auto feat = (R.narrow(1, 1, kJoints - 1) - eye).reshape({n, -1});
    auto v_posed = v_all.narrow(0, s0, n) + at::matmul(feat, posedirs_).reshape({n, -1, 3});
    auto chain = rigidChain(R, J_all.narrow(0, s0, n));
    auto tr = orZeros(p.transl, n, 3, v_template_.options()).unsqueeze(1);
    verts.push_back(skin(chain.A, weights_, v_posed) + tr);
    joints.push_back(chain.joints + tr);
  }
  if (verts.size() == 1) return {verts[0], joints[0]};
  return {at::cat(verts, 0), at::cat(joints, 0)};
}

at::Tensor BodyModel::selection(const std::vector<int64_t>& ids) const {
  const int64_t V = numVertices();
  for (int64_t id : ids)
    GAMMA_CHECK(id >= 0 && id < V, "body model: vertex id ", id, " outside [0, ", V, ") of ",
                source_);
  return at::tensor(ids, at::kLong);
}

void BodyModel::selectRows(const at::Tensor& idx, at::Tensor* posedirs, at::Tensor* weights) const {
  // Columns of posedirs for vertex v are 3v, 3v+1, 3v+2.
  auto cols = (idx.unsqueeze(1) * 3 + at::arange(3, at::kLong)).reshape({-1});
  *posedirs = posedirs_.index_select(1, cols).contiguous();
  // Bodies without pose correctives (our synthetic one) skip the largest matmul of the
  // marker path; the result is identical.
  if (!posedirs->any().item<bool>()) *posedirs = at::Tensor();
  *weights = weights_.index_select(0, idx).contiguous();
}

ShapeCache BodyModel::prepare(const BodyShape& shape, const std::vector<int64_t>& ids) const {
  auto idx = selection(ids);
  ShapeCache c;
  c.joints_rest = restJoints(shape);
  c.verts_rest = shapedVertices(shape, &idx);
  selectRows(idx, &c.posedirs, &c.weights);
  return c;
}

MarkerBasis BodyModel::markerBasis(const std::vector<int64_t>& ids) const {
  auto idx = selection(ids);
  MarkerBasis b;
  b.verts = v_template_.index_select(0, idx);
  b.shapedirs = shapedirs_.index_select(0, idx);
  b.joints = at::matmul(j_regressor_, v_template_);
  b.joint_dirs = at::einsum("jv,vcl->jcl", {j_regressor_, shapedirs_});
  if (num_expr_ > 0) {
    b.exprdirs = exprdirs_.index_select(0, idx);
    b.joint_exprdirs = at::einsum("jv,vcl->jcl", {j_regressor_, exprdirs_});
  }
  selectRows(idx, &b.posedirs, &b.weights);
  return b;
}

ShapeCache BodyModel::prepare(const BodyShape& shape, const MarkerBasis& b) const {
  checkShape(shape);
  auto betas = shape.betas.to(b.verts.scalar_type());
  ShapeCache c;
  c.verts_rest = b.verts.unsqueeze(0) + at::einsum("bl,vcl->bvc", {betas, b.shapedirs});
  c.joints_rest = b.joints.unsqueeze(0) + at::einsum("bl,jcl->bjc", {betas, b.joint_dirs});
  if (shape.expression.defined() && b.exprdirs.defined()) {
    auto e = shape.expression.to(betas.scalar_type()).narrow(1, 0, num_expr_);
    c.verts_rest = c.verts_rest + at::einsum("bl,vcl->bvc", {e, b.exprdirs});
    c.joints_rest = c.joints_rest + at::einsum("bl,jcl->bjc", {e, b.joint_exprdirs});
  }
  c.posedirs = b.posedirs;
  c.weights = b.weights;
  return c;
}

BodyOutput BodyModel::forwardSelected(const ShapeCache& c, const BodyPose& pose) const {
  // Without gradients (synthesis, data preparation) the same maths runs as loops (~2x).
  if (!at::GradMode::is_enabled() && v_template_.scalar_type() == at::kFloat)
    return forwardSelectedLoops(c, pose);
  if (at::GradMode::is_enabled() && fusedGradApplies(c)) return forwardSelectedFused(c, pose);
  const int64_t N = inferBatch(pose);
  auto J = expandToPoses(c.joints_rest, N);
  auto v = expandToPoses(c.verts_rest, N);
  // Chunks of a few hundred poses: the intermediates of one large batch fall out of
  // cache and are page-faulted afresh (2560 poses in one call took 31x the time of 320).
  constexpr int64_t kChunk = 256;
  BodyOutput out;
  if (N > kChunk) {
    out.vertices = at::empty({N, v.size(1), 3}, v.options());
    out.joints = at::empty({N, J.size(1), 3}, J.options());
  }
  for (int64_t s0 = 0; s0 < N; s0 += kChunk) {
    const int64_t n = std::min(kChunk, N - s0);
    BodyPose p = N > kChunk ? slicePose(pose, s0, n) : pose;
    auto R = rot::aaToMatrix(fullPose(p, n));
    at::Tensor v_posed = v.narrow(0, s0, n);
    if (c.posedirs.defined()) {
      auto eye = at::eye(3, R.options());
      auto feat = (R.narrow(1, 1, kJoints - 1) - eye).reshape({n, -1});
      v_posed = v_posed + at::matmul(feat, c.posedirs).reshape({n, -1, 3});
    }
    auto chain = rigidChain(R, J.narrow(0, s0, n));
    auto verts = skin(chain.A, c.weights, v_posed);
    auto tr = orZeros(p.transl, n, 3, v_template_.options()).unsqueeze(1);
    if (N <= kChunk) return {verts + tr, chain.joints + tr};
    out.vertices.narrow(0, s0, n).copy_(verts + tr);
    out.joints.narrow(0, s0, n).copy_(chain.joints + tr);
  }
  return out;
}

}  // namespace gm
