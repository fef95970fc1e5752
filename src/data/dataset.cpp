#include "data/dataset.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/layout.h"
#include "data/h5.h"

namespace gm {

at::Tensor PrimitiveBatch::seed(int t_his) const {
  const int64_t B = markers.size(0), K = markers.size(2);
  return markers.narrow(1, 0, t_his).reshape({B, t_his, K * 3});
}

at::Tensor PrimitiveBatch::future(int t_his) const {
  const int64_t B = markers.size(0), F = markers.size(1), K = markers.size(2);
  return markers.narrow(1, t_his, F - t_his).reshape({B, F - t_his, K * 3});
}

PrimitiveDataset::PrimitiveDataset(const std::string& path, const PrimitiveDatasetOptions& o)
    : reader_(std::make_unique<H5Reader>(path)), group_("/" + o.group) {
  if (!reader_->has(group_ + "/markers"))
    throw IoError(path + ": group '" + group_ + "' with 'markers' is missing (a prepared file?)");
  auto shp = reader_->shape(group_ + "/markers");
  if (shp.size() != 4 || shp[3] != 3)
    throw IoError(path + ": dataset '" + group_ + "/markers': expected (N, F, K, 3)");
  frames_ = shp[1];
  markers_ = shp[2];
  const int64_t N = shp[0];
  // Every per-row dataset has the markers' rows and its documented shape
  // (docs/datasets.md): a damaged file is refused here, not read past its ends.
  auto expect = [&](const std::string& name, std::vector<int64_t> want) {
    const auto got = reader_->shape(group_ + "/" + name);
    bool ok = got.size() == want.size();
    for (size_t k = 0; ok && k < want.size(); ++k) ok = want[k] < 0 || got[k] == want[k];
    if (!ok || got.empty() || got[0] != N) {
      std::string w;
      for (int64_t d : want) w += (w.empty() ? "" : ", ") + (d < 0 ? "L" : std::to_string(d));
      throw IoError(path + ": dataset '" + group_ + "/" + name + "': expected shape (" + w +
                    ") with the " + std::to_string(N) + " rows of 'markers'");
    }
    return got;
  };
  betas_ = expect("betas", {N, -1})[1];
  expect("gender", {N});
  expect("joints", {N, frames_, 22, 3});
  expect("params", {N, frames_, kBodyParams});
  expect("transf_rotmat", {N, 3, 3});
  expect("transf_transl", {N, 3});
  g_ = reader_->readInt(group_ + "/gender");
  for (int64_t i = 0; i < N; ++i)
    if (o.gender < 0 || g_[i] == o.gender) rows_.push_back(i);
  const double bytes = 4.0 * N * frames_ * (markers_ * 3 + 22 * 3 + kBodyParams);
  in_memory_ = bytes <= o.memory_limit_mb * 1048576.0;
  if (in_memory_) {
    m_ = reader_->readFloat(group_ + "/markers");
    j_ = reader_->readFloat(group_ + "/joints");
    p_ = reader_->readFloat(group_ + "/params");
    b_ = reader_->readFloat(group_ + "/betas");
    r_ = reader_->readFloat(group_ + "/transf_rotmat");
    t_ = reader_->readFloat(group_ + "/transf_transl");
  }
}

PrimitiveDataset::~PrimitiveDataset() = default;

PrimitiveBatch PrimitiveDataset::get(const std::vector<int64_t>& idx) const {
  const int64_t B = static_cast<int64_t>(idx.size());
  const int64_t F = frames_, K = markers_;
  PrimitiveBatch b;
  b.markers = at::empty({B, F, K, 3});
  b.joints = at::empty({B, F, 22, 3});
  b.params = at::empty({B, F, kBodyParams});
  b.betas = at::empty({B, betas_});
  b.gender = at::empty({B}, at::kLong);
  b.transf_rotmat = at::empty({B, 3, 3});
  b.transf_transl = at::empty({B, 3});
  struct Field {
    const std::vector<float>* mem;
    const char* name;
    at::Tensor* dst;
    int64_t width;
  };
  const Field fields[] = {
      {&m_, "markers", &b.markers, F * K * 3},     {&j_, "joints", &b.joints, F * 66},
      {&p_, "params", &b.params, F * kBodyParams}, {&b_, "betas", &b.betas, betas_},
      {&r_, "transf_rotmat", &b.transf_rotmat, 9}, {&t_, "transf_transl", &b.transf_transl, 3}};
  for (int64_t i = 0; i < B; ++i) {
    GAMMA_CHECK(idx[i] >= 0 && idx[i] < size(), "dataset: index ", idx[i], " outside [0, ", size(),
                ")");
    const int64_t row = rows_[idx[i]];
    b.gender[i] = g_[row];
    for (const Field& f : fields) {
      float* dst = f.dst->data_ptr<float>() + i * f.width;
      if (in_memory_) {
        std::copy_n(f.mem->data() + row * f.width, f.width, dst);
      } else {
        auto v = reader_->readFloat(group_ + "/" + f.name, row, 1);
        std::copy(v.begin(), v.end(), dst);
      }
    }
  }
  return b;
}

PrimitiveSet::PrimitiveSet(const std::vector<Part>& parts, const PrimitiveDatasetOptions& o) {
  for (size_t p = 0; p < parts.size(); ++p) {
    parts_.push_back(std::make_unique<PrimitiveDataset>(parts[p].path, o));
    const PrimitiveDataset& d = *parts_.back();
    if (d.numMarkers() != parts_[0]->numMarkers() || d.frames() != parts_[0]->frames())
      throw IoError(parts[p].path + ": " + std::to_string(d.numMarkers()) + " markers x " +
                    std::to_string(d.frames()) + " frames, but " + parts[0].path + " has " +
                    std::to_string(parts_[0]->numMarkers()) + " x " +
                    std::to_string(parts_[0]->frames()) + ": files mixed for training must match");
    if (d.size() == 0) continue;
    const int64_t n = std::max<int64_t>(1, std::llround(parts[p].weight * d.size()));
    std::vector<float> speed;
    if (parts[p].fast_speed > 0 && parts[p].fast_repeat > 1) speed = d.pelvisSpeeds();
    for (int64_t k = 0; k < n; ++k) {
      const int64_t row = k * d.size() / n;
      const bool fast = !speed.empty() && speed[row] >= parts[p].fast_speed;
      for (int r = 0; r < (fast ? parts[p].fast_repeat : 1); ++r)
        map_.emplace_back(static_cast<int>(p), row);
    }
  }
}

std::vector<float> PrimitiveDataset::pelvisSpeeds() const {
  std::vector<float> out;
  out.reserve(size());
  const double dt = static_cast<double>(frames_ - 1) / kDataFps;
  for (int64_t first = 0; first < size(); first += 4096) {
    std::vector<int64_t> rows;
    for (int64_t r = first; r < std::min<int64_t>(size(), first + 4096); ++r) rows.push_back(r);
    const auto pel = get(rows).joints.select(2, 0);  // [B,F,3]
    const auto d = (pel.select(1, frames_ - 1) - pel.select(1, 0)).narrow(1, 0, 2).norm(2, 1);
    const auto s = (d / dt).to(at::kFloat).contiguous();
    out.insert(out.end(), s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
  }
  return out;
}

std::vector<PrimitiveDataset::Origin> PrimitiveDataset::origins() const {
  std::vector<Origin> out;
  if (!reader_->has(group_ + "/source") || !reader_->has(group_ + "/frame_start")) return out;
  const auto src = reader_->readInt(group_ + "/source");
  const auto first = reader_->readInt(group_ + "/frame_start");
  const size_t n = reader_->shape(group_ + "/markers")[0];
  if (src.size() != n || first.size() != n)
    throw IoError("dataset '" + group_ +
                  "': 'source' and 'frame_start' need one entry per row of 'markers' (" +
                  std::to_string(n) + ")");
  out.reserve(rows_.size());
  for (int64_t row : rows_) out.push_back({src[row], first[row]});
  return out;
}

PrimitiveSet::~PrimitiveSet() = default;

int64_t PrimitiveSet::numMarkers() const {
  return parts_.empty() ? 0 : parts_[0]->numMarkers();
}

PrimitiveBatch PrimitiveSet::get(const std::vector<int64_t>& idx) const {
  if (parts_.size() == 1) {
    std::vector<int64_t> rows(idx.size());
    for (size_t i = 0; i < idx.size(); ++i) {
      GAMMA_CHECK(idx[i] >= 0 && idx[i] < size(), "dataset: index ", idx[i], " outside [0, ",
                  size(), ")");
      rows[i] = map_[idx[i]].second;
    }
    return parts_[0]->get(rows);
  }
  // Gather per part, then restore the requested order.
  std::vector<std::vector<int64_t>> rows(parts_.size()), pos(parts_.size());
  for (size_t i = 0; i < idx.size(); ++i) {
    GAMMA_CHECK(idx[i] >= 0 && idx[i] < size(), "dataset: index ", idx[i], " outside [0, ", size(),
                ")");
    const auto [p, r] = map_[idx[i]];
    rows[p].push_back(r);
    pos[p].push_back(static_cast<int64_t>(i));
  }
  std::vector<PrimitiveBatch> bs;
  std::vector<int64_t> order;
  for (size_t p = 0; p < parts_.size(); ++p) {
    if (rows[p].empty()) continue;
    bs.push_back(parts_[p]->get(rows[p]));
    order.insert(order.end(), pos[p].begin(), pos[p].end());
  }
  if (bs.size() == 1) return bs[0];
  // inverse[i] = where requested row i sits in the concatenation.
  std::vector<int64_t> inverse(order.size());
  for (size_t k = 0; k < order.size(); ++k) inverse[order[k]] = static_cast<int64_t>(k);
  const at::Tensor inv = at::tensor(inverse, at::kLong);
  auto cat = [&](at::Tensor PrimitiveBatch::*f) {
    std::vector<at::Tensor> v;
    for (const auto& b : bs) v.push_back(b.*f);
    return at::cat(v).index_select(0, inv);
  };
  PrimitiveBatch out;
  for (auto f : {&PrimitiveBatch::markers, &PrimitiveBatch::joints, &PrimitiveBatch::params,
                 &PrimitiveBatch::betas, &PrimitiveBatch::gender, &PrimitiveBatch::transf_rotmat,
                 &PrimitiveBatch::transf_transl})
    out.*f = cat(f);
  return out;
}

BatchSampler::BatchSampler(int64_t n, int64_t batch, uint64_t seed, bool drop_last)
    : n_(n), batch_(batch), drop_last_(drop_last), rng_(seed) {
  GAMMA_CHECK(batch > 0, "BatchSampler: batch size must be positive");
}

std::vector<std::vector<int64_t>> BatchSampler::epoch() {
  std::vector<int64_t> order(n_);
  std::iota(order.begin(), order.end(), 0);
  // Fisher-Yates with our own draws: std::shuffle's use of the engine is unspecified,
  // so this keeps orders identical across standard libraries.
  for (int64_t i = n_ - 1; i > 0; --i) std::swap(order[i], order[rng_() % (i + 1)]);
  std::vector<std::vector<int64_t>> out;
  for (int64_t s = 0; s < n_; s += batch_) {
    if (drop_last_ && s + batch_ > n_) break;
    out.emplace_back(order.begin() + s, order.begin() + std::min(n_, s + batch_));
  }
  return out;
}

}  // namespace gm
